// NavigatorConfig::gyro_point_samples: a gyro that reports the instantaneous rate at t_k (as a
// MEMS gyro behind its digital low-pass does) integrated as if the sample were the interval's
// rate leads the attitude by half a sample. On a foot that pitches in swing this tilts gravity
// into the stride and shortens it; the trapezoid of point samples removes that.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "vins/ins/synthetic_foot.hpp"
#include "vins/ins/zupt_navigator.hpp"
#include "synthetic_nav_config.hpp"

namespace vins::ins {
namespace {

NavigatorConfig Config(double rate_hz, bool point) {
  NavigatorConfig c = testing::PerfectFootConfig(rate_hz);
  c.gyro_point_samples = point;
  return c;
}

double MeanStrideLength(const ZuptResult& r) {
  double s = 0;
  for (const auto& st : r.strides) s += st.displacement_w.head<2>().norm();
  return s / static_cast<double>(r.strides.size());
}

TEST(GyroSamples, PointSamplesNeedTheTrapezoidToKeepTheStrideLength) {
  SyntheticFootConfig sc;
  sc.strides = 10;
  sc.turn_rad = 0.0;
  sc.pitch_rad = 1.0;   // a calf-like swing pitch
  sc.period_s = 0.55;   // Go1 walk: 0.55 s strides
  sc.duty = 0.6;
  sc.length_m = 0.4;
  sc.point_samples = true;
  const SyntheticFoot s = MakeSyntheticFoot(sc);
  const ZuptResult as_interval = RunZuptNavigator(s.imu, {}, Config(sc.rate_hz, false), "point");
  const ZuptResult trapezoid = RunZuptNavigator(s.imu, {}, Config(sc.rate_hz, true), "point");
  ASSERT_EQ(as_interval.strides.size(), 10u);
  ASSERT_EQ(trapezoid.strides.size(), 10u);
  const double e_interval = MeanStrideLength(as_interval) - sc.length_m;
  const double e_trapezoid = MeanStrideLength(trapezoid) - sc.length_m;
  RecordProperty("interval_error_mm", std::to_string(e_interval * 1e3));
  RecordProperty("trapezoid_error_mm", std::to_string(e_trapezoid * 1e3));
  EXPECT_LT(std::abs(e_trapezoid), 1.5e-3) << "trapezoid error " << e_trapezoid;  // measured -0.7 mm
  EXPECT_GT(std::abs(e_interval), 3.0 * std::abs(e_trapezoid)) << "interval error " << e_interval;  // +5.2 mm
}

TEST(GyroSamples, IntervalSamplesAreAlreadyRight) {
  SyntheticFootConfig sc;  // samples matched to the mechanization's interval convention
  sc.strides = 6;
  const SyntheticFoot s = MakeSyntheticFoot(sc);
  const ZuptResult r = RunZuptNavigator(s.imu, {}, Config(sc.rate_hz, false), "interval");
  ASSERT_EQ(r.strides.size(), 6u);
  EXPECT_NEAR(MeanStrideLength(r), sc.length_m, 1e-3);
}

// Coning: a sensor whose attitude is R(t) = Exp(a sin(2 pi f t) e_x) Exp(a cos(2 pi f t) e_y)
// (pitch and roll oscillating a quarter period apart, as a calf swinging and rolling) returns to
// its start every period, but its body rates do not commute: integrating the trapezoid of 200 Hz
// point samples drifts, the second-order rotation vector (IntervalRate with coning) half as much.
Eigen::Matrix3d ConingAttitude(double t, double a, double f) {
  const double w = 2 * M_PI * f;
  return (Eigen::AngleAxisd(a * std::sin(w * t), Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(a * std::cos(w * t), Eigen::Vector3d::UnitY())).toRotationMatrix();
}

Eigen::Vector3d ConingRate(double t, double a, double f) {  // body rate, central difference
  const double h = 1e-6;
  const Eigen::Matrix3d dR = ConingAttitude(t - h, a, f).transpose() * ConingAttitude(t + h, a, f);
  const Eigen::AngleAxisd aa(dR);
  return aa.axis() * aa.angle() / (2 * h);
}

double AttitudeErrorAfter(double seconds, bool coning) {
  const double a = 0.5, f = 2.0, dt = 1.0 / 200;
  Eigen::Matrix3d R = ConingAttitude(0, a, f);
  Eigen::Vector3d w_prev2 = ConingRate(-dt, a, f), w_prev = ConingRate(0, a, f);
  const int n = static_cast<int>(seconds / dt);
  for (int k = 1; k <= n; ++k) {
    const Eigen::Vector3d w = ConingRate(k * dt, a, f);
    const Eigen::Vector3d phi =
        IntervalRate(w_prev2, w_prev, w, Eigen::Vector3d::Zero(), dt, dt, true, coning) * dt;
    R = R * Eigen::AngleAxisd(phi.norm(), phi.normalized()).toRotationMatrix();
    w_prev2 = w_prev;
    w_prev = w;
  }
  return Eigen::AngleAxisd(ConingAttitude(n * dt, a, f).transpose() * R).angle();
}

TEST(GyroSamples, ConingCorrectionRemovesTheDriftOfNonCommutingRates) {
  const double trapezoid = AttitudeErrorAfter(60.0, false), second_order = AttitudeErrorAfter(60.0, true);
  RecordProperty("trapezoid_deg", std::to_string(trapezoid * 180 / M_PI));
  RecordProperty("coning_deg", std::to_string(second_order * 180 / M_PI));
  // Measured 6.45 deg against 0.003 deg. The coning term alone halves the drift (3.2 deg); the
  // rest is the trapezoid's quadrature error on a rate that is not linear over the interval.
  EXPECT_GT(trapezoid * 180 / M_PI, 3.0);                   // the trapezoid drifts
  EXPECT_LT(second_order, 0.01 * trapezoid) << trapezoid;  // the Bortz vector does not
  // Interval samples are returned as they are; point samples without coning: the trapezoid;
  // with it, the parabola's mean and the cross term of the bias-corrected rates.
  const Eigen::Vector3d w00(0, 0, 1), w0(1, 0, 0), w1(0, 1, 0), b(0.1, 0.1, 0);
  const double dt = 0.01;
  EXPECT_TRUE(IntervalRate(w00, w0, w1, b, dt, dt, false, false).isApprox(w1));
  EXPECT_TRUE(IntervalRate(w00, w0, w1, b, dt, dt, true, false).isApprox(Eigen::Vector3d(0.5, 0.5, 0)));
  const Eigen::Vector3d c = IntervalRate(w00, w0, w1, b, dt, dt, true, true);
  EXPECT_NEAR(c.x(), 8.0 / 12, 1e-15);
  EXPECT_NEAR(c.y(), 5.0 / 12, 1e-15);
  EXPECT_NEAR(c.z(), -1.0 / 12 + dt / 12 * (0.9 * 0.9 - 0.1 * 0.1), 1e-15);
  // A dropped sample before (uneven spacing): the trapezoid's mean, still with the cross term.
  EXPECT_NEAR(IntervalRate(w00, w0, w1, b, 2 * dt, dt, true, true).x(), 0.5, 1e-15);
}

TEST(GyroSamples, ConingCorrectionNeedsPointSamples) {
  NavigatorConfig c = testing::PerfectFootConfig(200);
  c.gyro_point_samples = false;
  c.coning_correction = true;
  EXPECT_NE(c.IsValid().find("coning_correction"), std::string::npos);
}

}  // namespace
}  // namespace vins::ins
