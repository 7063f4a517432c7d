// NavigatorConfig::gyro_point_samples: a gyro that reports the instantaneous rate at t_k (as a
// MEMS gyro behind its digital low-pass does) integrated as if the sample were the interval's
// rate leads the attitude by half a sample. On a foot that pitches in swing this tilts gravity
// into the stride and shortens it; the trapezoid of point samples removes that.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace vins::ins
