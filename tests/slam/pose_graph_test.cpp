// The 4-DOF pose graph of the loop closure: its residual Jacobians against numerical
// differentiation, the gauge and roll/pitch it must leave alone, and a drifting square loop whose
// one loop edge must pull every node back towards the truth.
#include <gtest/gtest.h>

#include <random>

#include "vins/lins/pose_graph.hpp"
#include "vins/lins/so3.hpp"

namespace vins::lins {
namespace {

Eigen::Isometry3d Pose(const Eigen::Vector3d& p, double yaw, double pitch = 0, double roll = 0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = p;
  return T;
}

class PoseGraphJacobian : public ::testing::TestWithParam<int> {};

TEST_P(PoseGraphJacobian, MatchesNumerical) {
  std::mt19937 rng(GetParam());
  std::uniform_real_distribution<double> u(-1, 1);
  const Eigen::Vector3d pi(5 * u(rng), 5 * u(rng), u(rng)), pj(5 * u(rng), 5 * u(rng), u(rng));
  const double yi = 3 * u(rng), yj = 3 * u(rng);
  YawPositionDelta z;
  z.dp_i = Eigen::Vector3d(u(rng), u(rng), u(rng));
  z.dyaw = u(rng);
  Eigen::Matrix4d Ji, Jj;
  const Eigen::Vector4d r0 = PoseGraph4Dof::Residual(pi, yi, pj, yj, z, &Ji, &Jj);
  const double h = 1e-7;
  for (int k = 0; k < 4; ++k) {
    Eigen::Vector4d e = Eigen::Vector4d::Zero();
    e[k] = h;
    const Eigen::Vector4d ri = PoseGraph4Dof::Residual(pi + e.head<3>(), yi + e[3], pj, yj, z, nullptr, nullptr);
    const Eigen::Vector4d rj = PoseGraph4Dof::Residual(pi, yi, pj + e.head<3>(), yj + e[3], z, nullptr, nullptr);
    for (int row = 0; row < 4; ++row) {
      EXPECT_NEAR((ri[row] - r0[row]) / h, Ji(row, k), 1e-5) << "J_i(" << row << "," << k << ")";
      EXPECT_NEAR((rj[row] - r0[row]) / h, Jj(row, k), 1e-5) << "J_j(" << row << "," << k << ")";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, PoseGraphJacobian, ::testing::Range(1, 9));

TEST(PoseGraph, RelativeMeasurementOfTwoPosesHasZeroResidual) {
  const Eigen::Isometry3d a = Pose({1, 2, 0.5}, 2.9, 0.1, -0.05), b = Pose({-3, 4, 0.2}, -3.0, -0.02, 0.2);
  const YawPositionDelta z = RelativeYawPosition(a, b);
  const Eigen::Vector4d r = PoseGraph4Dof::Residual(a.translation(), YawOf(a.linear()), b.translation(),
                                                    YawOf(b.linear()), z, nullptr, nullptr);
  EXPECT_LT(r.norm(), 1e-12);
  EXPECT_NEAR(YawOf(Pose({0, 0, 0}, 1.2, 0.3, -0.4).linear()), 1.2, 1e-12);
}

TEST(PoseGraph, DriftingSquareLoopIsPulledBackByOneLoopEdge) {
  // 16 m square, a node every 0.8 m; the odometry drifts 0.03 deg yaw and 5 mm up per step.
  std::vector<Eigen::Isometry3d> truth;
  for (int side = 0; side < 4; ++side)
    for (int s = 0; s < 20; ++s) {
      const double yaw = side * M_PI / 2;
      const Eigen::Vector3d corner = side == 0 ? Eigen::Vector3d(0, 0, 0)
                                     : side == 1 ? Eigen::Vector3d(16, 0, 0)
                                     : side == 2 ? Eigen::Vector3d(16, 16, 0)
                                                 : Eigen::Vector3d(0, 16, 0);
      truth.push_back(Pose(corner + RotZ(yaw) * Eigen::Vector3d(0.8 * s, 0, 0), yaw, 0.02, -0.01));
    }
  truth.push_back(truth.front());  // back at the start
  std::vector<Eigen::Isometry3d> odom{truth[0]};
  const Eigen::Isometry3d drift = Pose({0, 0, 0.005}, 0.03 * M_PI / 180);
  for (std::size_t i = 1; i < truth.size(); ++i)
    odom.push_back(odom.back() * (truth[i - 1].inverse() * truth[i]) * drift);
  PoseGraph4Dof g;
  for (const auto& T : odom) g.AddNode(T);
  for (std::size_t i = 1; i < odom.size(); ++i) {
    PoseGraphEdge e;
    e.i = static_cast<int>(i - 1);
    e.j = static_cast<int>(i);
    e.z = RelativeYawPosition(odom[i - 1], odom[i]);
    e.information.diagonal() << 1 / 4e-4, 1 / 4e-4, 1 / 4e-4, 1 / 1e-6;
    g.AddEdge(e);
  }
  PoseGraphEdge loop;  // the last node registered onto the first: exactly the truth
  loop.i = 0;
  loop.j = g.size() - 1;
  loop.z = RelativeYawPosition(truth.front(), truth.back());
  loop.information.diagonal() << 1e4, 1e4, 1e4, 1e6;
  g.AddEdge(loop);
  double before_max = 0, before_end = (odom.back().translation() - truth.back().translation()).norm();
  for (std::size_t i = 0; i < odom.size(); ++i)
    before_max = std::max(before_max, (odom[i].translation() - truth[i].translation()).norm());
  const PoseGraphResult res = g.Optimize(20, 1e-9);
  EXPECT_TRUE(res.converged);
  EXPECT_LT(res.final_cost, 0.01 * res.initial_cost);  // the drift is spread, not gone: odometry and loop disagree
  double after_max = 0;
  for (int i = 0; i < g.size(); ++i)
    after_max = std::max(after_max, (g.Pose(i).translation() - truth[static_cast<std::size_t>(i)].translation()).norm());
  const double after_end = (g.Pose(g.size() - 1).translation() - truth.back().translation()).norm();
  EXPECT_GT(before_end, 0.3);           // the drift is real ...
  EXPECT_LT(after_end, 0.01);           // ... the loop edge removes it at the end ...
  EXPECT_LT(after_max, 0.35 * before_max);  // ... and mostly everywhere along the loop
  // Gauge and tilt: node 0 does not move; roll and pitch stay the odometry's.
  EXPECT_LT((g.Pose(0).translation() - odom[0].translation()).norm(), 1e-12);
  for (int i = 0; i < g.size(); ++i) {
    const Eigen::Matrix3d Rt_new = RotZ(YawOf(g.Pose(i).linear())).transpose() * g.Pose(i).linear();
    const Eigen::Matrix3d Rt_old = RotZ(YawOf(odom[static_cast<std::size_t>(i)].linear())).transpose() *
                                   odom[static_cast<std::size_t>(i)].linear();
    EXPECT_LT((Rt_new - Rt_old).norm(), 1e-9);
  }
}

TEST(PoseGraph, ConsistentOdometryWithoutLoopDoesNotMove) {
  PoseGraph4Dof g;
  g.AddNode(Pose({0, 0, 0}, 0.3));
  g.AddNode(Pose({1, 0.5, 0.1}, 0.5));
  g.AddNode(Pose({2, 1.5, 0.1}, 3.1));
  for (int i = 1; i < 3; ++i) {
    PoseGraphEdge e;
    e.i = i - 1;
    e.j = i;
    e.z = RelativeYawPosition(g.Pose(i - 1), g.Pose(i));
    g.AddEdge(e);
  }
  const Eigen::Isometry3d before = g.Pose(2);
  const PoseGraphResult res = g.Optimize();
  EXPECT_NEAR(res.final_cost, 0, 1e-18);
  EXPECT_LT((g.Pose(2).matrix() - before.matrix()).norm(), 1e-12);
  PoseGraphEdge bad;
  bad.i = 0;
  bad.j = 5;
  EXPECT_ANY_THROW(g.AddEdge(bad));
}

}  // namespace
}  // namespace vins::lins
