#include "vins/lins/loop_closure.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "vins/common/errors.hpp"
#include "vins/lins/local_map.hpp"
#include "vins/lins/residuals.hpp"
#include "vins/lins/so3.hpp"

namespace vins::lins {
namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Matrix4d Information(double sigma_pos_m, double sigma_yaw_rad) {
  Eigen::Matrix4d I = Eigen::Matrix4d::Zero();
  I.diagonal() << Eigen::Vector3d::Constant(1.0 / (sigma_pos_m * sigma_pos_m)), 1.0 / (sigma_yaw_rad * sigma_yaw_rad);
  return I;
}

struct IcpResult {
  Eigen::Isometry3d T_w_b = Eigen::Isometry3d::Identity();
  int inliers = 0;
  double rms_m = std::numeric_limits<double>::infinity();
  double eig_ratio = 0;  ///< lambda_min / lambda_max of sum n n^T over the inliers
  Eigen::Vector3d weak_w = Eigen::Vector3d::UnitX();  ///< its least-constrained direction
};

/// Point-to-plane ICP of `src_b` (body frame) onto `tree` (world) from T0: Gauss-Newton on
/// R Exp(dtheta), p + dp, planes fitted to the 5 nearest target points each iteration.
IcpResult RegisterPointToPlane(const KdCloud& tree, const std::vector<Eigen::Vector3f>& src_b,
                               const Eigen::Isometry3d& T0, const LoopClosureConfig& cfg) {
  Eigen::Matrix3d R = T0.linear();
  Eigen::Vector3d p = T0.translation();
  constexpr int kKnn = 5;
  int idx[kKnn];
  float d2[kKnn];
  Eigen::Matrix3d info_t = Eigen::Matrix3d::Zero();
  double sum_r2 = 0;
  int inliers = 0;
  for (int it = 0; it < cfg.icp_iterations; ++it) {
    Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    info_t.setZero();
    sum_r2 = 0;
    inliers = 0;
    for (const auto& pf : src_b) {
      const Eigen::Vector3d pb = pf.cast<double>();
      const Eigen::Vector3d q = R * pb + p;
      const int n = tree.Knn(q, kKnn, idx, d2);
      if (n < kKnn || d2[n - 1] > cfg.icp_max_distance_m * cfg.icp_max_distance_m) continue;
      PlaneFit pl;
      if (!FitPlane(tree, idx, n, cfg.plane_fit_max_m, pl) || !(pl.eig(1) > 1e-4)) continue;
      Eigen::Matrix<double, 1, 6> J;
      const double r = PointToPlane(R, p, pb, pl.n_w, pl.d, &J);
      if (std::abs(r) > cfg.icp_max_distance_m) continue;
      // Cauchy-like down-weighting keeps the far, not yet converged matches from dominating.
      const double w = 1.0 / (1.0 + (r * r) / (cfg.inlier_m * cfg.inlier_m));
      H += w * J.transpose() * J;
      g += w * J.transpose() * r;
      if (std::abs(r) < cfg.inlier_m) {
        ++inliers;
        sum_r2 += r * r;
        info_t += pl.n_w * pl.n_w.transpose();
      }
    }
    if (inliers < 6) break;
    const Eigen::Matrix<double, 6, 1> dx = (H + 1e-6 * Eigen::Matrix<double, 6, 6>::Identity()).ldlt().solve(-g);
    R = R * Exp(dx.head<3>());
    p += dx.tail<3>();
    if (dx.head<3>().norm() < 1e-5 && dx.tail<3>().norm() < 1e-4) break;
  }
  IcpResult res;
  res.T_w_b.linear() = R;
  res.T_w_b.translation() = p;
  res.inliers = inliers;
  if (inliers > 0) res.rms_m = std::sqrt(sum_r2 / inliers);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(info_t);
  if (es.eigenvalues()(2) > 0) res.eig_ratio = es.eigenvalues()(0) / es.eigenvalues()(2);
  res.weak_w = es.eigenvectors().col(0);
  return res;
}

}  // namespace

std::string LoopClosureConfig::Validate() const {
  if (!(search_radius_m > 0)) return "loop_closure.search_radius_m: must be > 0";
  if (!(min_age_s > 0)) return "loop_closure.min_age_s: must be > 0";
  if (!(cooldown_s >= 0)) return "loop_closure.cooldown_s: must be >= 0";
  if (submap_keyframes < 1) return "loop_closure.submap_keyframes: must be >= 1";
  if (!(submap_voxel_m > 0)) return "loop_closure.submap_voxel_m: must be > 0";
  if (icp_iterations < 1) return "loop_closure.icp_iterations: must be >= 1";
  if (!(icp_max_distance_m > 0)) return "loop_closure.icp_max_distance_m: must be > 0";
  if (!(plane_fit_max_m > 0)) return "loop_closure.plane_fit_max_m: must be > 0";
  if (!(inlier_m > 0)) return "loop_closure.inlier_m: must be > 0";
  if (!(max_rms_m > 0)) return "loop_closure.max_rms_m: must be > 0";
  if (!(min_inlier_fraction >= 0 && min_inlier_fraction <= 1)) return "loop_closure.min_inlier_fraction: must be in [0, 1]";
  if (min_inliers < 6) return "loop_closure.min_inliers: must be >= 6";
  if (!(min_eig_ratio >= 0 && min_eig_ratio < 1)) return "loop_closure.min_eig_ratio: must be in [0, 1)";
  if (!(probe_m >= 0)) return "loop_closure.probe_m: must be >= 0 (0: no probe)";
  if (!(max_probe_disagreement_m > 0)) return "loop_closure.max_probe_disagreement_m: must be > 0";
  if (!(max_correction_m > 0)) return "loop_closure.max_correction_m: must be > 0";
  if (!(max_correction_deg > 0)) return "loop_closure.max_correction_deg: must be > 0";
  if (!(odom_sigma_pos_m > 0)) return "loop_closure.odom_sigma_pos_m: must be > 0";
  if (!(odom_sigma_yaw_deg > 0)) return "loop_closure.odom_sigma_yaw_deg: must be > 0";
  if (!(degenerate_sigma_rel >= 0)) return "loop_closure.degenerate_sigma_rel: must be >= 0";
  if (degenerate_noise != "flagged" && degenerate_noise != "remapped")
    return "loop_closure.degenerate_noise: must be flagged or remapped, got '" + degenerate_noise + "'";
  if (degenerate_error != "white" && degenerate_error != "bias")
    return "loop_closure.degenerate_error: must be white or bias, got '" + degenerate_error + "'";
  if (!(degenerate_bias_rel >= 0)) return "loop_closure.degenerate_bias_rel: must be >= 0";
  if (!(loop_sigma_pos_m > 0)) return "loop_closure.loop_sigma_pos_m: must be > 0";
  if (!(loop_sigma_yaw_deg > 0)) return "loop_closure.loop_sigma_yaw_deg: must be > 0";
  return "";
}

Eigen::Matrix3d DegenerateStepCovariance(const LoopClosureConfig& cfg, const Eigen::Matrix3d& D_mean, double step_m,
                                         double& run_m) {
  if (cfg.degenerate_error == "white") return std::pow(cfg.degenerate_sigma_rel * step_m, 2) * D_mean;
  // Bias: the share of the step taken with a direction dropped is s = step * lambda_max(D_mean);
  // the stretch's variance after it is (b (l + s))^2, so this step adds b^2 ((l + s)^2 - l^2)
  // along the dropped directions (D_mean / lambda_max: their projector, weighted by how often).
  const double lam = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(0.5 * (D_mean + D_mean.transpose()),
                                                                    Eigen::EigenvaluesOnly)
                         .eigenvalues()(2);
  if (!(lam > 1e-9)) {
    run_m = 0;  // the LiDAR held every direction throughout: the stretch is over
    return Eigen::Matrix3d::Zero();
  }
  const double s = step_m * lam, b = cfg.degenerate_bias_rel;
  const Eigen::Matrix3d cov = b * b * (2 * run_m + s) * s * (D_mean / lam);
  run_m += s;
  return cov;
}

LoopClosure::LoopClosure(const LoopClosureConfig& cfg) : cfg_(cfg), spill_(std::tmpfile()) {
  const std::string e = cfg_.Validate();
  VINS_CHECK(e.empty(), e);
}

LoopClosure::~LoopClosure() {
  if (spill_) std::fclose(spill_);
}

std::vector<Eigen::Vector3f> LoopClosure::MapPoints(int i) const {
  const Keyframe& k = kfs_.at(static_cast<std::size_t>(i));
  if (!spill_ || k.map_count == 0) return k.map_b;
  std::vector<Eigen::Vector3f> out(k.map_count);
  const bool ok = std::fseek(spill_, static_cast<long>(k.map_offset * sizeof(Eigen::Vector3f)), SEEK_SET) == 0 &&
                  std::fread(out.data(), sizeof(Eigen::Vector3f), out.size(), spill_) == out.size();
  VINS_CHECK(ok, "loop closure: reading keyframe " + std::to_string(i) + "'s map points from the spill file failed");
  return out;  // (AddKeyframe seeks to the end before it writes)
}

bool LoopClosure::AddKeyframe(double t, const Eigen::Isometry3d& T_w_b, std::vector<Eigen::Vector3f> edge_b,
                              std::vector<Eigen::Vector3f> planar_b, std::vector<Eigen::Vector3f> map_b,
                              Eigen::Isometry3d* correction, const Eigen::Matrix3d& step_cov_w) {
  Keyframe kf;
  kf.t = t;
  kf.T_w_b = kf.T_w_b_added = T_w_b;
  kf.edge_b = std::move(edge_b);
  kf.planar_b = std::move(planar_b);
  if (spill_ && !map_b.empty()) {
    std::fseek(spill_, 0, SEEK_END);
    if (std::fwrite(map_b.data(), sizeof(Eigen::Vector3f), map_b.size(), spill_) == map_b.size()) {
      kf.map_offset = spill_points_;
      kf.map_count = static_cast<std::uint32_t>(map_b.size());
      spill_points_ += map_b.size();
    } else {
      kf.map_b = std::move(map_b);  // disk full: keep this one in memory
    }
  } else {
    kf.map_b = std::move(map_b);
  }
  kfs_.push_back(std::move(kf));
  const int k = graph_.AddNode(T_w_b);
  if (k > 0) {
    // Odometry edge: the motion between the two keyframes as the odometry saw it (one frame).
    const Keyframe& a = kfs_[static_cast<std::size_t>(k - 1)];
    PoseGraphEdge e;
    e.i = k - 1;
    e.j = k;
    e.z = RelativeYawPosition(a.T_w_b_added, T_w_b);
    const double d = std::max(0.1, (T_w_b.translation() - a.T_w_b_added.translation()).norm());
    // Covariance of [r_p (in i's heading frame), r_yaw]: the random walk plus the step's own.
    const Eigen::Matrix3d Rz = RotZ(YawOf(a.T_w_b_added.linear()));
    Eigen::Matrix4d cov = Eigen::Matrix4d::Zero();
    cov.topLeftCorner<3, 3>() = std::pow(cfg_.odom_sigma_pos_m, 2) * d * Eigen::Matrix3d::Identity() +
                                Rz.transpose() * step_cov_w * Rz;
    cov(3, 3) = std::pow(cfg_.odom_sigma_yaw_deg * kDeg, 2) * d;
    e.information = cov.inverse();
    graph_.AddEdge(e);
  }
  if (correction) correction->setIdentity();
  if (!cfg_.enabled || t - last_closure_t_ < cfg_.cooldown_s) return false;

  LoopEvent ev;
  ev.t = t;
  ev.keyframe = k;
  Eigen::Isometry3d T_w_k_reg;
  const bool found = TryClose(k, ev, T_w_k_reg);
  if (ev.matched < 0) return false;  // no candidate: nothing to log
  events_.push_back(ev);
  if (!found) return false;

  PoseGraphEdge e;
  e.i = ev.matched;
  e.j = k;
  e.z = RelativeYawPosition(kfs_[static_cast<std::size_t>(ev.matched)].T_w_b, T_w_k_reg);
  e.information = Information(cfg_.loop_sigma_pos_m, cfg_.loop_sigma_yaw_deg * kDeg);
  graph_.AddEdge(e);
  graph_.Optimize(10, 1e-7);
  for (int i = 0; i < graph_.size(); ++i) kfs_[static_cast<std::size_t>(i)].T_w_b = graph_.Pose(i);
  Keyframe& cur = kfs_.back();
  const Eigen::Isometry3d C = cur.T_w_b * cur.T_w_b_added.inverse();
  cur.T_w_b_added = cur.T_w_b;  // the odometry continues from the corrected pose
  // The graph's odometry edges keep their measurements (taken in their own frames).
  events_.back().correction_m = cur.T_w_b.translation() - T_w_b.translation();
  events_.back().correction_yaw_deg = WrapAngle(YawOf(cur.T_w_b.linear()) - YawOf(T_w_b.linear())) / kDeg;
  ++closures_;
  last_closure_t_ = t;
  if (correction) *correction = C;
  return true;
}

bool LoopClosure::TryClose(int k, LoopEvent& ev, Eigen::Isometry3d& T_w_k_reg) const {
  ev.matched = -1;
  const Keyframe& cur = kfs_[static_cast<std::size_t>(k)];
  double best_d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < k; ++i) {
    const Keyframe& c = kfs_[static_cast<std::size_t>(i)];
    if (cur.t - c.t < cfg_.min_age_s) break;  // keyframes are in time order
    const double d = (c.T_w_b.translation() - cur.T_w_b.translation()).norm();
    if (d < best_d) {
      best_d = d;
      ev.matched = i;
    }
  }
  if (ev.matched < 0 || best_d > cfg_.search_radius_m) {
    ev.matched = -1;
    return false;
  }
  // Target: planar features of the old keyframes around the candidate, in the world frame.
  // Voxel-downsampled: keyframes see the same surfaces, and five neighbours that are one
  // point seen five times fit no plane.
  std::vector<Eigen::Vector3d> target_w;
  for (int i = std::max(0, ev.matched - cfg_.submap_keyframes); i <= ev.matched + cfg_.submap_keyframes && i < k; ++i) {
    const Keyframe& c = kfs_[static_cast<std::size_t>(i)];
    if (cur.t - c.t < cfg_.min_age_s) break;
    for (const auto& p : c.planar_b) target_w.push_back(c.T_w_b * p.cast<double>());
  }
  std::vector<Eigen::Vector3f> target;
  for (const auto& p : VoxelDownsample(target_w, cfg_.submap_voxel_m)) target.push_back(p.cast<float>());
  KdCloud tree;
  tree.Build(std::move(target));
  ev.source_points = static_cast<int>(cur.planar_b.size());
  if (tree.size() < 50 || cur.planar_b.empty()) {
    ev.reason = "too few points";
    return false;
  }
  const IcpResult icp = RegisterPointToPlane(tree, cur.planar_b, cur.T_w_b, cfg_);
  const Eigen::Matrix3d& R = icp.T_w_b.linear();
  const Eigen::Vector3d p = icp.T_w_b.translation();
  ev.inliers = icp.inliers;
  ev.rms_m = icp.rms_m;
  ev.eig_ratio = icp.eig_ratio;
  T_w_k_reg = icp.T_w_b;
  ev.shift_m = p - cur.T_w_b.translation();
  ev.shift_yaw_deg = WrapAngle(YawOf(R) - YawOf(cur.T_w_b.linear())) / kDeg;
  const double shift_deg = Eigen::AngleAxisd(cur.T_w_b.linear().transpose() * R).angle() / kDeg;
  if (ev.inliers < cfg_.min_inliers) ev.reason = "inliers " + std::to_string(ev.inliers);
  else if (ev.inliers < cfg_.min_inlier_fraction * ev.source_points) ev.reason = "inlier fraction";
  else if (ev.rms_m > cfg_.max_rms_m) ev.reason = "rms";
  else if (ev.eig_ratio < cfg_.min_eig_ratio) ev.reason = "degenerate";
  else if (ev.shift_m.norm() > cfg_.max_correction_m || shift_deg > cfg_.max_correction_deg) ev.reason = "too large";
  if (ev.reason.empty() && cfg_.probe_m > 0) {
    // Uniqueness: started probe_m to either side along its weakest direction, the registration
    // must come back to the same pose. Where the geometry lets it slide (an open lawn, a
    // colonnade), it does not, and a wrong closure would bend the whole graph.
    for (double side : {-1.0, 1.0}) {
      Eigen::Isometry3d T0 = icp.T_w_b;
      T0.translation() += side * cfg_.probe_m * icp.weak_w;
      const IcpResult probe = RegisterPointToPlane(tree, cur.planar_b, T0, cfg_);
      ev.probe_disagreement_m = std::max(ev.probe_disagreement_m, (probe.T_w_b.translation() - p).norm());
    }
    if (ev.probe_disagreement_m > cfg_.max_probe_disagreement_m) ev.reason = "not unique";
  }
  ev.accepted = ev.reason.empty();
  return ev.accepted;
}

Eigen::Isometry3d LoopClosure::Correct(double t, const Eigen::Isometry3d& T_online) const {
  // The last keyframe at or before t (binary search on time).
  auto it = std::upper_bound(kfs_.begin(), kfs_.end(), t + 1e-9, [](double x, const Keyframe& k) { return x < k.t; });
  if (it == kfs_.begin()) return T_online;
  const Keyframe& k = *(it - 1);
  return k.T_w_b * k.T_w_b_added.inverse() * T_online;
}

}  // namespace vins::lins
