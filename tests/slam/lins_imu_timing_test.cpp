// LINS's IMU timing (imu.delay_s, imu.samples) against a synthetic truth: a torso yawing like a
// gait, sampled the way a MEMS IMU samples it (point samples of its low-passed, hence delayed,
// rate). Only the matching model follows the true attitude.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "vins/common/errors.hpp"
#include "vins/lins/lins_config_yaml.hpp"
#include "vins/lins/lins_odometry.hpp"

namespace vins::lins {
namespace {

constexpr double kRateHz = 200;
constexpr double kStart = 1.6;    // [s] still before (initialization), yawing after
constexpr double kAmp = 1.0;      // [rad/s] yaw-rate amplitude (a walking torso: ~0.3-1 rad/s)
constexpr double kFreq = 2.0;     // [Hz] gait frequency
constexpr double kDelay = 0.0035; // [s] group delay of a 2nd-order low-pass at 64 Hz: sqrt(2)/(2 pi 64)

double TrueRate(double t) { return t <= kStart ? 0.0 : kAmp * std::sin(2 * M_PI * kFreq * (t - kStart)); }
double TrueYaw(double t) {
  return t <= kStart ? 0.0 : kAmp / (2 * M_PI * kFreq) * (1 - std::cos(2 * M_PI * kFreq * (t - kStart)));
}

/// Largest |yaw error| [rad] at the scan ends over 1.5 s of yawing, IMU-only (empty sweeps).
double MaxYawError(const std::string& samples, double delay_s) {
  LinsConfig cfg;
  cfg.imu_timing.samples = samples;
  cfg.imu_timing.delay_s = delay_s;
  cfg.failure.max_bad_scans = 1000;  // every sweep is empty: propagation only
  EXPECT_EQ(cfg.Validate(), "");
  LinsOdometry lins(cfg);
  const Eigen::Vector3d f(0, 0, cfg.gravity_mps2);  // yaw about the vertical: f stays put
  // The sample stamped t is the rate at t - kDelay, at that instant (a point sample).
  for (int k = 0; k <= static_cast<int>(3.5 * kRateHz); ++k) {
    const double t = k / kRateHz;
    lins.AddImu({t, f, Eigen::Vector3d(0, 0, TrueRate(t - kDelay))});
  }
  double worst = 0;
  double yaw0 = 0;
  for (int s = 0; s < 17; ++s) {
    RawScan scan;
    scan.t0 = 1.4 + 0.1 * s;
    scan.duration_s = 0.1;
    const ScanResult r = lins.ProcessScan(scan);
    EXPECT_TRUE(r.has_pose) << "sweep " << s;
    const Eigen::Matrix3d& R = lins.state().R_w_b;
    const double yaw = std::atan2(R(1, 0), R(0, 0));
    if (s == 0) { yaw0 = yaw; continue; }
    worst = std::max(worst, std::abs(std::remainder(yaw - yaw0 - TrueYaw(r.t), 2 * M_PI)));
  }
  return worst;
}

TEST(LinsImuTiming, DelayedPointSamplesFollowTheTrueAttitude) {
  const double matched = MaxYawError("point", kDelay);
  const double no_delay = MaxYawError("point", 0.0);
  const double zoh = MaxYawError("interval", 0.0);
  // The lag of a model that ignores the delay (and holds each sample forward, half a period
  // more) is a yaw error of about amplitude x lag: 3.5 and 6 mrad here.
  EXPECT_LT(matched, 2e-4) << "point samples, delay modelled";
  EXPECT_GT(no_delay, 2.5e-3) << "point samples, delay ignored";
  EXPECT_GT(zoh, 4.5e-3) << "zero-order hold, delay ignored";
  EXPECT_GT(zoh, no_delay);
}

TEST(LinsImuTiming, FeedImuThroughWaitsForTheDelayedSamples) {
  LinsConfig cfg;
  cfg.imu_timing.delay_s = 0.02;
  LinsOdometry lins(cfg);
  ImuStream imu;
  imu.Resize(100);
  for (Eigen::Index k = 0; k < imu.size(); ++k) {
    imu.t[k] = 0.005 * k;
    imu.acc.row(k) = Eigen::RowVector3d(0, 0, 9.8);
    imu.gyro.row(k).setZero();
  }
  Eigen::Index next = 0;
  // A sweep ending at 0.298 s needs the motion up to then: through the first sample stamped at
  // or after 0.318 s (k = 64, stamped 0.32 s); without the delay it would stop at k = 60.
  ASSERT_TRUE(FeedImuThrough(lins, imu, next, 0.298));
  EXPECT_EQ(next, 65);
  // The last sample is stamped 0.495 s: it covers the motion up to 0.475 s.
  EXPECT_TRUE(FeedImuThrough(lins, imu, next, 0.474));
  EXPECT_EQ(next, 100);
  EXPECT_FALSE(FeedImuThrough(lins, imu, next, 0.476));
}

TEST(LinsImuTiming, ConfigKeysAreReadAndChecked) {
  const std::string base = testing::TempDir() + "lins_imu_timing.yaml";
  auto write = [&](const std::string& imu_extra) {
    std::ofstream(base) << "lins:\n  extrinsic: {p_b_lidar: [0, 0, 0], rpy_b_lidar_deg: [0, 0, 0]}\n"
                        << "  imu:\n    acc_noise_density: 2.0e-3\n" << imu_extra;
  };
  write("    delay_s: 0.0035\n    samples: point\n");
  const LinsConfig c = LoadLinsConfig(base);
  EXPECT_DOUBLE_EQ(c.imu_timing.delay_s, 0.0035);
  EXPECT_EQ(c.imu_timing.samples, "point");
  LinsConfig bad;
  bad.imu_timing.samples = "spline";
  EXPECT_NE(bad.Validate().find("imu.samples"), std::string::npos) << bad.Validate();
  bad = LinsConfig();
  bad.imu_timing.delay_s = -0.001;
  EXPECT_NE(bad.Validate().find("imu.delay_s"), std::string::npos) << bad.Validate();
  write("    delay_s: 0.5\n");
  try {
    LoadLinsConfig(base);
    ADD_FAILURE() << "a 0.5 s delay was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("imu.delay_s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vins::lins
