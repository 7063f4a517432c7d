// NavigatorConfig::gap_bridge_s: a burst of lost foot samples in mid-swing. The interval's
// rates over the gap see a fraction of the calf's rotation; the tilt error it leaves breaks
// the ZUPTs that follow. Bridged, the foot keeps its velocity over the gap and the next stance
// re-levels the attitude from gravity.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "vins/ins/synthetic_foot.hpp"
#include "vins/ins/zupt_navigator.hpp"
#include "synthetic_nav_config.hpp"

namespace vins::ins {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct GapCase {
  SyntheticFootConfig sc;
  SyntheticFoot foot;
  ImuStream with_gap;  ///< foot.imu less the samples of the gap
  std::vector<Eigen::Index> kept;  ///< index into foot.imu of each sample of with_gap
};

// Calf-like strides (Go1 walk), point samples; the gap drops tau in (0.1, 0.5) of stride 5's
// swing, where the pitch climbs from 0.1 P to P at up to 14 rad/s.
GapCase MakeCase() {
  GapCase c;
  c.sc.strides = 10;
  c.sc.period_s = 0.55;
  c.sc.duty = 0.6;
  c.sc.length_m = 0.4;
  c.sc.pitch_rad = 1.0;
  c.sc.turn_rad = 0.05;
  c.sc.point_samples = true;
  c.foot = MakeSyntheticFoot(c.sc);
  const double swing_s = (1 - c.sc.duty) * c.sc.period_s;
  const double t_swing = c.sc.still_s + 5 * c.sc.period_s + c.sc.duty * c.sc.period_s;
  const double t0 = t_swing + 0.1 * swing_s, t1 = t_swing + 0.5 * swing_s;
  for (Eigen::Index k = 0; k < c.foot.imu.size(); ++k)
    if (c.foot.imu.t[k] <= t0 || c.foot.imu.t[k] >= t1) c.kept.push_back(k);
  const Eigen::Index n = static_cast<Eigen::Index>(c.kept.size());
  c.with_gap.Resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    c.with_gap.t[i] = c.foot.imu.t[c.kept[static_cast<size_t>(i)]];
    c.with_gap.acc.row(i) = c.foot.imu.acc.row(c.kept[static_cast<size_t>(i)]);
    c.with_gap.gyro.row(i) = c.foot.imu.gyro.row(c.kept[static_cast<size_t>(i)]);
  }
  return c;
}

NavigatorConfig Config(double rate_hz, double gap_bridge_s) {
  NavigatorConfig c = testing::PerfectFootConfig(rate_hz);
  c.gyro_point_samples = true;
  c.coning_correction = true;
  c.gap_bridge_s = gap_bridge_s;
  c.heading_axis_b = Eigen::Vector3d::UnitY();  // the synthetic foot pitches about y
  return c;
}

double TiltDeg(const Eigen::Quaterniond& q_est, const Eigen::Quaterniond& q_true) {
  const Eigen::Vector3d up_est = q_est.inverse() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up_true = q_true.inverse() * Eigen::Vector3d::UnitZ();
  return std::acos(std::clamp(up_est.dot(up_true), -1.0, 1.0)) * 180 / kPi;
}

// The case's premise (fixture, not navigator): the interval's rates over the gap see a fraction
// of the rotation across it.
void ExpectTheGapHidesMostOfTheSwingRotation(const GapCase& c) {
  ASSERT_EQ(c.with_gap.size() + 17, c.foot.imu.size());  // 17 samples (85 ms) lost
  Eigen::Index g = 1;
  while (c.with_gap.t[g] - c.with_gap.t[g - 1] < 0.01) ++g;
  const size_t a = static_cast<size_t>(c.kept[static_cast<size_t>(g - 1)]), b = static_cast<size_t>(c.kept[static_cast<size_t>(g)]);
  const double dt = c.with_gap.t[g] - c.with_gap.t[g - 1];
  const double seen = 0.5 * (c.with_gap.gyro.row(g - 1) + c.with_gap.gyro.row(g)).norm() * dt;
  const double truth = Eigen::AngleAxisd(c.foot.q_w_b[a].inverse() * c.foot.q_w_b[b]).angle();
  ::testing::Test::RecordProperty("true_rotation_rad", std::to_string(truth));
  ::testing::Test::RecordProperty("seen_rotation_rad", std::to_string(seen));
  EXPECT_GT(truth - seen, 0.35) << "true " << truth << " rad, seen " << seen;  // measured 0.92 vs 0.35 rad
}

TEST(SampleGap, BridgedTheNextStanceRestoresTheTiltAndTheTrack) {
  const GapCase c = MakeCase();
  ExpectTheGapHidesMostOfTheSwingRotation(c);
  if (HasFatalFailure()) return;
  const ZuptResult plain = RunZuptNavigator(c.with_gap, {}, Config(c.sc.rate_hz, 0.0), "gap");
  const ZuptResult bridged = RunZuptNavigator(c.with_gap, {}, Config(c.sc.rate_hz, 0.0125), "gap");
  EXPECT_EQ(plain.gaps_bridged, 0);
  EXPECT_EQ(bridged.gaps_bridged, 1);
  EXPECT_EQ(bridged.gap_relevels, 1);
  const Eigen::Index last = c.with_gap.size() - 1;
  const size_t last_true = static_cast<size_t>(c.kept.back());
  const double tilt_plain = TiltDeg(plain.samples.back().q_w_b, c.foot.q_w_b[last_true]);
  const double tilt_bridged = TiltDeg(bridged.samples.back().q_w_b, c.foot.q_w_b[last_true]);
  const double err_plain = (plain.samples.back().p_w - c.foot.p_w[last_true]).head<2>().norm();
  const double err_bridged = (bridged.samples.back().p_w - c.foot.p_w[last_true]).head<2>().norm();
  const auto yaw_err = [&](const Eigen::Quaterniond& q) {
    const Eigen::Vector3d a = q * Eigen::Vector3d::UnitX(), b = c.foot.q_w_b[last_true] * Eigen::Vector3d::UnitX();
    return std::remainder(std::atan2(a.y(), a.x()) - std::atan2(b.y(), b.x()), 2 * kPi) * 180 / kPi;
  };
  const double yaw_bridged = yaw_err(bridged.samples.back().q_w_b);
  RecordProperty("tilt_plain_deg", std::to_string(tilt_plain));
  RecordProperty("tilt_bridged_deg", std::to_string(tilt_bridged));
  RecordProperty("end_error_plain_m", std::to_string(err_plain));
  RecordProperty("end_error_bridged_m", std::to_string(err_bridged));
  RecordProperty("yaw_bridged_deg", std::to_string(yaw_bridged));
  ASSERT_EQ(bridged.samples.size(), static_cast<size_t>(last + 1));
  // Measured: tilt 17.2 deg plain, 0.015 deg bridged, five strides after the gap; end error
  // 0.111 m against 0.056 m (the gap hides 0.2 m of the swing, which the constant-velocity
  // bridge and the next ZUPT recover only in part). The yaw the gap hides of the stride's turn
  // stays lost: -0.61 deg.
  EXPECT_GT(tilt_plain, 5.0);
  EXPECT_LT(tilt_bridged, 0.5);
  EXPECT_LT(err_bridged, 0.75 * err_plain);
  EXPECT_LT(err_bridged, 0.1);
  EXPECT_LT(std::abs(yaw_bridged), 1.0);
}

TEST(SampleGap, WithoutGapsTheBridgeChangesNothing) {
  const GapCase c = MakeCase();
  const ZuptResult plain = RunZuptNavigator(c.foot.imu, {}, Config(c.sc.rate_hz, 0.0), "no gap");
  const ZuptResult bridged = RunZuptNavigator(c.foot.imu, {}, Config(c.sc.rate_hz, 0.0125), "no gap");
  EXPECT_EQ(bridged.gaps_bridged, 0);
  ASSERT_EQ(plain.samples.size(), bridged.samples.size());
  EXPECT_EQ((plain.samples.back().p_w - bridged.samples.back().p_w).norm(), 0.0);
}

TEST(SampleGap, ConfigChecks) {
  NavigatorConfig c = testing::PerfectFootConfig(200);
  c.gap_bridge_s = -1;
  EXPECT_NE(c.IsValid().find("gap_bridge_s"), std::string::npos);
  c = testing::PerfectFootConfig(200);
  c.gap_acc_sigma_mps2 = 0;
  EXPECT_NE(c.IsValid().find("gap_acc_sigma_mps2"), std::string::npos);
  c = testing::PerfectFootConfig(200);
  c.heading_axis_b = Eigen::Vector3d(0, 2, 0);
  EXPECT_NE(c.IsValid().find("heading_axis_b"), std::string::npos);
}

}  // namespace
}  // namespace vins::ins
