// Changing an IMU stream's rate (imu_rate.hpp): what lies below the cut-off passes unchanged and
// in phase, what would alias is removed, constants stay exact, uneven stamps are fine, and bad
// options or a cut-off the input cannot carry are named errors.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "vins/common/errors.hpp"
#include "vins/data/imu_rate.hpp"

namespace vins {
namespace {

// x(t) = a_lo sin(2 pi f_lo t) + a_hi sin(2 pi f_hi t) on every acc and gyro axis, plus g on acc z.
ImuStream Tones(double rate, double seconds, double f_lo, double a_lo, double f_hi, double a_hi,
                double jitter_s = 0, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter_s, jitter_s);
  ImuStream s;
  s.clock = "torso";
  s.nominal_rate_hz = rate;
  const auto n = static_cast<Eigen::Index>(seconds * rate);
  s.Resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / rate + (i > 0 && i + 1 < n ? u(rng) : 0.0);
    const double x = a_lo * std::sin(2 * M_PI * f_lo * t) + a_hi * std::sin(2 * M_PI * f_hi * t);
    s.t(i) = t;
    s.acc.row(i) << x, x, x + 9.80665;
    s.gyro.row(i) << x, -x, 0.5;
  }
  return s;
}

// Amplitude of the tone at f in a uniformly sampled signal (least squares on sin and cos).
double Amplitude(const ImuStream& s, int col, double f, double* phase_shift_s = nullptr) {
  double ss = 0, sc = 0, cc = 0, ys = 0, yc = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    const double w = 2 * M_PI * f * s.t(i), si = std::sin(w), co = std::cos(w), y = s.gyro(i, col);
    ss += si * si, sc += si * co, cc += co * co, ys += y * si, yc += y * co;
  }
  const double det = ss * cc - sc * sc;
  const double a = (ys * cc - yc * sc) / det, b = (yc * ss - ys * sc) / det;
  if (phase_shift_s) *phase_shift_s = -std::atan2(b, a) / (2 * M_PI * f);
  return std::hypot(a, b);
}

TEST(ImuRate, KeepsTheBandRemovesWhatWouldAlias) {
  // 400 Hz in: 10 Hz tone (kept) and 150 Hz tone (would alias to 50 Hz at 200 Hz).
  const ImuStream in = Tones(400, 20, 10, 1.0, 150, 1.0);
  ImuRateOptions o;
  o.rate_hz = 200;
  const ImuStream out = ResampleImuStream(in, o);
  EXPECT_EQ(out.nominal_rate_hz, 200);
  EXPECT_NEAR(out.t(1) - out.t(0), 0.005, 1e-12);
  EXPECT_NEAR(static_cast<double>(out.size()), 20 * 200, 2);
  // Trim the ends (the kernel sees only one side there).
  ImuStream mid = out;
  const Eigen::Index a = 40, b = out.size() - 40;
  mid.t = out.t.segment(a, b - a);
  mid.gyro = out.gyro.middleRows(a, b - a);
  double shift = 1;
  EXPECT_NEAR(Amplitude(mid, 0, 10, &shift), 1.0, 0.01);
  EXPECT_LT(std::abs(shift), 1e-5) << "no phase delay [s]";
  EXPECT_LT(Amplitude(mid, 0, 50, nullptr), 0.01) << "the 150 Hz tone aliased to 50 Hz";
  for (Eigen::Index k = 0; k < out.size(); ++k) {
    EXPECT_NEAR(out.gyro(k, 2), 0.5, 1e-12);  // constants exact, also at the ends
  }
}

TEST(ImuRate, UnevenStampsAndNamedErrors) {
  const ImuStream in = Tones(400, 10, 5, 1.0, 170, 0.5, 0.4e-3, 3);  // +-0.4 ms jitter
  ImuRateOptions o;
  o.rate_hz = 200;
  const ImuStream out = ResampleImuStream(in, o);
  ImuStream mid = out;
  mid.t = out.t.segment(40, out.size() - 80);
  mid.gyro = out.gyro.middleRows(40, out.size() - 80);
  EXPECT_NEAR(Amplitude(mid, 1, 5, nullptr), 1.0, 0.01);
  EXPECT_LT(Amplitude(mid, 1, 30, nullptr), 0.02);  // 170 Hz folds to 30 Hz at 200 Hz
  // A cut-off the input cannot carry (200 Hz in, 0.4 x 600 = 240 Hz > 100 Hz): named error.
  o.rate_hz = 600;
  try {
    ResampleImuStream(Tones(200, 5, 5, 1, 50, 0), o);
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Nyquist"), std::string::npos) << e.what();
  }
  o.rate_hz = -1;
  EXPECT_NE(o.Validate().find("rate_hz"), std::string::npos);
  o.rate_hz = 200;
  o.cutoff_hz = 150;
  EXPECT_NE(o.Validate().find("cutoff_hz"), std::string::npos);
  EXPECT_THROW(ResampleImuStream(Tones(400, 5, 5, 1, 50, 0), o), InputError);
}

}  // namespace
}  // namespace vins
