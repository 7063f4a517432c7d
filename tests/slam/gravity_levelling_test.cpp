// Levelling by the run's own gravity (gravity_levelling.hpp) against synthetic truth: a torso
// walking circles (every heading) or a straight line (one heading), its accelerometer with a
// constant bias and white noise, and the run's attitudes and velocities in a world tilted by a
// known rotation (what a still start leaves: δθ = A δb_a).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "vins/common/errors.hpp"
#include "vins/lins/gravity_levelling.hpp"

namespace {

using vins::lins::EstimateGravityLevel;
using vins::lins::LevellingConfig;
using vins::lins::LevellingPose;

constexpr double kG = 9.80665;

struct Synthetic {
  vins::ImuStream imu;
  std::vector<LevellingPose> poses;  // in the tilted world
};

/// `circle`: radius 8 m at 0.8 m/s (0.1 rad/s of yaw); else a straight line along x, its heading
/// wandering by `yaw_wander_rad` over 40 s. Both with 1.8 Hz vertical bobbing (1 cm) and pitch
/// sway (10 mrad), like a walking torso. `v_noise_mps`: white noise on the poses' velocities (a
/// filter's velocity error), which sets the fit's residual as in a real run.
Synthetic Walk(bool circle, double duration_s, const Eigen::Matrix3d& R_tilt, const Eigen::Vector3d& ba_b,
               unsigned seed, double yaw_wander_rad = 0.0, double v_noise_mps = 0.0) {
  const double v = 0.8, r = 8.0, w = v / r, f_gait = 2 * M_PI * 1.8, hz = 0.01, pitch = 0.01;
  const Eigen::Vector3d g_true(0, 0, -kG);
  auto truth = [&](double t, Eigen::Matrix3d& R, Eigen::Vector3d& vel, Eigen::Vector3d& acc) {
    const double psi = circle ? w * t : yaw_wander_rad * std::sin(2 * M_PI * t / 40.0);
    vel = circle ? Eigen::Vector3d(v * std::cos(psi), v * std::sin(psi), 0) : Eigen::Vector3d(v, 0, 0);
    acc = circle ? Eigen::Vector3d(-v * w * std::sin(psi), v * w * std::cos(psi), 0) : Eigen::Vector3d::Zero();
    vel.z() = hz * f_gait * std::cos(f_gait * t);
    acc.z() = -hz * f_gait * f_gait * std::sin(f_gait * t);
    R = (Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(pitch * std::sin(f_gait * t + 1.0), Eigen::Vector3d::UnitY()))
            .toRotationMatrix();
  };
  Synthetic s;
  const int n = static_cast<int>(duration_s * 200);
  s.imu.nominal_rate_hz = 200;
  s.imu.Resize(n);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 175e-6 * kG * std::sqrt(100.0));  // BMI088 density x sqrt(bandwidth)
  Eigen::Matrix3d R;
  Eigen::Vector3d vel, acc;
  for (int i = 0; i < n; ++i) {
    const double t = i / 200.0;
    truth(t, R, vel, acc);
    s.imu.t[i] = t;
    const Eigen::Vector3d f = R.transpose() * (acc - g_true) + ba_b;  // f = R^T (a - g) + b_a
    s.imu.acc.row(i) = (f + Eigen::Vector3d(noise(rng), noise(rng), noise(rng))).transpose();
    s.imu.gyro.row(i).setZero();
    if (i % 20 == 0) {  // 10 Hz poses, in the tilted world
      LevellingPose p;
      p.t = t;
      p.R_w_b = R_tilt * R;
      p.v_w = R_tilt * vel + v_noise_mps * Eigen::Vector3d(noise(rng), noise(rng), noise(rng)) / noise.stddev();
      s.poses.push_back(p);
    }
  }
  return s;
}

Eigen::Matrix3d Tilt(double mrad_x, double mrad_y) {
  return Eigen::AngleAxisd(std::hypot(mrad_x, mrad_y) * 1e-3, Eigen::Vector3d(mrad_x, mrad_y, 0).normalized())
      .toRotationMatrix();
}

/// Angle [mrad] between the levelled world's vertical and the truth's.
double VerticalErrorMrad(const Eigen::Matrix3d& R_level, const Eigen::Matrix3d& R_tilt) {
  const Eigen::Vector3d z = R_level * R_tilt * Eigen::Vector3d::UnitZ();
  return 1e3 * std::acos(std::min(1.0, z.z()));
}

TEST(GravityLevelling, RecoversTheTiltAndTheBiasFromEveryHeading) {
  const Eigen::Matrix3d R_tilt = Tilt(4.0, -5.0);  // 6.4 mrad, what a 6.5 mg bias leaves
  const Eigen::Vector3d ba(0.05, 0.06, -0.03);     // [m/s^2] ~5 mg
  const Synthetic s = Walk(true, 200.0, R_tilt, ba, 7);
  const auto lev = EstimateGravityLevel(s.poses, s.imu, kG, LevellingConfig{});
  ASSERT_TRUE(lev.applied) << lev.reason;
  EXPECT_NEAR(lev.tilt_mrad, 1e3 * std::acos((R_tilt * Eigen::Vector3d::UnitZ()).z()), 0.05);
  EXPECT_LT(VerticalErrorMrad(lev.R_level, R_tilt), 0.05);
  EXPECT_LT((lev.ba_b - ba).norm(), 2e-3);                 // 0.2 mg
  EXPECT_NEAR((lev.R_level * lev.g_w).normalized().z(), -1.0, 1e-12);
  EXPECT_GT(lev.tilt_std_mrad, 0.0);
  EXPECT_LT(lev.tilt_std_mrad, 0.05);
  // Untilted: the correction is below its own noise.
  const Synthetic level_world = Walk(true, 200.0, Eigen::Matrix3d::Identity(), ba, 8);
  const auto flat = EstimateGravityLevel(level_world.poses, level_world.imu, kG, LevellingConfig{});
  ASSERT_TRUE(flat.applied);
  EXPECT_LT(flat.tilt_mrad, 3 * flat.tilt_std_mrad + 0.01);
}

/// The samples i of `s` for which keep(i) holds; no nominal rate.
template <class Keep>
vins::ImuStream KeepSamples(const vins::ImuStream& s, Keep keep) {
  std::vector<Eigen::Index> idx;
  for (Eigen::Index i = 0; i < s.size(); ++i)
    if (keep(i)) idx.push_back(i);
  vins::ImuStream out;
  out.Resize(static_cast<Eigen::Index>(idx.size()));
  for (Eigen::Index k = 0; k < out.size(); ++k) {
    out.t[k] = s.t[idx[k]];
    out.acc.row(k) = s.acc.row(idx[k]);
    out.gyro.row(k) = s.gyro.row(idx[k]);
  }
  return out;
}

TEST(GravityLevelling, AStreamWithoutANominalRateIsCheckedForGapsAtItsOwnRate) {
  // A 50 Hz stream that does not say its rate: each window has all its samples, so every window
  // is used (a fixed 200 Hz guess would call each one half empty and refuse them all).
  const Eigen::Matrix3d R_tilt = Tilt(4.0, -5.0);
  const Eigen::Vector3d ba(0.05, 0.06, -0.03);
  const Synthetic s = Walk(true, 200.0, R_tilt, ba, 7);
  const vins::ImuStream slow = KeepSamples(s.imu, [](Eigen::Index i) { return i % 4 == 0; });
  ASSERT_EQ(slow.nominal_rate_hz, 0.0);
  const auto full = EstimateGravityLevel(s.poses, s.imu, kG, LevellingConfig{});
  const auto lev = EstimateGravityLevel(s.poses, slow, kG, LevellingConfig{});
  ASSERT_TRUE(lev.applied) << lev.reason;
  EXPECT_EQ(lev.windows, full.windows);
  EXPECT_LT(VerticalErrorMrad(lev.R_level, R_tilt), 0.1);
  // A stream with a gap still loses the windows inside it.
  const Eigen::Index from = slow.size() / 2, cut = 20 * 50;  // 20 s missing in the middle
  const vins::ImuStream gap = KeepSamples(slow, [&](Eigen::Index i) { return i < from || i >= from + cut; });
  const auto holed = EstimateGravityLevel(s.poses, gap, kG, LevellingConfig{});
  EXPECT_LE(holed.windows, full.windows - 9);  // 2 s windows: at least 9 of the 10 in the gap
}

TEST(GravityLevelling, AStraightWalkCannotTellTheBiasFromTheTiltAndIsLeftAlone) {
  const Eigen::Matrix3d R_tilt = Tilt(4.0, -5.0);
  const Synthetic s = Walk(false, 200.0, R_tilt, Eigen::Vector3d(0.05, 0.06, -0.03), 9);
  const auto lev = EstimateGravityLevel(s.poses, s.imu, kG, LevellingConfig{});
  EXPECT_FALSE(lev.applied);
  EXPECT_FALSE(lev.reason.empty());
  EXPECT_TRUE(lev.R_level.isIdentity(0.0));
}

TEST(GravityLevelling, AStraightWalkWhoseHeadingWandersIsRefusedByItsTiltStd) {
  // A few degrees of heading wander (a corridor walk) make the fit solvable but not informative:
  // the covariance gate, not the singularity check, has to refuse it. Velocity noise 0.02 m/s
  // gives a residual of 0.014 m/s^2 per window component, inside what vins_slam's runs on the
  // simulated scenes show (0.006-0.049).
  const Eigen::Matrix3d R_tilt = Tilt(4.0, -5.0);
  const Synthetic s = Walk(false, 200.0, R_tilt, Eigen::Vector3d(0.05, 0.06, -0.03), 12, 0.05, 0.02);
  const auto lev = EstimateGravityLevel(s.poses, s.imu, kG, LevellingConfig{});
  EXPECT_FALSE(lev.applied);
  EXPECT_NE(lev.reason.find("tilt std"), std::string::npos) << lev.reason;
  EXPECT_GT(lev.tilt_std_mrad, LevellingConfig{}.max_tilt_std_mrad);
}

TEST(GravityLevelling, ARunShorterThanItsWindowsIsLeftAlone) {
  const Synthetic s = Walk(true, 20.0, Tilt(4.0, 0.0), Eigen::Vector3d::Zero(), 10);
  const auto lev = EstimateGravityLevel(s.poses, s.imu, kG, LevellingConfig{});  // 10 windows < 20
  EXPECT_FALSE(lev.applied);
  EXPECT_NE(lev.reason.find("windows"), std::string::npos) << lev.reason;
}

TEST(GravityLevelling, BadConfigAndPosesAreRejectedByName) {
  LevellingConfig c;
  c.window_s = 0;
  EXPECT_NE(c.Validate().find("levelling.window_s"), std::string::npos);
  c = LevellingConfig{};
  c.max_tilt_std_mrad = -1;
  EXPECT_NE(c.Validate().find("levelling.max_tilt_std_mrad"), std::string::npos);
  c = LevellingConfig{};
  c.min_windows = 1;
  EXPECT_NE(c.Validate().find("levelling.min_windows"), std::string::npos);
  Synthetic s = Walk(true, 60.0, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 11);
  s.poses[5].t = s.poses[4].t;
  EXPECT_THROW(EstimateGravityLevel(s.poses, s.imu, kG, LevellingConfig{}), vins::InputError);
}

}  // namespace
