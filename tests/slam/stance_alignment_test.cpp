// Alignment on the first detected stance (alignment.mode: stance): a foot stream that starts
// mid-walk, with no still period, as the on-demand virtual foot IMU of the fusion does.
#include <gtest/gtest.h>

#include <cmath>

#include "vins/common/errors.hpp"
#include "vins/ins/synthetic_foot.hpp"
#include "vins/ins/zupt_navigator.hpp"

namespace vins::ins {
namespace {

NavigatorConfig WalkConfig(double rate_hz) {
  NavigatorConfig c;
  c.rate_hz = rate_hz;
  c.gravity_mps2 = 9.80665;
  DetectorParams p;
  p.kind = DetectorKind::kMeanAngularRate;
  p.window = 3;
  p.threshold = 1e-6;  // perfect IMU: exactly zero rate in stance
  c.detector.per_gait[Gait::kWalk] = p;
  return c;
}

/// Samples [first, end) of a stream.
ImuStream Tail(const ImuStream& s, Eigen::Index first) {
  ImuStream o = s;
  const Eigen::Index n = s.size() - first;
  o.t = s.t.segment(first, n);
  o.acc = s.acc.middleRows(first, n);
  o.gyro = s.gyro.middleRows(first, n);
  return o;
}

SyntheticFoot MidWalkFoot(SyntheticFootConfig& sc, Eigen::Index& first) {
  sc.still_s = 0.2;
  sc.strides = 10;
  sc.turn_rad = 0.05;
  // Sensor rolled 0.3 rad on the foot: roll must come from the stance's specific force.
  sc.q_foot_sensor = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  const SyntheticFoot s = MakeSyntheticFoot(sc);
  // Start in the middle of the second stride's swing: no still period in the stream.
  first = static_cast<Eigen::Index>(std::lround((sc.still_s + 1.75 * sc.period_s) * sc.rate_hz));
  return s;
}

TEST(StanceAlignment, StillModeRejectsAStreamThatStartsMidWalk) {
  SyntheticFootConfig sc;
  Eigen::Index first = 0;
  const SyntheticFoot s = MidWalkFoot(sc, first);
  NavigatorConfig c = WalkConfig(sc.rate_hz);
  c.alignment.search_s = 0.2;  // the tail starts with 0.275 s of swing before its first stance
  EXPECT_THROW(RunZuptNavigator(Tail(s.imu, first), {}, c, "mid-walk"), InputError);
}

TEST(StanceAlignment, AlignsOnTheFirstStanceAndRecoversFullStrides) {
  SyntheticFootConfig sc;
  Eigen::Index first = 0;
  const SyntheticFoot s = MidWalkFoot(sc, first);
  NavigatorConfig c = WalkConfig(sc.rate_hz);
  c.alignment.mode = "stance";
  c.alignment.window_s = 0.1;
  const ZuptResult r = RunZuptNavigator(Tail(s.imu, first), {}, c, "mid-walk");
  ASSERT_TRUE(r.aligned);
  // The first stance of the tail is the third stride's: aligned there, its roll is the mounting's.
  const Eigen::Index k_truth = first + r.alignment.begin;
  const Eigen::Quaterniond dq = s.q_w_b[static_cast<size_t>(k_truth)].inverse() * r.alignment.q_w_b;
  // Roll/pitch agree (yaw is unobservable and set to zero): the z axes coincide.
  const Eigen::Vector3d z_est = r.alignment.q_w_b.inverse() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d z_true = s.q_w_b[static_cast<size_t>(k_truth)].inverse() * Eigen::Vector3d::UnitZ();
  EXPECT_LT(std::acos(std::min(1.0, z_est.dot(z_true))), 1e-3) << "dq w " << dq.w();
  EXPECT_NEAR(r.g_used_mps2, 9.80665, 1e-12);  // assumed, not measured, from a stance
  // The first stride begins at the aligning stance's onset (the foot has not moved since):
  // strides 3-10 of the walk, each of the true length and period.
  ASSERT_EQ(r.strides.size(), 8u);
  for (const StrideResult& st : r.strides) {
    EXPECT_NEAR(st.displacement_w.head<2>().norm(), sc.length_m, 0.01);
    EXPECT_NEAR(st.duration_s, sc.period_s, 0.011);
  }
}

TEST(StanceAlignment, NoStanceYetIsAnErrorOrAnUnalignedResult) {
  SyntheticFootConfig sc;
  Eigen::Index first = 0;
  const SyntheticFoot s = MidWalkFoot(sc, first);
  NavigatorConfig c = WalkConfig(sc.rate_hz);
  c.alignment.mode = "stance";
  // Only the swing before the first stance of the tail (0.2 s).
  ImuStream swing = Tail(s.imu, first);
  const Eigen::Index n = static_cast<Eigen::Index>(0.2 * sc.rate_hz);
  swing.t.conservativeResize(n);
  swing.acc.conservativeResize(n, 3);
  swing.gyro.conservativeResize(n, 3);
  EXPECT_THROW(RunZuptNavigator(swing, {}, c, "swing"), InputError);
  RunOptions ro;
  ro.allow_unaligned = true;
  const ZuptResult r = RunZuptNavigator(swing, {}, c, "swing", ro);
  EXPECT_FALSE(r.aligned);
  EXPECT_TRUE(r.strides.empty());
}

TEST(StanceAlignment, UnknownModeIsAConfigError) {
  NavigatorConfig c = WalkConfig(200);
  c.alignment.mode = "moving";
  EXPECT_NE(c.IsValid().find("alignment.mode"), std::string::npos);
}

}  // namespace
}  // namespace vins::ins
