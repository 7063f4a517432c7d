#include "vins/lins/pose_graph.hpp"

#include <Eigen/SparseCholesky>
#include <cmath>

#include "vins/common/errors.hpp"

namespace vins::lins {

double YawOf(const Eigen::Matrix3d& R_w_b) { return std::atan2(R_w_b(1, 0), R_w_b(0, 0)); }

Eigen::Matrix3d RotZ(double yaw) { return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

double WrapAngle(double a) {
  a = std::remainder(a, 2.0 * M_PI);
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

YawPositionDelta RelativeYawPosition(const Eigen::Isometry3d& T_w_i, const Eigen::Isometry3d& T_w_j) {
  const double yaw_i = YawOf(T_w_i.linear());
  YawPositionDelta d;
  d.dp_i = RotZ(yaw_i).transpose() * (T_w_j.translation() - T_w_i.translation());
  d.dyaw = WrapAngle(YawOf(T_w_j.linear()) - yaw_i);
  return d;
}

int PoseGraph4Dof::AddNode(const Eigen::Isometry3d& T_w_b) {
  Node n;
  n.p_w = T_w_b.translation();
  n.yaw = YawOf(T_w_b.linear());
  n.R_tilt = RotZ(n.yaw).transpose() * T_w_b.linear();
  nodes_.push_back(n);
  return size() - 1;
}

void PoseGraph4Dof::AddEdge(const PoseGraphEdge& e) {
  VINS_CHECK(e.i >= 0 && e.j >= 0 && e.i < size() && e.j < size() && e.i != e.j,
             "pose graph: edge " + std::to_string(e.i) + " -> " + std::to_string(e.j) + " with " +
                 std::to_string(size()) + " nodes");
  edges_.push_back(e);
}

Eigen::Isometry3d PoseGraph4Dof::Pose(int i) const {
  const Node& n = nodes_.at(static_cast<std::size_t>(i));
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = RotZ(n.yaw) * n.R_tilt;
  T.translation() = n.p_w;
  return T;
}

Eigen::Vector4d PoseGraph4Dof::Residual(const Eigen::Vector3d& p_w_i, double yaw_i, const Eigen::Vector3d& p_w_j,
                                        double yaw_j, const YawPositionDelta& z, Eigen::Matrix4d* J_i,
                                        Eigen::Matrix4d* J_j) {
  const Eigen::Matrix3d Rt = RotZ(yaw_i).transpose();
  const Eigen::Vector3d d = p_w_j - p_w_i;
  Eigen::Vector4d r;
  r.head<3>() = Rt * d - z.dp_i;
  r(3) = WrapAngle(yaw_j - yaw_i - z.dyaw);
  if (J_i) {
    // d(Rz(yaw)^T)/dyaw = -[e_z]x Rz(yaw)^T
    Eigen::Matrix3d ez;
    ez << 0, -1, 0, 1, 0, 0, 0, 0, 0;
    J_i->setZero();
    J_i->topLeftCorner<3, 3>() = -Rt;
    J_i->block<3, 1>(0, 3) = -ez * Rt * d;
    (*J_i)(3, 3) = -1;
  }
  if (J_j) {
    J_j->setZero();
    J_j->topLeftCorner<3, 3>() = Rt;
    (*J_j)(3, 3) = 1;
  }
  return r;
}

double PoseGraph4Dof::Cost() const {
  double c = 0;
  for (const auto& e : edges_) {
    const Node& a = nodes_[static_cast<std::size_t>(e.i)];
    const Node& b = nodes_[static_cast<std::size_t>(e.j)];
    const Eigen::Vector4d r = Residual(a.p_w, a.yaw, b.p_w, b.yaw, e.z, nullptr, nullptr);
    c += r.dot(e.information * r);
  }
  return c;
}

PoseGraphResult PoseGraph4Dof::Optimize(int max_iterations, double tol) {
  PoseGraphResult res;
  res.initial_cost = res.final_cost = Cost();
  const int n = size() - 1;  // node 0 is the gauge
  if (n <= 0 || edges_.empty()) {
    res.converged = true;
    return res;
  }
  using Sparse = Eigen::SparseMatrix<double>;
  Eigen::SimplicialLDLT<Sparse> solver;
  for (int it = 0; it < max_iterations; ++it) {
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(edges_.size() * 64);
    Eigen::VectorXd b = Eigen::VectorXd::Zero(4 * n);
    for (const auto& e : edges_) {
      const Node& a = nodes_[static_cast<std::size_t>(e.i)];
      const Node& c = nodes_[static_cast<std::size_t>(e.j)];
      Eigen::Matrix4d Ji, Jj;
      const Eigen::Vector4d r = Residual(a.p_w, a.yaw, c.p_w, c.yaw, e.z, &Ji, &Jj);
      const int idx[2] = {e.i - 1, e.j - 1};
      const Eigen::Matrix4d* J[2] = {&Ji, &Jj};
      for (int u = 0; u < 2; ++u) {
        if (idx[u] < 0) continue;
        b.segment<4>(4 * idx[u]) += J[u]->transpose() * e.information * r;
        for (int v = 0; v < 2; ++v) {
          if (idx[v] < 0) continue;
          const Eigen::Matrix4d H = J[u]->transpose() * e.information * *J[v];
          for (int rr = 0; rr < 4; ++rr)
            for (int cc = 0; cc < 4; ++cc) trip.emplace_back(4 * idx[u] + rr, 4 * idx[v] + cc, H(rr, cc));
        }
      }
    }
    Sparse H(4 * n, 4 * n);
    H.setFromTriplets(trip.begin(), trip.end());  // duplicates are summed
    if (it == 0) solver.analyzePattern(H);
    solver.factorize(H);
    VINS_CHECK(solver.info() == Eigen::Success,
               "pose graph: the normal equations are singular (a node without a path to node 0?)");
    const Eigen::VectorXd dx = solver.solve(-b);
    for (int k = 0; k < n; ++k) {
      Node& nd = nodes_[static_cast<std::size_t>(k + 1)];
      nd.p_w += dx.segment<3>(4 * k);
      nd.yaw = WrapAngle(nd.yaw + dx(4 * k + 3));
    }
    res.iterations = it + 1;
    if (dx.lpNorm<Eigen::Infinity>() < tol) {
      res.converged = true;
      break;
    }
  }
  res.final_cost = Cost();
  return res;
}

}  // namespace vins::lins
