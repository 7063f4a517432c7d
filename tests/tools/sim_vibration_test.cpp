// Torso vibration of the simulator (torso_vibration.hpp): the configured band RMS is what the
// motion carries, nothing while standing, bursts at the touchdowns, invalid parameters named,
// and a vibrating torso's ideal IMU still integrates back to its pose.
#include <gtest/gtest.h>

#include <cmath>

#include "vins/common/errors.hpp"
#include "vins/sim/hermite.hpp"
#include "vins/sim/motion.hpp"
#include "vins/sim/simulator.hpp"
#include "vins/sim/torso_vibration.hpp"

namespace vins::sim {
namespace {

VibrationBand Band(double lo, double hi, Eigen::Vector3d acc, Eigen::Vector3d gyro, bool bursts) {
  VibrationBand b;
  b.lo_hz = lo;
  b.hi_hz = hi;
  b.acc_rms_mps2 = acc;
  b.gyro_rms_rads = gyro;
  b.bursts = bursts;
  return b;
}

// Second difference of the displacement and first difference of the rotation at 1 kHz:
// the body's acceleration [m/s^2] and rate [rad/s] that the vibration adds (small angles).
void Derivatives(const TorsoVibration& v, double t, Eigen::Vector3d* acc, Eigen::Vector3d* rate) {
  const double h = 1e-4;
  Eigen::Vector3d pm, p0, pp, rm, r0, rp;
  v.At(t - h, &pm, &rm);
  v.At(t, &p0, &r0);
  v.At(t + h, &pp, &rp);
  *acc = (pp - 2 * p0 + pm) / (h * h);
  *rate = (rp - rm) / (2 * h);
}

TEST(SimVibration, CarriesTheConfiguredBandRmsOnlyWhileMoving) {
  TorsoVibrationParams p;
  p.bands = {Band(20, 40, {1.0, 0.5, 2.0}, {0.1, 0.05, 0.02}, false),
             Band(2, 5, {0.3, 0.0, 0.4}, {0.0, 0.2, 0.1}, false)};
  auto moving = [](double t) { return SmoothStep(t - 5.0); };  // standing until 5 s
  const TorsoVibration v = TorsoVibration::Build(p, 70.0, {}, moving, 3);
  Eigen::Vector3d ms_a = Eigen::Vector3d::Zero(), ms_w = Eigen::Vector3d::Zero();
  int n = 0;
  for (double t = 7.0; t < 69.0; t += 1e-3, ++n) {
    Eigen::Vector3d a, w;
    Derivatives(v, t, &a, &w);
    ms_a += a.cwiseAbs2();
    ms_w += w.cwiseAbs2();
  }
  const Eigen::Vector3d rms_a = (ms_a / n).cwiseSqrt(), rms_w = (ms_w / n).cwiseSqrt();
  const Eigen::Vector3d want_a(std::hypot(1.0, 0.3), 0.5, std::hypot(2.0, 0.4));
  const Eigen::Vector3d want_w(0.1, std::hypot(0.05, 0.2), std::hypot(0.02, 0.1));
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(rms_a[k], want_a[k], 0.06 * want_a[k]) << "acc axis " << k;
    EXPECT_NEAR(rms_w[k], want_w[k], 0.06 * want_w[k]) << "rate axis " << k;
  }
  Eigen::Vector3d dp, dth;
  for (double t = 0.0; t < 4.99; t += 0.01) {
    v.At(t, &dp, &dth);
    EXPECT_EQ(dp.norm() + dth.norm(), 0.0) << "standing at " << t;
  }
  // No vibration configured: zero everywhere, and not built at all.
  const TorsoVibration none = TorsoVibration::Build({}, 70.0, {}, moving, 3);
  EXPECT_TRUE(none.empty());
  none.At(30.0, &dp, &dth);
  EXPECT_EQ(dp.norm() + dth.norm(), 0.0);
}

TEST(SimVibration, BurstsFollowTheTouchdowns) {
  TorsoVibrationParams p;
  p.bands = {Band(30, 90, {0.0, 0.0, 3.0}, {0.0, 0.0, 0.0}, true)};
  std::vector<double> td;
  for (double t = 1.0; t < 59.0; t += 0.25) td.push_back(t);
  const TorsoVibration v = TorsoVibration::Build(p, 60.0, td, [](double) { return 1.0; }, 9);
  double near = 0, far = 0, all = 0;
  int n_near = 0, n_far = 0, n = 0;
  for (double t = 2.0; t < 58.0; t += 1e-3) {
    Eigen::Vector3d a, w;
    Derivatives(v, t, &a, &w);
    const double since = std::fmod(t - 1.0, 0.25);
    const double a2 = a.z() * a.z();
    all += a2;
    ++n;
    if (since < 0.03) near += a2, ++n_near;
    if (since > 0.12 && since < 0.2) far += a2, ++n_far;
  }
  EXPECT_NEAR(std::sqrt(all / n), 3.0, 0.25) << "normalized to the configured RMS";
  EXPECT_GT(std::sqrt(near / n_near), 2.5 * std::sqrt(far / n_far)) << "a burst at each touchdown";
}

TEST(SimVibration, InvalidParametersNamed) {
  auto why = [](TorsoVibrationParams p) {
    std::string w;
    EXPECT_FALSE(p.IsValid(&w));
    return w;
  };
  TorsoVibrationParams p;
  p.bands = {Band(70, 300, {1, 1, 1}, {0, 0, 0}, true)};
  EXPECT_NE(why(p).find("hi_hz"), std::string::npos);  // above what the 500 Hz table holds
  p.bands = {Band(20, 40, {-1, 1, 1}, {0, 0, 0}, true)};
  EXPECT_NE(why(p).find("acc_rms_mps2"), std::string::npos);
  p.bands = {Band(40, 20, {1, 1, 1}, {0, 0, 0}, true)};
  EXPECT_NE(why(p).find("lo_hz"), std::string::npos);
  p.bands = {};
  p.burst_width_s = -0.01;
  EXPECT_NE(why(p).find("burst_width_s"), std::string::npos);
  EXPECT_THROW(TorsoVibration::Build(p, 10, {}, [](double) { return 1.0; }, 1), InputError);
}

// The vibration is part of the torso pose: the ideal IMU (from the pose's derivatives) still
// integrates back to it, and it adds the configured rate to the smooth trot.
TEST(SimVibration, VibratingTorsoImuIntegratesToItsPose) {
  Route r;
  r.waypoints_w = {{0, 0}, {20, 0}};
  r.schedule = {{Gait::kRun, 18.0, 1.5, 0.0}};
  MotionOptions o;
  o.torso_vibration.bands = {Band(5, 20, {0.5, 0.5, 1.0}, {0.2, 0.2, 0.05}, true),
                             Band(20, 80, {1.5, 1.0, 2.0}, {0.08, 0.08, 0.03}, true)};
  const Trajectory smooth = Trajectory::Build(r, {}, GaitTable::Go1Defaults(), 4);
  const Trajectory vib = Trajectory::Build(r, o, GaitTable::Go1Defaults(), 4);
  const double t0 = 6.0, dt = 1e-3;
  const int n = 4000;
  const IdealImuSignal sig = IdealTorsoSignal(vib, t0, dt, n + 1);
  const IdealImuSignal ref = IdealTorsoSignal(smooth, t0, dt, n + 1);
  const double extra_rate = std::sqrt((sig.omega_s - ref.omega_s).rowwise().squaredNorm().mean());
  EXPECT_NEAR(extra_rate, std::sqrt(0.2 * 0.2 * 2 + 0.05 * 0.05 + 0.08 * 0.08 * 2 + 0.03 * 0.03), 0.08);
  Eigen::Vector3d p = vib.TorsoPose(t0).p_w;
  Eigen::Vector3d v = (vib.TorsoPose(t0 + dt).p_w - vib.TorsoPose(t0 - dt).p_w) / (2 * dt);
  Eigen::Quaterniond q = vib.TorsoPose(t0).q_w;
  double max_p = 0, max_att = 0;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d a = q * Eigen::Vector3d(sig.f_s.row(k).transpose()) + Eigen::Vector3d(0, 0, -kGravity);
    if (k == 0) v -= 0.5 * a * dt;
    v += a * dt;
    p += v * dt;
    const Eigen::Vector3d rv = 0.5 * (sig.omega_s.row(k) + sig.omega_s.row(k + 1)).transpose() * dt;
    if (rv.norm() > 0) q = q * Eigen::Quaterniond(Eigen::AngleAxisd(rv.norm(), rv.normalized()));
    q.normalize();
    const Pose truth = vib.TorsoPose(t0 + (k + 1) * dt);
    max_p = std::max(max_p, (p - truth.p_w).norm());
    max_att = std::max(max_att, Eigen::AngleAxisd(truth.q_w.conjugate() * q).angle());
  }
  EXPECT_LT(max_p, 0.02);
  EXPECT_LT(max_att, 2e-3);
}

}  // namespace
}  // namespace vins::sim
