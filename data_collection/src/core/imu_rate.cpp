#include "vins/data/imu_rate.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "vins/common/errors.hpp"

namespace vins {

std::string ImuRateOptions::Validate() const {
  std::ostringstream os;
  if (!(rate_hz > 0 && rate_hz < 1e5)) os << "rate_hz: must be in (0, 1e5), is " << rate_hz;
  else if (!(cutoff_hz >= 0 && cutoff_hz < 0.5 * rate_hz))
    os << "cutoff_hz: must be in [0, rate_hz / 2), is " << cutoff_hz;
  else if (!(zero_crossings >= 1 && zero_crossings <= 32))
    os << "zero_crossings: must be in [1, 32], is " << zero_crossings;
  return os.str();
}

ImuStream ResampleImuStream(const ImuStream& in, const ImuRateOptions& o) {
  const std::string why = o.Validate();
  if (!why.empty()) throw InputError("resample " + in.clock + ": " + why);
  const Eigen::Index n = in.size();
  if (n < 2) throw InputError("resample " + in.clock + ": needs at least two samples, has " + std::to_string(n));
  const double fc = o.cutoff_hz > 0 ? o.cutoff_hz : 0.4 * o.rate_hz;
  const double in_rate = (n - 1) / (in.t(n - 1) - in.t(0));
  if (!(fc < 0.5 * in_rate)) {
    std::ostringstream os;
    os << "resample " << in.clock << ": cut-off " << fc << " Hz is not below the input's Nyquist rate "
       << 0.5 * in_rate << " Hz (input " << in_rate << " Hz)";
    throw InputError(os.str());
  }
  const double half = o.zero_crossings / (2 * fc);  // [s] kernel half-width
  const double t0 = in.t(0), t1 = in.t(n - 1);
  const auto m = static_cast<Eigen::Index>(std::floor((t1 - t0) * o.rate_hz + 1e-9)) + 1;
  ImuStream out;
  out.sensor = in.sensor;
  out.clock = in.clock;
  out.nominal_rate_hz = o.rate_hz;
  out.Resize(m);
  Eigen::Index lo = 0;
  for (Eigen::Index k = 0; k < m; ++k) {
    const double t = t0 + static_cast<double>(k) / o.rate_hz;
    while (lo < n && in.t(lo) < t - half) ++lo;
    Eigen::Vector3d a = Eigen::Vector3d::Zero(), g = Eigen::Vector3d::Zero();
    double wsum = 0;
    for (Eigen::Index i = lo; i < n && in.t(i) <= t + half; ++i) {
      const double tau = in.t(i) - t;
      const double x = 2 * fc * tau;  // sinc argument
      const double sinc = std::abs(x) < 1e-12 ? 1.0 : std::sin(M_PI * x) / (M_PI * x);
      const double u = tau / half;    // Blackman window over [-1, 1]
      const double win = 0.42 + 0.5 * std::cos(M_PI * u) + 0.08 * std::cos(2 * M_PI * u);
      // the input interval this sample stands for (uneven stamps weigh by their spacing)
      const double dt = 0.5 * (in.t(std::min(i + 1, n - 1)) - in.t(std::max<Eigen::Index>(i - 1, 0)));
      const double w = sinc * win * dt;
      a += w * in.acc.row(i).transpose();
      g += w * in.gyro.row(i).transpose();
      wsum += w;
    }
    out.t(k) = t;
    out.acc.row(k) = (a / wsum).transpose();
    out.gyro.row(k) = (g / wsum).transpose();
  }
  return out;
}

}  // namespace vins
