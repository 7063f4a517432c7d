#include "vins/sim/torso_vibration.hpp"

#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <sstream>

#include "vins/common/errors.hpp"
#include "vins/sim/hermite.hpp"

namespace vins::sim {

namespace {

using Complex = std::complex<double>;

// Value and derivatives of one channel on the grid.
struct Series {
  std::vector<double> y, dy, ddy;
};

// Inverse FFT of the half spectrum X[0..N/2] (Hermitian continuation) to a real series of N.
std::vector<double> RealInverse(Eigen::FFT<double>& fft, const std::vector<Complex>& half, int n) {
  std::vector<Complex> full(n, Complex(0, 0)), out(n);
  for (int k = 1; k < n / 2; ++k) {
    full[k] = half[k];
    full[n - k] = std::conj(half[k]);
  }
  fft.inv(out.data(), full.data(), n);
  std::vector<double> r(n);
  for (int i = 0; i < n; ++i) r[i] = out[i].real();
  return r;
}

}  // namespace

bool TorsoVibrationParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(grid_rate_hz >= 100 && grid_rate_hz <= 5000)) return fail("grid_rate_hz: must be in [100, 5000]");
  for (size_t i = 0; i < bands.size(); ++i) {
    const VibrationBand& b = bands[i];
    const std::string w = "bands[" + std::to_string(i) + "]";
    if (!(b.lo_hz > 0 && b.hi_hz > b.lo_hz))
      return fail(w + ": needs 0 < lo_hz < hi_hz (got " + std::to_string(b.lo_hz) + ", " +
                  std::to_string(b.hi_hz) + ")");
    if (!(b.hi_hz <= 0.4 * grid_rate_hz))
      return fail(w + ".hi_hz: " + std::to_string(b.hi_hz) + " Hz is above 0.4 x grid_rate_hz (" +
                  std::to_string(0.4 * grid_rate_hz) + " Hz): the table cannot represent it");
    for (int a = 0; a < 3; ++a) {
      if (!(b.acc_rms_mps2[a] >= 0 && b.acc_rms_mps2[a] < 50))
        return fail(w + ".acc_rms_mps2: each must be in [0, 50) m/s^2");
      if (!(b.gyro_rms_rads[a] >= 0 && b.gyro_rms_rads[a] < 5))
        return fail(w + ".gyro_rms_rads: each must be in [0, 5) rad/s");
    }
  }
  if (!(burst_floor >= 0 && burst_peak >= 0 && burst_floor + burst_peak > 0))
    return fail("burst_floor: burst_floor and burst_peak must be >= 0, not both 0");
  if (!(burst_delay_s >= 0 && burst_delay_s < 0.2)) return fail("burst_delay_s: must be in [0, 0.2)");
  if (!(burst_width_s > 0.002 && burst_width_s < 0.2)) return fail("burst_width_s: must be in (0.002, 0.2)");
  if (!(burst_log_std >= 0 && burst_log_std < 1.5)) return fail("burst_log_std: must be in [0, 1.5)");
  return true;
}

struct TorsoVibration::Impl {
  // Channels 0-2: displacement dp_b x y z [m]; 3-5: rotation vector dtheta_b [rad].
  std::array<UniformQuintic, 6> channel;
};

TorsoVibration::TorsoVibration() = default;
TorsoVibration::TorsoVibration(const TorsoVibration&) = default;
TorsoVibration& TorsoVibration::operator=(const TorsoVibration&) = default;
TorsoVibration::TorsoVibration(TorsoVibration&&) noexcept = default;
TorsoVibration& TorsoVibration::operator=(TorsoVibration&&) noexcept = default;
TorsoVibration::~TorsoVibration() = default;

bool TorsoVibration::empty() const { return !impl_; }

void TorsoVibration::At(double tau, Eigen::Vector3d* dp_b, Eigen::Vector3d* dtheta_b) const {
  if (!impl_) {
    if (dp_b) dp_b->setZero();
    if (dtheta_b) dtheta_b->setZero();
    return;
  }
  for (int a = 0; a < 3; ++a) {
    if (dp_b) (*dp_b)[a] = impl_->channel[a](tau);
    if (dtheta_b) (*dtheta_b)[a] = impl_->channel[3 + a](tau);
  }
}

TorsoVibration TorsoVibration::Build(const TorsoVibrationParams& p, double duration_s,
                                     std::vector<double> touchdowns_s,
                                     const std::function<double(double)>& moving,
                                     std::uint64_t seed) {
  std::string why;
  if (!p.IsValid(&why)) throw InputError("torso_vibration: " + why);
  TorsoVibration out;
  if (!p.enabled()) return out;
  const double dt = 1.0 / p.grid_rate_hz;
  const int n_grid = static_cast<int>(std::ceil(duration_s * p.grid_rate_hz)) + 3;
  int n = 1024;
  while (n < n_grid) n *= 2;
  const double df = p.grid_rate_hz / n;

  // Motion envelope e(t) and the touchdown modulation mb(t) with their derivatives.
  std::vector<double> e(n_grid), de(n_grid), dde(n_grid);
  const double h = 1e-3;
  for (int i = 0; i < n_grid; ++i) {
    const double t = i * dt;
    const double e0 = moving(t), ep = moving(t + h), em = moving(t - h);
    e[i] = e0;
    de[i] = (ep - em) / (2 * h);
    dde[i] = (ep - 2 * e0 + em) / (h * h);
  }
  std::mt19937_64 rng(seed ^ 0x7a11b0d1e5ULL);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> mb(n_grid, p.burst_floor), dmb(n_grid, 0.0), ddmb(n_grid, 0.0);
  std::sort(touchdowns_s.begin(), touchdowns_s.end());
  const double w = p.burst_width_s;
  const double sl = p.burst_log_std;
  for (double td : touchdowns_s) {
    const double c = td + p.burst_delay_s;
    const double amplitude = std::exp(sl * normal(rng) - 0.5 * sl * sl);  // lognormal, mean 1
    const int i0 = std::max(0, static_cast<int>(std::floor((c - 6 * w) / dt)));
    const int i1 = std::min(n_grid - 1, static_cast<int>(std::ceil((c + 6 * w) / dt)));
    for (int i = i0; i <= i1; ++i) {
      const double u = (i * dt - c) / w;
      const double g = amplitude * p.burst_peak * std::exp(-0.5 * u * u);
      mb[i] += g;
      dmb[i] += -u / w * g;
      ddmb[i] += (u * u - 1) / (w * w) * g;
    }
  }
  // Normalize the modulation to unit mean square over the moving time (weighted by e^2).
  double se2 = 0, se2m2 = 0;
  for (int i = 0; i < n_grid; ++i) {
    se2 += e[i] * e[i];
    se2m2 += e[i] * e[i] * mb[i] * mb[i];
  }
  const double c_b = se2m2 > 0 ? std::sqrt(se2 / se2m2) : 0.0;

  Eigen::FFT<double> fft;
  auto impl = std::make_shared<Impl>();
  for (int ch = 0; ch < 6; ++ch) {
    const bool linear = ch < 3;
    const int axis = ch % 3;
    // Half spectra of the measured quantity q (acceleration or rate), per kind (0 stationary,
    // 1 burst), each band scaled so that the series' RMS equals the band's configured RMS.
    std::array<std::vector<Complex>, 2> q;
    q[0].assign(n / 2 + 1, Complex(0, 0));
    q[1].assign(n / 2 + 1, Complex(0, 0));
    for (const VibrationBand& b : p.bands) {
      const double rms = linear ? b.acc_rms_mps2[axis] : b.gyro_rms_rads[axis];
      const int k0 = std::max(1, static_cast<int>(std::ceil(b.lo_hz / df)));
      const int k1 = std::min(n / 2 - 1, static_cast<int>(std::ceil(b.hi_hz / df)) - 1);
      std::vector<Complex> z;
      double power = 0;
      for (int k = k0; k <= k1; ++k) {
        z.emplace_back(normal(rng), normal(rng));
        power += std::norm(z.back());
      }
      if (!(rms > 0) || z.empty()) continue;
      // Parseval for the Hermitian spectrum and an inverse scaled by 1/n: ms = 2 sum |X|^2 / n^2.
      const double scale = rms * n / std::sqrt(2 * power);
      std::vector<Complex>& dst = q[b.bursts ? 1 : 0];
      for (int k = k0; k <= k1; ++k) dst[k] += scale * z[k - k0];
    }
    // Value, first and second derivative of the tabulated quantity (displacement or angle).
    std::array<Series, 2> s;
    for (int kind = 0; kind < 2; ++kind) {
      std::vector<Complex> y(n / 2 + 1), dy(n / 2 + 1), ddy(n / 2 + 1);
      for (int k = 1; k < n / 2; ++k) {
        const Complex iw(0, 2 * M_PI * k * df);
        if (linear) {  // a = q: x = q / (i w)^2, x' = q / (i w)
          y[k] = q[kind][k] / (iw * iw);
          dy[k] = q[kind][k] / iw;
          ddy[k] = q[kind][k];
        } else {  // rate = q: theta = q / (i w), theta'' = i w q
          y[k] = q[kind][k] / iw;
          dy[k] = q[kind][k];
          ddy[k] = q[kind][k] * iw;
        }
      }
      s[kind].y = RealInverse(fft, y, n);
      s[kind].dy = RealInverse(fft, dy, n);
      s[kind].ddy = RealInverse(fft, ddy, n);
    }
    // v(t) = e s0 + e c_b mb s1, with the product rule for the derivatives.
    std::vector<double> y(n_grid), dy(n_grid), ddy(n_grid);
    for (int i = 0; i < n_grid; ++i) {
      const double W = c_b * e[i] * mb[i];
      const double dW = c_b * (de[i] * mb[i] + e[i] * dmb[i]);
      const double ddW = c_b * (dde[i] * mb[i] + 2 * de[i] * dmb[i] + e[i] * ddmb[i]);
      const Series& a = s[0];
      const Series& b = s[1];
      y[i] = e[i] * a.y[i] + W * b.y[i];
      dy[i] = de[i] * a.y[i] + e[i] * a.dy[i] + dW * b.y[i] + W * b.dy[i];
      ddy[i] = dde[i] * a.y[i] + 2 * de[i] * a.dy[i] + e[i] * a.ddy[i] + ddW * b.y[i] +
               2 * dW * b.dy[i] + W * b.ddy[i];
    }
    impl->channel[ch] = UniformQuintic(0.0, dt, std::move(y), std::move(dy), std::move(ddy));
  }
  out.impl_ = std::move(impl);
  return out;
}

}  // namespace vins::sim
