#include "vins/fusion/vins_velocity_constraint.hpp"

#include <algorithm>
#include <cmath>

#include "vins/lins/so3.hpp"

namespace vins::fusion {

std::string VelocityConstraintConfig::Validate() const {
  if (!(subspace_ratio > 0 && subspace_ratio < 1))
    return "fusion.subspace_ratio must be in (0, 1), got " + std::to_string(subspace_ratio);
  if (!(sigma_abs_mps > 0)) return "fusion.sigma_abs_mps must be > 0";
  if (!(sigma_rel >= 0)) return "fusion.sigma_rel must be >= 0";
  if (!(max_stride_age_s > 0)) return "fusion.max_stride_age_s must be > 0";
  if (!(latency_s >= 0)) return "fusion.latency_s must be >= 0";
  if (!(window_s >= 0)) return "fusion.window_s must be >= 0";
  if (!(max_stride_s > 0)) return "fusion.max_stride_s must be > 0";
  if (!(max_lidar_information >= 0)) return "fusion.max_lidar_information must be >= 0 (0: off)";
  if (!(huber_k >= 0)) return "fusion.huber_k must be >= 0 (0: off)";
  if (!(merge_below_m >= 0)) return "fusion.merge_below_m must be >= 0 (0: off)";
  return "";
}

StrideVelocityTrack::StrideVelocityTrack(std::vector<ins::StrideResult> strides)
    : strides_(std::move(strides)) {
  std::sort(strides_.begin(), strides_.end(),
            [](const auto& a, const auto& b) { return a.t_end < b.t_end; });
}

void StrideVelocityTrack::ReplaceFrom(double t_from, std::vector<ins::StrideResult> strides) {
  strides_.erase(std::remove_if(strides_.begin(), strides_.end(),
                                [&](const ins::StrideResult& s) { return s.t_end > t_from; }),
                 strides_.end());
  strides_.insert(strides_.end(), std::make_move_iterator(strides.begin()),
                  std::make_move_iterator(strides.end()));
  std::sort(strides_.begin(), strides_.end(),
            [](const auto& a, const auto& b) { return a.t_end < b.t_end; });
  Merge();
}

void StrideVelocityTrack::MergeSplitStrides(double min_m, double max_stride_s) {
  merge_below_m_ = min_m;
  merge_max_stride_s_ = max_stride_s;
  Merge();
}

void StrideVelocityTrack::Merge() {
  if (!(merge_below_m_ > 0) || strides_.size() < 2) return;
  std::vector<ins::StrideResult> out;
  out.reserve(strides_.size());
  for (std::size_t i = 0; i < strides_.size(); ++i) {
    ins::StrideResult s = strides_[i];
    // Absorb the split-off short strides before s that end where the next one starts.
    while (!out.empty()) {
      const ins::StrideResult& p = out.back();
      const bool split = p.displacement_w.head<2>().norm() < merge_below_m_ && p.duration_s > 0 &&
                         p.duration_s <= merge_max_stride_s_ && std::abs(p.t_end - s.t_begin) < 1e-6;
      if (!split) break;
      s.begin = p.begin;
      s.t_begin = p.t_begin;
      s.duration_s += p.duration_s;
      s.displacement_w += p.displacement_w;
      s.heading_change_rad = std::remainder(s.heading_change_rad + p.heading_change_rad, 2.0 * M_PI);
      out.pop_back();
    }
    out.push_back(s);
  }
  strides_ = std::move(out);
}

bool StrideVelocityTrack::Query(double t, double max_age_s, double max_stride_s,
                                double& speed_xy, double& v_z, double window_s) const {
  auto it = std::upper_bound(strides_.begin(), strides_.end(), t,
                             [](double tq, const ins::StrideResult& s) { return tq < s.t_end; });
  double dist_xy = 0, dz = 0, dur = 0;
  bool have_newest = false;
  while (it != strides_.begin()) {
    --it;
    const double age = t - it->t_end;
    if (age > (have_newest ? window_s : max_age_s)) break;
    if (it->duration_s <= 0 || it->duration_s > max_stride_s) continue;  // standing, or bogus
    have_newest = true;
    dist_xy += it->displacement_w.head<2>().norm();
    dz += it->displacement_w.z();
    dur += it->duration_s;
  }
  if (dur <= 0) return false;
  speed_xy = dist_xy / dur;
  v_z = dz / dur;
  return true;
}

VinsVelocityConstraint::VinsVelocityConstraint(const VelocityConstraintConfig& cfg,
                                               const StrideVelocityTrack* track)
    : cfg_(cfg), track_(track) {}

bool VinsVelocityConstraint::Linearize(const lins::NavState& x,
                                       const lins::DegeneracyResult& degeneracy,
                                       lins::LinearizedMeasurement& out) {
  used_rows_ = 0;
  if (!active_ || !track_) return false;
  double speed = 0, v_z = 0;
  if (!track_->Query(x.t - cfg_.latency_s, cfg_.max_stride_age_s, cfg_.max_stride_s, speed, v_z,
                     cfg_.window_s)) return false;
  speed *= speed_scale_;
  Eigen::Matrix3Xd U = DegenerateSubspace(degeneracy, cfg_.subspace_ratio, cfg_.max_lidar_information);
  if (U.cols() == 0) return false;
  Eigen::Vector3d h_w = x.R_w_b.col(0);
  h_w.z() = 0;
  const double h_norm = h_w.norm();
  if (h_norm < 1e-6) return false;  // body pointing straight up: no heading
  h_w /= h_norm;
  const Eigen::Vector3d v_meas = speed * h_w + v_z * Eigen::Vector3d::UnitZ();
  const double var = cfg_.sigma_abs_mps * cfg_.sigma_abs_mps +
                     (cfg_.sigma_rel * speed) * (cfg_.sigma_rel * speed);
  // d h_w / d theta (right perturbation R Exp(theta)): a = R e_x moves by -R [e_x]x theta, and
  // h = P a / |P a| (P: horizontal projection) by (I - h h^T) P da / |P a|.
  Eigen::Matrix3d dh_dtheta = Eigen::Matrix3d::Zero();
  if (cfg_.heading_jacobian) {
    Eigen::Matrix3d P = Eigen::Matrix3d::Identity();
    P(2, 2) = 0;
    dh_dtheta = -(Eigen::Matrix3d::Identity() - h_w * h_w.transpose()) * P * x.R_w_b *
                lins::Skew(Eigen::Vector3d::UnitX()) / h_norm;
  }
  const int k = static_cast<int>(U.cols());
  out.H = Eigen::MatrixXd::Zero(k, lins::kStateDim);
  out.r.resize(k);
  out.R = Eigen::MatrixXd::Identity(k, k) * var;
  for (int i = 0; i < k; ++i) {
    const Eigen::Vector3d u = U.col(i);
    out.H.block<1, 3>(i, lins::kIdxVel) = u.transpose();
    if (cfg_.heading_jacobian)  // r = u^T v - u^T (s h + v_z e_z)
      out.H.block<1, 3>(i, lins::kIdxRot) = -speed * u.transpose() * dh_dtheta;
    out.r[i] = u.dot(x.v_w) - u.dot(v_meas);
    // Huber IRLS weight (header): variance * |r| / (k sigma) beyond k sigma.
    const double gate = cfg_.huber_k * std::sqrt(var);
    if (cfg_.huber_k > 0 && std::abs(out.r[i]) > gate) out.R(i, i) = var * std::abs(out.r[i]) / gate;
  }
  used_rows_ = k;
  last_speed_ = speed;
  return true;
}

}  // namespace vins::fusion
