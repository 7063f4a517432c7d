#include "vins/fusion/fusion_switch.hpp"

#include <cmath>

namespace vins::fusion {

std::string SwitchConfig::Validate() const {
  if (!(max_travel_angle_deg >= 0 && max_travel_angle_deg <= 90))
    return "fusion.max_travel_angle_deg must be in [0, 90], got " + std::to_string(max_travel_angle_deg);
  if (!(min_information >= 0)) return "fusion.min_information must be >= 0";
  if (!(min_speed_mps >= 0)) return "fusion.min_speed_mps must be >= 0";
  if (on_scans < 1) return "fusion.on_scans must be >= 1, got " + std::to_string(on_scans);
  if (off_scans < 1) return "fusion.off_scans must be >= 1, got " + std::to_string(off_scans);
  if (!(max_lidar_information >= 0))
    return "fusion.activation.max_lidar_information must be >= 0 (0: the constraint's), got " +
           std::to_string(max_lidar_information);
  return "";
}

std::string ToString(Trigger t) {
  switch (t) {
    case Trigger::kNone: return "none";
    case Trigger::kTravelAlongDegenerate: return "travel_along_degenerate";
    case Trigger::kMultiDirection: return "multi_direction";
    case Trigger::kLowInformation: return "low_information";
  }
  return "?";
}

FusionSwitch::FusionSwitch(const SwitchConfig& cfg) : cfg_(cfg) {}

bool FusionSwitch::Update(const lins::DegeneracyResult& d, int degenerate_dims,
                          const Eigen::Vector3d& v_w) {
  trigger_ = Trigger::kNone;
  if (cfg_.min_information > 0 && d.eig_F[0] < cfg_.min_information) {
    trigger_ = Trigger::kLowInformation;
  } else if (d.degenerate && degenerate_dims > 0) {
    if (degenerate_dims >= 2 && cfg_.multi_direction_always) {
      trigger_ = Trigger::kMultiDirection;
    } else {
      const double speed = v_w.norm();
      // |cos| because a degenerate direction has no sign.
      const double cos_angle = speed > cfg_.min_speed_mps ? std::abs(v_w.dot(d.dir_w)) / speed : 1.0;
      if (cos_angle >= std::cos(cfg_.max_travel_angle_deg * M_PI / 180.0))
        trigger_ = Trigger::kTravelAlongDegenerate;
    }
  }
  if (trigger_ != Trigger::kNone) {
    ++on_count_;
    off_count_ = 0;
    if (!active_ && on_count_ >= cfg_.on_scans) {
      active_ = true;
      ++switches_;
    }
  } else {
    ++off_count_;
    on_count_ = 0;
    if (active_ && off_count_ >= cfg_.off_scans) {
      active_ = false;
      ++switches_;
    }
  }
  return active_;
}

Eigen::Matrix3Xd DegenerateSubspace(const lins::DegeneracyResult& d, double ratio,
                                    double max_information) {
  Eigen::Matrix3Xd U = lins::WeakDirections(d, ratio, max_information);
  for (Eigen::Index i = 0; i < U.cols(); ++i) U.col(i).normalize();
  const bool weak_enough = max_information <= 0 || d.eig_F[0] < max_information;
  if (U.cols() == 0 && d.degenerate && d.dir_w.norm() > 0.5 && weak_enough) {
    U.resize(3, 1);
    U.col(0) = d.dir_w.normalized();
  }
  return U;
}

}  // namespace vins::fusion
