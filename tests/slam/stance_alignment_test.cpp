// Alignment on the first detected stance (alignment.mode: stance): a foot stream that starts
// mid-walk, with no still period, as the on-demand virtual foot IMU of the fusion does.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "vins/common/errors.hpp"
#include "vins/ins/synthetic_foot.hpp"
#include "vins/ins/zupt_navigator.hpp"
#include "synthetic_nav_config.hpp"

namespace vins::ins {
namespace {

/// Samples [first, first + n) of a stream (n < 0: to the end).
ImuStream Slice(const ImuStream& s, Eigen::Index first, Eigen::Index n = -1) {
  if (n < 0) n = s.size() - first;
  ImuStream o = s;
  o.t = s.t.segment(first, n);
  o.acc = s.acc.middleRows(first, n);
  o.gyro = s.gyro.middleRows(first, n);
  return o;
}

/// A 10-stride walk whose sensor is rolled 0.3 rad on the foot (roll must come from the
/// stance's specific force), and the stream from the middle of the second stride's swing on:
/// no still period in it.
struct MidWalk {
  SyntheticFootConfig sc;
  SyntheticFoot foot;       ///< the whole walk (truth)
  Eigen::Index first = 0;   ///< first sample of `tail` in `foot`
  ImuStream tail;
  MidWalk() {
    sc.still_s = 0.2;
    sc.strides = 10;
    sc.turn_rad = 0.05;
    sc.q_foot_sensor = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
    foot = MakeSyntheticFoot(sc);
    first = static_cast<Eigen::Index>(std::lround((sc.still_s + 1.75 * sc.period_s) * sc.rate_hz));
    tail = Slice(foot.imu, first);
  }
  NavigatorConfig Config(const std::string& mode) const {
    NavigatorConfig c = testing::PerfectFootConfig(sc.rate_hz);
    c.alignment.mode = mode;
    return c;
  }
};

TEST(StanceAlignment, StillModeRejectsAStreamThatStartsMidWalk) {
  const MidWalk w;
  NavigatorConfig c = w.Config("still");
  c.alignment.search_s = 0.2;  // the tail starts with 0.275 s of swing before its first stance
  EXPECT_THROW(RunZuptNavigator(w.tail, {}, c, "mid-walk"), InputError);
}

TEST(StanceAlignment, AlignsOnTheFirstStanceAndRecoversFullStrides) {
  const MidWalk w;
  NavigatorConfig c = w.Config("stance");
  c.alignment.window_s = 0.1;
  const ZuptResult r = RunZuptNavigator(w.tail, {}, c, "mid-walk");
  ASSERT_TRUE(r.aligned);
  // The first stance of the tail is the third stride's: aligned there, its roll is the mounting's.
  // Roll/pitch agree (yaw is unobservable and set to zero): the z axes coincide.
  const Eigen::Quaterniond& q_true = w.foot.q_w_b[static_cast<size_t>(w.first + r.alignment.begin)];
  const Eigen::Vector3d z_est = r.alignment.q_w_b.inverse() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d z_true = q_true.inverse() * Eigen::Vector3d::UnitZ();
  EXPECT_LT(std::acos(std::min(1.0, z_est.dot(z_true))), 1e-3);
  EXPECT_NEAR(r.g_used_mps2, 9.80665, 1e-12);  // assumed, not measured, from a stance
  // The first stride begins at the aligning stance's onset (the foot has not moved since):
  // strides 3-10 of the walk, each of the true length and period.
  ASSERT_EQ(r.strides.size(), 8u);
  for (const StrideResult& st : r.strides) {
    EXPECT_NEAR(st.displacement_w.head<2>().norm(), w.sc.length_m, 0.01);
    EXPECT_NEAR(st.duration_s, w.sc.period_s, 0.011);
  }
}

TEST(StanceAlignment, NoStanceYetIsAnErrorOrAnUnalignedResult) {
  const MidWalk w;
  const NavigatorConfig c = w.Config("stance");
  // Only the swing before the first stance of the tail (0.2 s).
  const ImuStream swing = Slice(w.tail, 0, static_cast<Eigen::Index>(0.2 * w.sc.rate_hz));
  EXPECT_THROW(RunZuptNavigator(swing, {}, c, "swing"), InputError);
  RunOptions ro;
  ro.allow_unaligned = true;
  const ZuptResult r = RunZuptNavigator(swing, {}, c, "swing", ro);
  EXPECT_FALSE(r.aligned);
  EXPECT_TRUE(r.strides.empty());
}

TEST(StanceAlignment, UnknownModeIsAConfigError) {
  NavigatorConfig c = testing::PerfectFootConfig(200);
  c.alignment.mode = "moving";
  EXPECT_NE(c.IsValid().find("alignment.mode"), std::string::npos);
}

}  // namespace
}  // namespace vins::ins
