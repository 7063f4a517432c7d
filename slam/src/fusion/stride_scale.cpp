#include "vins/fusion/stride_scale.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace vins::fusion {

std::string StrideScaleConfig::Validate() const {
  if (!(min_distance_m > 0)) return "fusion.stride_scale.min_distance_m must be > 0";
  if (!(window_m >= min_distance_m))
    return "fusion.stride_scale.window_m must be >= min_distance_m, got " + std::to_string(window_m);
  if (!(max_correction > 0 && max_correction < 1))
    return "fusion.stride_scale.max_correction must be in (0, 1), got " + std::to_string(max_correction);
  if (!(min_run_age_s >= 0)) return "fusion.stride_scale.min_run_age_s must be >= 0";
  if (!(max_gap_s > 0)) return "fusion.stride_scale.max_gap_s must be > 0";
  return "";
}

StrideScaleCalibration::StrideScaleCalibration(const StrideScaleConfig& cfg) : cfg_(cfg) {}

void StrideScaleCalibration::AddPose(double t, const Eigen::Vector3d& p_w, bool lidar_good) {
  if (!cfg_.enabled) return;
  if (!poses_.empty() && !(t > poses_.back().t)) return;  // a repeated scan time: keep the first
  poses_.push_back({t, p_w, lidar_good});
  // A stride is at most a few seconds long and is taken within seconds of its end.
  constexpr double kKeepS = 30.0;
  while (!poses_.empty() && poses_.front().t < t - kKeepS) poses_.pop_front();
}

bool StrideScaleCalibration::Chord(double t_begin, double t_end, double& d_xy) const {
  if (poses_.size() < 2 || t_begin < poses_.front().t || t_end > poses_.back().t) return false;
  auto after = [&](double t) {
    return std::lower_bound(poses_.begin(), poses_.end(), t,
                            [](const Pose& p, double tq) { return p.t < tq; });
  };
  auto ib = after(t_begin), ie = after(t_end);
  if (ib == poses_.begin()) ib = poses_.begin() + 1;  // t_begin == front().t
  for (auto it = ib - 1; it <= ie; ++it)  // ie is inside: t_end <= the newest pose's time
    if (!it->good) return false;
  auto at = [&](std::deque<Pose>::const_iterator hi, double t) -> Eigen::Vector3d {
    if (hi == poses_.begin()) return hi->p_w;
    auto lo = hi - 1;
    const double a = (t - lo->t) / (hi->t - lo->t);
    return (1 - a) * lo->p_w + a * hi->p_w;
  };
  d_xy = (at(ie, t_end) - at(ib, t_begin)).head<2>().norm();
  return true;
}

void StrideScaleCalibration::Update(const StrideVelocityTrack& track, double t_final) {
  if (!cfg_.enabled) return;
  // The track is sorted by t_end: start after the last stride taken, stop at the first not final.
  const std::vector<ins::StrideResult>& all = track.strides();
  auto it = std::upper_bound(all.begin(), all.end(), last_t_end_,
                             [](double t, const ins::StrideResult& s) { return t < s.t_end; });
  bool changed = false;
  for (; it != all.end() && it->t_end <= t_final; ++it) {
    const ins::StrideResult& s = *it;
    last_t_end_ = s.t_end;
    const double t_begin = s.t_end - s.duration_s;
    if (t_begin - prev_t_end_ > cfg_.max_gap_s) run_start_ = t_begin;  // a new VINS run
    prev_t_end_ = s.t_end;
    if (s.t_end < run_start_ + cfg_.min_run_age_s) continue;  // its filter is still young
    const double d_vins = s.displacement_w.head<2>().norm();
    double d_lins = 0;
    if (s.duration_s <= 0 || d_vins < 0.05) continue;  // standing: nothing to scale
    if (!Chord(t_begin, s.t_end, d_lins)) continue;
    pairs_.push_back({d_lins, d_vins});
    sum_vins_ += d_vins;
    while (pairs_.size() > 1 && sum_vins_ - pairs_.front().d_vins >= cfg_.window_m) {
      sum_vins_ -= pairs_.front().d_vins;
      pairs_.pop_front();
    }
    changed = true;
  }
  if (changed && sum_vins_ >= cfg_.min_distance_m) {
    // The median ratio (header): a split stance's swing half must not move k.
    std::vector<double> r;
    r.reserve(pairs_.size());
    for (const Pair& p : pairs_) r.push_back(p.d_lins / p.d_vins);
    std::nth_element(r.begin(), r.begin() + r.size() / 2, r.end());
    scale_ = std::clamp(r[r.size() / 2], 1.0 - cfg_.max_correction, 1.0 + cfg_.max_correction);
  }
}

}  // namespace vins::fusion
