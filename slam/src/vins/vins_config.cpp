#include "vins/ins/vins_config.hpp"

#include <vector>

namespace vins::ins {

namespace {
DetectorParams ParseDetector(YamlMap m) {
  DetectorParams p;
  std::string kind = "shoe", mode = "fixed";
  m.Read("detector", kind);
  if (kind == "shoe") p.kind = DetectorKind::kShoe;
  else if (kind == "mean_angular_rate") p.kind = DetectorKind::kMeanAngularRate;
  else m.Fail("detector", "unknown detector '" + kind + "' (shoe | mean_angular_rate)");
  m.Read("window", p.window);
  m.Read("block_windows", p.block_windows);
  m.Read("sigma_a_mps2", p.sigma_a_mps2);
  m.Read("sigma_w_radps", p.sigma_w_radps);
  m.Read("g_mps2", p.g_mps2);
  m.Read("threshold_mode", mode);
  if (mode == "fixed") p.mode = ThresholdMode::kFixed;
  else if (mode == "adaptive") p.mode = ThresholdMode::kAdaptive;
  else m.Fail("threshold_mode", "unknown mode '" + mode + "' (fixed | adaptive)");
  m.Read("threshold", p.threshold);
  m.Read("adaptive_window_s", p.adaptive_window_s);
  m.Read("adaptive_causal", p.adaptive_causal);
  m.Read("adaptive_margin_log10", p.adaptive_margin_log10);
  m.Read("min_threshold", p.min_threshold);
  m.Read("max_threshold", p.max_threshold);
  m.Read("min_stance_s", p.min_stance_s);
  m.Finish();
  const std::string e = p.IsValid();
  if (!e.empty()) m.Fail("detector", e);
  return p;
}
}  // namespace

NavigatorConfig ParseNavigatorConfig(YamlMap& root) {
  NavigatorConfig c;
  root.Read("rate_hz", c.rate_hz);
  root.Read("rate_tolerance", c.rate_tolerance);
  root.Read("nominal_dt", c.nominal_dt);
  {
    std::string conv = "interval";
    root.Read("gyro_samples", conv);
    if (conv != "interval" && conv != "point")
      root.Fail("gyro_samples", "'" + conv + "' must be interval or point");
    c.gyro_point_samples = conv == "point";
  }
  root.Read("coning_correction", c.coning_correction);
  root.Read("gravity_mps2", c.gravity_mps2);
  root.Read("zero_angular_rate", c.zero_angular_rate);
  root.Read("covariance_step", c.covariance_step);
  root.Read("min_stance_samples", c.min_stance_samples);
  root.Read("gap_bridge_s", c.gap_bridge_s);
  root.Read("gap_relevel_min_deg", c.gap_relevel_min_deg);
  root.Read("gap_acc_sigma_mps2", c.gap_acc_sigma_mps2);
  std::vector<double> axis;
  root.Read("heading_source", c.heading_source);
  if (root.ReadNumbers("heading_axis_b", 3, axis)) c.heading_axis_b = Eigen::Vector3d(axis[0], axis[1], axis[2]);
  root.Read("zupt_lever_arm", c.zupt_lever_arm);
  std::vector<double> lever;
  if (root.ReadNumbers("zupt_lever_arm_b_m", 3, lever)) c.lever_arm_b = Eigen::Vector3d(lever[0], lever[1], lever[2]);
  root.Read("zupt_contact_radius_m", c.contact_radius_m);
  {
    YamlMap a = root.Child("alignment");
    a.Read("window_s", c.alignment.window_s);
    a.Read("search_s", c.alignment.search_s);
    a.Read("max_gyro_radps", c.alignment.max_gyro_radps);
    a.Read("max_acc_std_mps2", c.alignment.max_acc_std_mps2);
    a.Read("gyro_bias_from_still", c.alignment.gyro_bias_from_still);
    a.Read("still_change_sigmas", c.alignment.still_change_sigmas);
    a.Read("mode", c.alignment.mode);
    a.Read("stance_sigma_att_rad", c.alignment.stance_sigma_att_rad);
    a.Finish();
  }
  {
    YamlMap f = root.Child("filter");
    f.Read("sigma_acc_mps2", c.noise.sigma_acc_mps2);
    f.Read("sigma_gyro_radps", c.noise.sigma_gyro_radps);
    f.Read("sigma_acc_bias_rw", c.noise.sigma_acc_bias_rw);
    f.Read("sigma_gyro_bias_rw", c.noise.sigma_gyro_bias_rw);
    f.Read("sigma_zupt_mps", c.noise.sigma_zupt_mps);
    f.Read("sigma_zaru_radps", c.noise.sigma_zaru_radps);
    std::string ps = "standard";
    f.Read("position_step", ps);
    if (ps == "standard") c.noise.position_step = PositionStep::kStandard;
    else if (ps == "pyshoe") c.noise.position_step = PositionStep::kPyShoe;
    else f.Fail("position_step", "standard or pyshoe, got '" + ps + "'");
    f.Read("init_sigma_p_m", c.init.sigma_p_m);
    f.Read("init_sigma_v_mps", c.init.sigma_v_mps);
    f.Read("init_sigma_att_rad", c.init.sigma_att_rad);
    f.Read("init_sigma_ba_mps2", c.init.sigma_ba_mps2);
    f.Read("init_sigma_bg_radps", c.init.sigma_bg_radps);
    f.Finish();
  }
  {
    YamlMap z = root.Child("zupt");
    std::string def = "walk";
    z.Read("default_gait", def);
    c.detector.default_gait = ParseGait(def, z.KeyPath("default_gait"));
    YamlMap gaits = z.Child("gaits");
    if (gaits.node() && gaits.node().IsMap()) {
      for (const auto& kv : gaits.node()) {
        const std::string name = kv.first.as<std::string>();
        const Gait g = ParseGait(name, gaits.KeyPath(name));
        c.detector.per_gait[g] = ParseDetector(gaits.Child(name));
      }
    }
    gaits.Finish();
    z.Finish();
  }
  const std::string e = c.IsValid();
  if (!e.empty()) root.Fail("", e);
  return c;
}

}  // namespace vins::ins
