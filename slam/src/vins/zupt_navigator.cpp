#include "vins/ins/zupt_navigator.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "vins/common/errors.hpp"
#include "vins/ins/rotation.hpp"

namespace vins::ins {

Eigen::Vector3d IntervalRate(const Eigen::Vector3d& w_prev2, const Eigen::Vector3d& w_prev,
                             const Eigen::Vector3d& w, const Eigen::Vector3d& bias, double prev_dt,
                             double dt, bool point, bool coning) {
  if (!point) return w;
  if (!coning) return 0.5 * (w_prev + w);
  // phi / dt (header): the parabola's mean over the interval, or the trapezoid's when the
  // previous spacing differs; plus the coning term, all with bias-corrected rates (the
  // mechanization subtracts the bias from what is returned, so it is added back once).
  const bool even = std::abs(prev_dt - dt) <= 0.1 * dt;
  const Eigen::Vector3d mean = even ? Eigen::Vector3d((-w_prev2 + 8.0 * w_prev + 5.0 * w) / 12.0)
                                    : Eigen::Vector3d(0.5 * (w_prev + w));
  return mean + dt / 12.0 * (w_prev - bias).cross(w - bias);
}

std::string NavigatorConfig::IsValid() const {
  if (!(rate_hz > 0)) return "rate_hz must be > 0";
  if (!(rate_tolerance > 0)) return "rate_tolerance must be > 0";
  if (gravity_mps2 < 0) return "gravity_mps2 must be >= 0 (0: measured)";
  if (covariance_step < 1) return "covariance_step must be >= 1";
  if (min_stance_samples < 1) return "min_stance_samples must be >= 1";
  if (contact_radius_m < 0) return "zupt_contact_radius_m must be >= 0";
  if (!(gap_bridge_s >= 0)) return "gap_bridge_s must be >= 0 (0: off)";
  if (!(gap_relevel_min_deg >= 0)) return "gap_relevel_min_deg must be >= 0";
  if (!(gap_acc_sigma_mps2 > 0)) return "gap_acc_sigma_mps2 must be > 0";
  if (!(std::abs(heading_axis_b.norm() - 1.0) < 1e-6)) return "heading_axis_b must be a unit vector";
  if (heading_source != "foot" && heading_source != "torso")
    return "heading_source '" + heading_source + "' must be foot or torso";
  if (coning_correction && !gyro_point_samples)
    return "coning_correction needs gyro_samples: point (an interval sample carries no coning information)";
  if (!(noise.sigma_acc_mps2 > 0) || !(noise.sigma_gyro_radps > 0) || !(noise.sigma_zupt_mps > 0) ||
      !(noise.sigma_zaru_radps > 0))
    return "filter noise sigmas must be > 0";
  if (noise.sigma_acc_bias_rw < 0 || noise.sigma_gyro_bias_rw < 0 || init.sigma_ba_mps2 < 0 ||
      init.sigma_bg_radps < 0 || !(init.sigma_att_rad > 0))
    return "filter initial/bias sigmas must be >= 0";
  if (zero_angular_rate && !(init.sigma_bg_radps > 0 || noise.sigma_gyro_bias_rw > 0))
    return "zero_angular_rate needs the gyro-bias states (filter.init_sigma_bg_radps > 0)";
  std::string e = alignment.IsValid();
  if (!e.empty()) return e;
  e = detector.IsValid();
  if (!e.empty()) return "zupt: " + e;
  return {};
}

double CheckSampleRate(const Eigen::VectorXd& t, double rate_hz, double tolerance,
                       const std::string& where) {
  if (t.size() < 2) throw InputError(where, "t", "fewer than 2 samples");
  std::vector<double> dt(static_cast<size_t>(t.size() - 1));
  for (Eigen::Index i = 1; i < t.size(); ++i) {
    dt[static_cast<size_t>(i - 1)] = t[i] - t[i - 1];
    if (!(dt[static_cast<size_t>(i - 1)] > 0)) {
      std::ostringstream m;
      m << "time stamps not strictly increasing at sample " << i << " (t=" << t[i] << ")";
      throw InputError(where, "t", m.str());
    }
  }
  std::nth_element(dt.begin(), dt.begin() + static_cast<long>(dt.size() / 2), dt.end());
  const double rate = 1.0 / dt[dt.size() / 2];
  if (std::abs(rate / rate_hz - 1.0) > tolerance) {
    std::ostringstream m;
    m << "median sample rate " << rate << " Hz differs from the config's rate_hz " << rate_hz
      << " Hz by more than " << tolerance * 100 << " %";
    throw InputError(where, "t", m.str());
  }
  return rate;
}

namespace {

/// NavigatorConfig::gap_bridge_s, tilt: gravity from the stance run starting at k. True when
/// the attitude was turned.
bool Relevel(const ImuStream& foot, const std::vector<std::uint8_t>& stance, Eigen::Index k,
             const NavigatorConfig& config, Eskf& filter) {
  // Sum of the specific force in the frame of sample k: the calf pitches through the stance, so
  // each sample is turned by the gyro's rotation since k (R_k^T R_i).
  Eigen::Vector3d f_sum = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_k_i = Eigen::Quaterniond::Identity();
  int m = 0;
  const double g = filter.gravity().g_mps2;
  for (Eigen::Index i = k; i < foot.size() && stance[static_cast<size_t>(i)]; ++i) {
    const Eigen::Vector3d w = foot.gyro.row(i).transpose() - filter.state().bg_b;
    if (i > k) {
      const Eigen::Vector3d w_prev = foot.gyro.row(i - 1).transpose() - filter.state().bg_b;
      q_k_i = (q_k_i * ExpQuat(0.5 * (w_prev + w) * (foot.t[i] - foot.t[i - 1]))).normalized();
    }
    // The IMU circles the sphere centre with the calf: its centripetal acceleration w x (w x l).
    const Eigen::Vector3d f = foot.acc.row(i).transpose() - w.cross(w.cross(config.lever_arm_b));
    if (std::abs(f.norm() - g) > 0.05 * g) continue;  // touchdown impact, push-off
    f_sum += q_k_i * f;
    ++m;
  }
  if (m < 5 || f_sum.norm() <= 0) return false;
  const Eigen::Vector3d up_w = filter.state().q_w_b * f_sum.normalized();  // should be +z
  const double angle = std::acos(std::clamp(up_w.z(), -1.0, 1.0));
  if (angle * 180.0 / M_PI <= config.gap_relevel_min_deg) return false;
  // TRIAD: the measured up onto +z, the lateral axis onto its current heading (the gyro keeps
  // it through the gap: a pitch error about that axis does not move it).
  const Eigen::Matrix3d R = filter.state().q_w_b.toRotationMatrix();
  const Eigen::Vector3d u_b = f_sum.normalized(), a_b = config.heading_axis_b;
  Eigen::Vector3d h_w = R * a_b;
  h_w.z() = 0;
  if (u_b.cross(a_b).norm() < 0.5 || h_w.norm() < 0.5) return false;  // lateral axis too steep
  h_w.normalize();
  Eigen::Matrix3d B, W;
  B.col(0) = u_b;
  B.col(1) = u_b.cross(a_b).normalized();
  B.col(2) = B.col(0).cross(B.col(1));
  W.col(0) = Eigen::Vector3d::UnitZ();
  W.col(1) = Eigen::Vector3d::UnitZ().cross(h_w).normalized();
  W.col(2) = W.col(0).cross(W.col(1));
  filter.state().q_w_b = Eigen::Quaterniond(W * B.transpose()).normalized();
  ErrCov P = filter.P();
  const double s2 = config.alignment.stance_sigma_att_rad * config.alignment.stance_sigma_att_rad;
  P.block<3, kErrDim>(kTheta, 0).setZero();
  P.block<kErrDim, 3>(0, kTheta).setZero();
  P.block<3, 3>(kTheta, kTheta) = Eigen::Vector3d(s2, s2, P(kTheta + 2, kTheta + 2)).asDiagonal();
  filter.set_P(P);
  return true;
}

/// NavigatorConfig::gap_bridge_s, velocity and position. Over a gap one sample's specific force
/// (a touchdown impact, a push-off) would be held for the whole interval: the mechanization
/// takes gravity alone instead, velocity and position continue at the velocity before the gap,
/// and the unknown acceleration enters as white noise of sigma_a: Q of a constant-velocity
/// model, Q_pp = s^2 dt^4/4, Q_pv = s^2 dt^3/2, Q_vv = s^2 dt^2 per axis.
void BridgeGap(const NavigatorConfig& config, double dt, const Eigen::Vector3d& w_interval, int step,
               Eskf& filter) {
  const NavState before = filter.state();
  const Eigen::Vector3d f_gravity = before.q_w_b.inverse() * (-filter.gravity().g_w()) + before.ba_b;
  if (step == 1) filter.Predict(f_gravity, w_interval, dt);
  else filter.PredictStateOnly(f_gravity, w_interval, dt);
  filter.state().v_w = before.v_w;
  filter.state().p_w = before.p_w + before.v_w * dt;
  const double s2 = config.gap_acc_sigma_mps2 * config.gap_acc_sigma_mps2;
  ErrCov P = filter.P();
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  P.block<3, 3>(kP, kP) += s2 * std::pow(dt, 4) / 4.0 * I;
  P.block<3, 3>(kP, kV) += s2 * std::pow(dt, 3) / 2.0 * I;
  P.block<3, 3>(kV, kP) += s2 * std::pow(dt, 3) / 2.0 * I;
  P.block<3, 3>(kV, kV) += s2 * dt * dt * I;
  filter.set_P(P);
}

}  // namespace

ZuptResult RunZuptNavigator(const ImuStream& foot, const std::vector<Gait>& gait,
                            const NavigatorConfig& config, const std::string& where,
                            const RunOptions& options) {
  {
    const std::string e = config.IsValid();
    if (!e.empty()) throw InputError(where, "config", e);
  }
  ZuptResult out;
  out.median_rate_hz = CheckSampleRate(foot.t, config.rate_hz, config.rate_tolerance, where);
  out.detection = DetectStance(foot, gait, config.detector, config.rate_hz, where);
  const bool from_stance = config.alignment.FromStance();
  if (!from_stance) {
    out.alignment = AlignFromStill(foot, config.alignment, config.rate_hz, where);
  } else if (!AlignFromStance(foot, out.detection.stance, config.alignment, config.rate_hz, out.alignment)) {
    if (options.allow_unaligned) {
      out.aligned = false;
      return out;
    }
    throw InputError(where, "imu", "no detected stance of " + std::to_string(config.alignment.window_s) +
                                       " s with a gravity-sized specific force to align on");
  }

  GravityModel gravity;
  // A stance's mean |f| carries centripetal terms of the turning calf: gravity is assumed there.
  const double g_measured = from_stance ? GravityModel{}.g_mps2 : out.alignment.g_measured_mps2;
  gravity.g_mps2 = config.gravity_mps2 > 0 ? config.gravity_mps2 : g_measured;
  out.g_used_mps2 = gravity.g_mps2;
  EskfInit init = config.init;
  if (from_stance) init.sigma_att_rad = std::max(init.sigma_att_rad, config.alignment.stance_sigma_att_rad);
  Eskf filter(config.noise, init, gravity);
  filter.state().q_w_b = out.alignment.q_w_b;
  if (config.alignment.gyro_bias_from_still && !from_stance) filter.state().bg_b = out.alignment.mean_omega_b;

  const Eigen::Index n = foot.size();
  // Still start: from the still window's first sample (still samples are ZUPT-corrected).
  // Stance start: from the stance's middle, where the calf has the stance's mean attitude.
  const Eigen::Index k0 =
      from_stance ? (out.alignment.begin + out.alignment.end) / 2 : out.alignment.begin;
  if (options.store_samples) out.samples.resize(static_cast<size_t>(n));
  auto store = [&](Eigen::Index k) {
    if (!options.store_samples) return;
    NavSample& s = out.samples[static_cast<size_t>(k)];
    s.t = foot.t[k];
    s.p_w = filter.state().p_w;
    s.v_w = filter.state().v_w;
    s.q_w_b = filter.state().q_w_b;
    s.P_diag = filter.P().diagonal();
    s.stance = out.detection.stance[static_cast<size_t>(k)] != 0;
  };
  for (Eigen::Index k = 0; k <= k0; ++k) store(k);  // before the still window: initial state

  const auto onsets = StanceOnsets(out.detection.stance, config.min_stance_samples);
  size_t next_onset = 0;
  while (next_onset < onsets.size() && onsets[next_onset] <= k0) ++next_onset;
  struct OnsetState { Eigen::Index k; double t; Eigen::Vector3d p; double yaw; };
  // The still start is the first stance. A stance start is too: the foot has not moved since
  // the stance's onset, where its first stride therefore begins.
  const Eigen::Index k_first = from_stance ? out.alignment.begin : k0;
  OnsetState last{k_first, foot.t[k_first], filter.state().p_w, HeadingOf(filter.state().q_w_b, config.heading_axis_b)};
  bool have_last = true;

  bool relevel_pending = false;  // a gap was bridged: re-level at the next stance
  const int step = config.covariance_step;
  const double dt_nominal = 1.0 / config.rate_hz;
  for (Eigen::Index k = k0 + 1; k < n; ++k) {
    const double dt = config.nominal_dt ? dt_nominal : foot.t[k] - foot.t[k - 1];
    const Eigen::Vector3d f_b = foot.acc.row(k).transpose();
    const Eigen::Vector3d w_b = foot.gyro.row(k).transpose();
    // The interval's rate (NavigatorConfig::gyro_point_samples, coning_correction): the sample,
    // the trapezoid of two point samples, or the Bortz vector over three.
    const Eigen::Index k2 = k >= 2 ? k - 2 : k - 1;
    const double prev_dt = k >= 2 ? (config.nominal_dt ? dt_nominal : foot.t[k - 1] - foot.t[k2]) : -1.0;
    const Eigen::Vector3d w_interval =
        IntervalRate(foot.gyro.row(k2).transpose(), foot.gyro.row(k - 1).transpose(), w_b,
                     filter.state().bg_b, prev_dt, dt, config.gyro_point_samples, config.coning_correction);
    const bool boundary = step == 1 || (k % step) == 0;
    const bool gap = config.gap_bridge_s > 0 && foot.t[k] - foot.t[k - 1] > config.gap_bridge_s;
    if (gap) {
      BridgeGap(config, dt, w_interval, step, filter);
      relevel_pending = true;
      ++out.gaps_bridged;
    } else if (step == 1) {
      filter.Predict(f_b, w_interval, dt);
    } else {
      filter.PredictStateOnly(f_b, w_interval, dt);
    }
    if (relevel_pending && out.detection.stance[static_cast<size_t>(k)]) {
      relevel_pending = false;
      if (Relevel(foot, out.detection.stance, k, config, filter)) ++out.gap_relevels;
    }
    if (boundary) {
      if (step > 1) filter.PropagateAccumulated();
      if (out.detection.stance[static_cast<size_t>(k)]) {
        if (config.zupt_lever_arm) filter.UpdateZeroVelocityLeverArm(w_b, config.lever_arm_b, config.contact_radius_m);
        else filter.UpdateZeroVelocity();
        if (config.zero_angular_rate) filter.UpdateZeroAngularRate(w_b);
        ++out.zupt_updates;
      }
    }
    store(k);
    // Strides: at each stance onset (state after this sample's update).
    if (next_onset < onsets.size() && onsets[next_onset] == k) {
      ++next_onset;
      OnsetState cur{k, foot.t[k], filter.state().p_w, HeadingOf(filter.state().q_w_b, config.heading_axis_b)};
      if (have_last) {
        StrideResult s;
        s.begin = last.k;
        s.end = k;
        s.t_begin = last.t;
        s.t_end = cur.t;
        s.duration_s = cur.t - last.t;
        s.displacement_w = cur.p - last.p;
        s.heading_change_rad = std::remainder(cur.yaw - last.yaw, 2.0 * M_PI);
        s.cov_p_end = filter.P().block<3, 3>(kP, kP);
        out.strides.push_back(s);
      }
      last = cur;
      have_last = true;
    }
  }
  out.final_state = filter.state();
  return out;
}

}  // namespace vins::ins
