// AlignFromStill's gyro-bias period (AlignmentConfig::still_change_sigmas): a still start, then
// a walk that begins with a turn too slow for any absolute still limit. The still period must
// end where the motion begins, or the bias estimate takes in the turn.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "vins/ins/alignment.hpp"

namespace vins::ins {
namespace {

constexpr double kRate = 200.0;
const Eigen::Vector3d kBias(0.01, 0.004, -0.004);  // [rad/s] turn-on bias
constexpr double kSigmaGyro = 2.4e-3;              // [rad/s] per sample (BMI088: 0.014 deg/s/sqrt(Hz) at 200 Hz)
constexpr double kSigmaAcc = 0.01;                 // [m/s^2] per sample

/// 5 s still, then a yaw rate that ramps from 0 to 0.1 rad/s over 2 s (the specific force of a
/// turn in place stays gravity).
ImuStream StillThenSlowTurn() {
  std::mt19937 rng(7);
  std::normal_distribution<double> n01(0.0, 1.0);
  const int n = static_cast<int>(8.0 * kRate);
  ImuStream s;
  s.Resize(n);
  for (int k = 0; k < n; ++k) {
    const double t = k / kRate;
    s.t[k] = t;
    const double rate_z = t < 5.0 ? 0.0 : std::min(0.1, 0.05 * (t - 5.0));
    s.gyro.row(k) = (kBias + Eigen::Vector3d(0, 0, rate_z) +
                     kSigmaGyro * Eigen::Vector3d(n01(rng), n01(rng), n01(rng))).transpose();
    s.acc.row(k) = (Eigen::Vector3d(0, 0, 9.80665) + kSigmaAcc * Eigen::Vector3d(n01(rng), n01(rng), n01(rng))).transpose();
  }
  return s;
}

AlignmentConfig Config(double change_sigmas) {
  AlignmentConfig c;
  c.max_gyro_radps = 0.15;  // above the turn-on biases of a MEMS gyro (configs/vins_sim_go1.yaml)
  c.still_change_sigmas = change_sigmas;
  return c;
}

TEST(StillAlignment, TheBiasPeriodEndsWhereTheSlowTurnBegins) {
  const ImuStream s = StillThenSlowTurn();
  const AlignmentResult limits_only = AlignFromStill(s, Config(0.0), kRate, "test");
  const AlignmentResult with_change = AlignFromStill(s, Config(4.0), kRate, "test");
  const double t_limits = s.t[limits_only.still_end - 1], t_change = s.t[with_change.still_end - 1];
  const double e_limits = (limits_only.mean_omega_b - kBias).norm();
  const double e_change = (with_change.mean_omega_b - kBias).norm();
  RecordProperty("still_end_limits_s", std::to_string(t_limits));
  RecordProperty("still_end_change_s", std::to_string(t_change));
  RecordProperty("bias_error_limits_radps", std::to_string(e_limits));
  RecordProperty("bias_error_change_radps", std::to_string(e_change));
  EXPECT_GT(t_limits, 6.0);  // the absolute limits accept the turn's first seconds
  EXPECT_LE(t_change, 5.05);
  EXPECT_GT(t_change, 4.5);  // ... but the still itself is kept
  // 1000 still samples: the bias is known to kSigmaGyro / sqrt(1000) = 7.6e-5 rad/s per axis.
  EXPECT_LT(e_change, 3e-4);
  EXPECT_GT(e_limits, 5.0 * e_change);
}

TEST(StillAlignment, AStillThatLastsIsUsedWhole) {
  ImuStream s = StillThenSlowTurn();
  for (Eigen::Index k = 0; k < s.size(); ++k) s.gyro(k, 2) = s.gyro(k, 2) - (s.t[k] < 5.0 ? 0.0 : std::min(0.1, 0.05 * (s.t[k] - 5.0)));
  const AlignmentResult r = AlignFromStill(s, Config(4.0), kRate, "test");
  // 8 s of still, one window dropped at the end of the stream's windows at most, and a
  // 4-sigma test over ~80 windows of six axes may stop it early by chance rarely: >= 7 s.
  EXPECT_GE(s.t[r.still_end - 1], 7.0);
  EXPECT_LT((r.mean_omega_b - kBias).norm(), 3e-4);
}

TEST(StillAlignment, ChangeSigmasMustNotBeNegative) {
  AlignmentConfig c;
  c.still_change_sigmas = -1;
  EXPECT_NE(c.IsValid().find("still_change_sigmas"), std::string::npos);
}

}  // namespace
}  // namespace vins::ins
