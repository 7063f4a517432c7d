#include "vins/lins/degeneracy.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace vins::lins {

std::string DegeneracyConfig::Validate() const {
  if (!(eq2_ratio_threshold > 0 && eq2_ratio_threshold < 1)) return "degeneracy.eq2_ratio_threshold: must be in (0, 1)";
  if (!(zhang_threshold > 0)) return "degeneracy.zhang_threshold: must be > 0";
  if (!(remap_ratio > 0 && remap_ratio <= eq2_ratio_threshold)) return "degeneracy.remap_ratio: must be in (0, eq2_ratio_threshold]";
  if (!(remap_max_information >= 0)) return "degeneracy.remap_max_information: must be >= 0";
  if (!(external_ratio >= 0 && external_ratio < 1)) return "degeneracy.external_ratio: must be in [0, 1)";
  if (!(external_max_information >= 0)) return "degeneracy.external_max_information: must be >= 0";
  if (!(min_incidence > 0 && min_incidence <= 1)) return "degeneracy.min_incidence: must be in (0, 1]";
  if (criterion != "eq2" && criterion != "zhang") return "degeneracy.criterion: must be eq2 or zhang, got '" + criterion + "'";
  return "";
}

DegeneracyResult AnalyzeDegeneracy(const std::vector<Constraint>& cs, const Eigen::Matrix3d& R_w_b,
                                   const Eigen::Matrix<double, 6, 6>& JtJ,
                                   const DegeneracyConfig& cfg) {
  DegeneracyResult r;
  r.constraints = static_cast<int>(cs.size());
  Eigen::Matrix3d FFt = Eigen::Matrix3d::Zero(), TTt = Eigen::Matrix3d::Zero();
  for (const auto& c : cs) {
    const Eigen::Vector3d r_w = R_w_b * c.r_b;
    double nr = c.n_w.dot(r_w);
    const double s = nr < 0 ? -1.0 : 1.0;
    nr = s * std::max(std::abs(nr), cfg.min_incidence);
    const Eigen::Vector3d f = -c.n_w / nr;                           // column of F (eq. 2)
    const Eigen::Vector3d t = -c.rho * r_w.cross(c.n_w) / nr;        // column of T (eq. 2)
    FFt += f * f.transpose();
    TTt += t * t.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> ef(FFt), et(TTt);
  r.eig_F = ef.eigenvalues();
  r.U_F = ef.eigenvectors();
  r.eig_T = et.eigenvalues();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eh(JtJ);
  r.eig_hessian = eh.eigenvalues();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> ep(JtJ.block<3, 3>(3, 3));
  r.zhang_trans_min = ep.eigenvalues()(0);
  r.degenerate_eq2 = cs.empty() || r.eig_F(0) < cfg.eq2_ratio_threshold * r.eig_F(2);
  r.degenerate_zhang = r.zhang_trans_min < cfg.zhang_threshold;
  r.degenerate = cfg.criterion == "zhang" ? r.degenerate_zhang : r.degenerate_eq2;
  r.degenerate_directions = 0;
  if (r.degenerate) {
    if (cfg.criterion == "zhang") {
      for (int e = 0; e < 3; ++e) r.degenerate_directions += ep.eigenvalues()(e) < cfg.zhang_threshold;
    } else {
      for (int e = 0; e < 3; ++e) r.degenerate_directions += r.eig_F(e) < cfg.eq2_ratio_threshold * r.eig_F(2);
    }
    r.degenerate_directions = std::max(1, r.degenerate_directions);
  }
  Eigen::Vector3d d = cfg.criterion == "zhang" ? Eigen::Vector3d(ep.eigenvectors().col(0))
                                               : Eigen::Vector3d(r.U_F.col(0));
  // Sign convention: the largest component positive.
  Eigen::Index k;
  d.cwiseAbs().maxCoeff(&k);
  if (d[k] < 0) d = -d;
  r.dir_w = d;
  return r;
}

Eigen::Matrix3Xd WeakDirections(const DegeneracyResult& d, double ratio, double max_information) {
  Eigen::Matrix3Xd W(3, 0);
  if (!(d.eig_F(2) > 0)) return W;  // no constraints at all: no direction to single out
  for (int e = 0; e < 2; ++e)
    if (d.eig_F(e) < ratio * d.eig_F(2) && (max_information <= 0 || d.eig_F(e) < max_information)) {
      W.conservativeResize(3, W.cols() + 1);
      W.col(W.cols() - 1) = d.U_F.col(e);
    }
  return W;
}

Eigen::Matrix3d WeakDirectionProjector(const DegeneracyResult& d, double ratio,
                                       double max_information) {
  Eigen::Matrix3d D = Eigen::Matrix3d::Zero();
  const Eigen::Matrix3Xd W = WeakDirections(d, ratio, max_information);
  for (Eigen::Index i = 0; i < W.cols(); ++i) D += W.col(i) * W.col(i).transpose();
  return D;
}

}  // namespace vins::lins
