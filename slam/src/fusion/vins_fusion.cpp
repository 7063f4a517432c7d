#include "vins/fusion/vins_fusion.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace vins::fusion {

std::string VirtualImuCompute::Validate() const {
  if (!(warmup_s > 0)) return "virtual_imu.warmup_s must be > 0";
  if (!(chunk_s > 0)) return "virtual_imu.chunk_s must be > 0";
  if (!(idle_off_s >= 0)) return "virtual_imu.idle_off_s must be >= 0";
  if (!(horizon_s > 0)) return "virtual_imu.horizon_s must be > 0";
  return {};
}

std::string FusionConfig::Validate() const {
  std::string e = activation.Validate();
  if (!e.empty()) return e;
  e = virtual_imu.Validate();
  if (!e.empty()) return e;
  e = constraint.Validate();
  if (!e.empty()) return e;
  return stride_scale.Validate();  // also when off: a bad value is named, not kept for later
}

FusionConfig ParseFusionConfig(YamlMap& fusion) {
  FusionConfig c;
  YamlMap a = fusion.Child("activation");
  a.Read("max_travel_angle_deg", c.activation.max_travel_angle_deg);
  a.Read("min_information", c.activation.min_information);
  a.Read("min_speed_mps", c.activation.min_speed_mps);
  a.Read("multi_direction_always", c.activation.multi_direction_always);
  a.Read("on_scans", c.activation.on_scans);
  a.Read("off_scans", c.activation.off_scans);
  a.Read("max_lidar_information", c.activation.max_lidar_information);
  a.Finish();
  YamlMap k = fusion.Child("constraint");
  k.Read("subspace_ratio", c.constraint.subspace_ratio);
  k.Read("max_lidar_information", c.constraint.max_lidar_information);
  k.Read("sigma_abs_mps", c.constraint.sigma_abs_mps);
  k.Read("sigma_rel", c.constraint.sigma_rel);
  k.Read("max_stride_age_s", c.constraint.max_stride_age_s);
  k.Read("latency_s", c.constraint.latency_s);
  k.Read("window_s", c.constraint.window_s);
  k.Read("max_stride_s", c.constraint.max_stride_s);
  k.Read("huber_k", c.constraint.huber_k);
  k.Read("heading_jacobian", c.constraint.heading_jacobian);
  k.Read("merge_below_m", c.constraint.merge_below_m);
  k.Finish();
  if (fusion.Has("stride_scale")) {
    YamlMap s = fusion.Child("stride_scale");
    s.Read("enabled", c.stride_scale.enabled);
    s.Read("virtual_foot_only", c.stride_scale.virtual_foot_only);
    s.Read("min_distance_m", c.stride_scale.min_distance_m);
    s.Read("window_m", c.stride_scale.window_m);
    s.Read("max_correction", c.stride_scale.max_correction);
    s.Read("min_run_age_s", c.stride_scale.min_run_age_s);
    s.Read("max_gap_s", c.stride_scale.max_gap_s);
    s.Finish();
  }
  if (fusion.Has("virtual_imu")) {
    YamlMap v = fusion.Child("virtual_imu");
    v.Read("on_demand", c.virtual_imu.on_demand);
    v.Read("warmup_s", c.virtual_imu.warmup_s);
    v.Read("chunk_s", c.virtual_imu.chunk_s);
    v.Read("idle_off_s", c.virtual_imu.idle_off_s);
    v.Read("horizon_s", c.virtual_imu.horizon_s);
    v.Finish();
  }
  const std::filesystem::path dir = std::filesystem::path(fusion.file()).parent_path();
  auto resolve = [&](const std::string& key, std::string& value) {
    if (!fusion.Read(key, value)) return;
    std::filesystem::path p(value);
    if (p.is_relative()) p = dir / p;
    value = p.lexically_normal().string();
  };
  resolve("vins_config", c.vins_config);
  resolve("virtual_vins_config", c.virtual_vins_config);
  resolve("foot_sync_config", c.foot_sync_config);
  fusion.Finish();
  const std::string err = c.Validate();
  if (!err.empty()) throw InputError(fusion.file(), "fusion", err);
  return c;
}

VinsFusion::VinsFusion(const FusionConfig& cfg, StrideVelocityTrack track)
    : cfg_(cfg),
      track_(std::move(track)),
      switch_(cfg.activation),
      constraint_(cfg.constraint, &track_),
      scale_(cfg.stride_scale) {
  track_.MergeSplitStrides(cfg.constraint.merge_below_m, cfg.constraint.max_stride_s);
}

double VinsFusion::SwitchInformationCap() const {
  // Hysteresis in lambda too: switching on takes the activation's cap, staying on the
  // constraint's. Off in a corridor, the LiDAR's wrong matches themselves raise lambda above
  // the activation cap (seed-5 corridor: 8-10 -> 25-29), which would keep VINS off for good.
  const double a = cfg_.activation.max_lidar_information, k = cfg_.constraint.max_lidar_information;
  if (switch_.active() || a <= 0) return k;
  return k <= 0 ? a : std::min(a, k);
}

bool VinsFusion::Linearize(const lins::NavState& x, const lins::DegeneracyResult& degeneracy,
                           lins::LinearizedMeasurement& out) {
  // A new scan: its state time differs from the last record's. Decide once per scan.
  if (log_.empty() || std::abs(log_.back().t - x.t) > 1e-9) {
    const int dims = static_cast<int>(
        DegenerateSubspace(degeneracy, cfg_.constraint.subspace_ratio, SwitchInformationCap()).cols());
    FusionScanLog rec;
    rec.t = x.t;
    rec.active = switch_.Update(degeneracy, dims, x.v_w);
    rec.trigger = switch_.last_trigger();
    log_.push_back(rec);
    if (source_) source_(x.t, rec.active, track_);
    scale_.Update(track_, x.t - cfg_.constraint.latency_s);  // the strides final by now
    log_.back().speed_scale = scale_.scale();
    constraint_.SetSpeedScale(scale_.scale());
    constraint_.BeginScan(rec.active);
  }
  const bool used = constraint_.Linearize(x, degeneracy, out);
  log_.back().rows = constraint_.used_rows();
  log_.back().speed = used ? constraint_.last_speed() : 0.0;
  return used;
}

void VinsFusion::Commit(const lins::NavState& x_post) {
  // Held by the LiDAR alone: the switch saw no trigger and VINS is off (no rows this scan).
  const bool good = !log_.empty() && std::abs(log_.back().t - x_post.t) < 1e-9 &&
                    log_.back().trigger == Trigger::kNone && !log_.back().active;
  scale_.AddPose(x_post.t, x_post.p_w, good);
}

const FusionScanLog* VinsFusion::Find(double t) const {
  auto it = std::lower_bound(log_.begin(), log_.end(), t - 1e-9,
                             [](const FusionScanLog& l, double tq) { return l.t < tq; });
  if (it == log_.end() || std::abs(it->t - t) > 1e-9) return nullptr;
  return &*it;
}

}  // namespace vins::fusion
