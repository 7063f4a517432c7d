// Heading aid from the torso IMU (ins/torso_heading.hpp): the torso's yaw integration against
// an analytic turn, and the re-heading of a foot trajectory against known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "vins/common/errors.hpp"
#include "vins/ins/rotation.hpp"
#include "vins/ins/torso_heading.hpp"

namespace vins::ins {
namespace {

constexpr double kRate = 200.0;

// Torso at rest for 1 s, then turning about world z at `rate` rad/s; a constant gyro bias.
ImuStream TurningTorso(double seconds, double rate, const Eigen::Vector3d& bias) {
  ImuStream s;
  const auto n = static_cast<Eigen::Index>(seconds * kRate);
  s.nominal_rate_hz = kRate;
  s.Resize(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double t = double(k) / kRate;
    s.t[k] = t;
    s.acc.row(k) = Eigen::RowVector3d(0, 0, 9.81);
    s.gyro.row(k) = (Eigen::Vector3d(0, 0, t < 1.0 ? 0.0 : rate) + bias).transpose();
  }
  return s;
}

TEST(TorsoYawTrack, IntegratesTheTurnWithTheStillBiasRemoved) {
  AlignmentConfig a;
  a.max_gyro_radps = 0.1;
  const ImuStream torso = TurningTorso(6.0, 0.4, Eigen::Vector3d(0.01, -0.02, 0.03));
  const YawTrack y = TorsoYawTrack(torso, a, kRate, "test");
  ASSERT_EQ(y.yaw.size(), torso.size());
  // 5 s at 0.4 rad/s = 2 rad, past +-pi/2 and unwrapped; the bias came from the still second.
  EXPECT_NEAR(y.yaw[y.yaw.size() - 1] - y.yaw[0], 0.4 * (5.0 - 1.0 / kRate), 2e-3);
  EXPECT_NEAR(y.At(3.5) - y.At(0.5), 0.4 * 2.5, 2e-3);
}

TEST(TorsoYawTrack, NoStillStartIsAnInputError) {
  AlignmentConfig a;
  ImuStream torso = TurningTorso(3.0, 0.0, Eigen::Vector3d::Zero());
  for (Eigen::Index k = 0; k < torso.size(); ++k) torso.gyro(k, 0) = 1.0;  // never still
  EXPECT_THROW(TorsoYawTrack(torso, a, kRate, "test"), vins::InputError);
}

// A foot walking straight along its own x at 1 m/s, stances every 100 samples.
ZuptResult StraightFoot(double yaw_rate_foot) {
  ZuptResult r;
  const int n = 1001;
  r.samples.resize(n);
  double yaw = 0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    NavSample& s = r.samples[static_cast<size_t>(i)];
    s.t = i / kRate;
    if (i > 0) {
      yaw += yaw_rate_foot / kRate;
      p += Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d(1.0 / kRate, 0, 0);
    }
    s.p_w = p;
    s.q_w_b = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  }
  for (int k = 0; k + 100 < n; k += 100) {
    StrideResult st;
    st.begin = k;
    st.end = k + 100;
    st.t_begin = k / kRate;
    st.t_end = (k + 100) / kRate;
    st.duration_s = 0.5;
    st.displacement_w = r.samples[static_cast<size_t>(k + 100)].p_w - r.samples[static_cast<size_t>(k)].p_w;
    r.strides.push_back(st);
  }
  return r;
}

YawTrack ConstantRate(double rate) {
  YawTrack y;
  y.t = Eigen::VectorXd::LinSpaced(1001, 0.0, 5.0);
  y.yaw = rate * y.t;
  return y;
}

TEST(ApplyHeadingTrack, AgreeingHeadingsChangeNothing) {
  ZuptResult r = StraightFoot(0.3);  // the foot turns at 0.3 rad/s ...
  const ZuptResult before = r;
  const double c = ApplyHeadingTrack(r, ConstantRate(0.3));  // ... and so does the torso
  EXPECT_NEAR(c, 0.0, 1e-9);
  for (size_t i = 0; i < r.samples.size(); i += 50)
    EXPECT_NEAR((r.samples[i].p_w - before.samples[i].p_w).norm(), 0.0, 1e-9) << i;
}

TEST(ApplyHeadingTrack, TheTorsoTurnReplacesTheFootDrift) {
  // The foot's filter drifts in yaw at 0.2 rad/s while the robot walks straight (torso yaw
  // constant): the re-headed path must be straight, with the stride lengths kept.
  ZuptResult r = StraightFoot(0.2);
  const double c = ApplyHeadingTrack(r, ConstantRate(0.0));
  EXPECT_NEAR(c, -0.2 * 5.0, 1e-9);  // at the last anchor (t = 5 s)
  const Eigen::Vector3d end = r.samples.back().p_w;
  // Within a stride the correction is linear while the drift is too: straight to ~1e-3 rad.
  EXPECT_NEAR(std::atan2(end.y(), end.x()), 0.0, 2e-3);
  EXPECT_NEAR(end.norm(), 5.0, 1e-3);
  double len = 0;
  for (const auto& s : r.strides) len += s.displacement_w.head<2>().norm();
  EXPECT_NEAR(len, 5.0, 1e-3);
  for (const auto& s : r.strides) EXPECT_NEAR(s.heading_change_rad, 0.0, 1e-9);
}

}  // namespace
}  // namespace vins::ins
