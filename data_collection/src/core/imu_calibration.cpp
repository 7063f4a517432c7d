#include "vins/data/imu_calibration.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <functional>

#include "vins/common/errors.hpp"

namespace vins {
namespace {

struct Rest {
  Eigen::Index begin = 0, end = 0;  ///< sample range [begin, end) after trimming
  Eigen::Vector3d acc = Eigen::Vector3d::Zero(), gyro = Eigen::Vector3d::Zero();
};

// Rests: the moving average of |w - w0| (w0 the first samples' mean rate, a first bias guess)
// below the threshold for at least min_rest_s.
std::vector<Rest> FindRests(const ImuStream& s, const ImuCalibrationConfig& c) {
  const Eigen::Index n = s.size();
  const double dt = (s.t[n - 1] - s.t[0]) / static_cast<double>(n - 1);
  const auto half = std::max<Eigen::Index>(1, static_cast<Eigen::Index>(std::lround(0.5 * c.rest_window_s / dt)));
  const Eigen::Index n0 = std::min<Eigen::Index>(n, 2 * half + 1);
  const Eigen::Vector3d w0 = s.gyro.topRows(n0).colwise().mean().transpose();
  Eigen::VectorXd mag(n), csum(n + 1);
  for (Eigen::Index i = 0; i < n; ++i) mag[i] = (s.gyro.row(i).transpose() - w0).norm();
  csum[0] = 0;
  for (Eigen::Index i = 0; i < n; ++i) csum[i + 1] = csum[i] + mag[i];
  std::vector<Rest> rests;
  Eigen::Index start = -1;
  const auto trim = static_cast<Eigen::Index>(std::lround(c.rest_trim_s / dt));
  auto add_rest = [&](Eigen::Index b, Eigen::Index e) {
    if (s.t[e - 1] - s.t[b] < c.min_rest_s) return;
    Rest r;
    r.begin = b + trim;
    r.end = e - trim;
    if (r.end - r.begin < 10) return;
    r.acc = s.acc.middleRows(r.begin, r.end - r.begin).colwise().mean().transpose();
    r.gyro = s.gyro.middleRows(r.begin, r.end - r.begin).colwise().mean().transpose();
    rests.push_back(r);
  };
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index a = std::max<Eigen::Index>(0, i - half), b = std::min<Eigen::Index>(n, i + half + 1);
    const bool still = (csum[b] - csum[a]) / static_cast<double>(b - a) < c.rest_max_rate;
    if (still && start < 0) start = i;
    if (!still && start >= 0) {
      add_rest(start, i);
      start = -1;
    }
  }
  if (start >= 0) add_rest(start, n);
  return rests;
}

// Gauss-Newton with central differences: minimizes |r(x)|^2 over x (9 parameters).
using Residual = std::function<Eigen::VectorXd(const Eigen::Matrix<double, 9, 1>&)>;
Eigen::Matrix<double, 9, 1> GaussNewton(const Residual& f, Eigen::Matrix<double, 9, 1> x, int iterations) {
  for (int it = 0; it < iterations; ++it) {
    const Eigen::VectorXd r = f(x);
    Eigen::MatrixXd J(r.size(), 9);
    for (int j = 0; j < 9; ++j) {
      const double h = 1e-6;
      Eigen::Matrix<double, 9, 1> xp = x, xm = x;
      xp[j] += h;
      xm[j] -= h;
      J.col(j) = (f(xp) - f(xm)) / (2 * h);
    }
    const Eigen::Matrix<double, 9, 9> H = J.transpose() * J;
    const Eigen::Matrix<double, 9, 1> step = H.ldlt().solve(-J.transpose() * r);
    if (!step.allFinite()) break;
    x += step;
    if (step.norm() < 1e-12) break;
  }
  return x;
}

// A from (s_x, s_y, s_z, a_yz, a_zy, a_zx) as in Tedaldi eq. 10 (lower triangular, unit scale
// at x = 0) and the bias.
Eigen::Matrix3d AccMatrix(const Eigen::Matrix<double, 9, 1>& x) {
  Eigen::Matrix3d T;
  T << 1, 0, 0,  //
      x[3], 1, 0,  //
      x[4], x[5], 1;
  return T * Eigen::Vector3d(1 + x[0], 1 + x[1], 1 + x[2]).asDiagonal();
}

Eigen::Matrix3d GyroMatrix(const Eigen::Matrix<double, 9, 1>& x) {
  return Eigen::Matrix3d::Identity() + Eigen::Map<const Eigen::Matrix3d>(x.data());
}

// Attitude change over samples [b, e] with calibrated rates (trapezoid per interval), the bias
// interpolated between the rests' rates.
Eigen::Matrix3d IntegrateTurn(const ImuStream& s, Eigen::Index b, Eigen::Index e, const Eigen::Matrix3d& G,
                              const Eigen::Vector3d& bias_b, const Eigen::Vector3d& bias_e) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  const double t0 = s.t[b], span = std::max(s.t[e] - s.t[b], 1e-9);
  auto rate = [&](Eigen::Index i) {
    const double u = (s.t[i] - t0) / span;
    return Eigen::Vector3d(G * (s.gyro.row(i).transpose() - ((1 - u) * bias_b + u * bias_e)));
  };
  Eigen::Vector3d w_prev = rate(b);
  for (Eigen::Index i = b + 1; i <= e; ++i) {
    const Eigen::Vector3d w = rate(i);
    const Eigen::Vector3d phi = 0.5 * (w_prev + w) * (s.t[i] - s.t[i - 1]);
    const double a = phi.norm();
    if (a > 1e-15) q = q * Eigen::Quaterniond(Eigen::AngleAxisd(a, phi / a));
    w_prev = w;
  }
  return q.normalized().toRotationMatrix();
}

}  // namespace

std::string ImuCalibrationConfig::Validate() const {
  if (!(gravity_mps2 > 9.7 && gravity_mps2 < 9.9)) return "gravity_mps2 must be in (9.7, 9.9)";
  if (!(rest_window_s > 0)) return "rest_window_s must be > 0";
  if (!(rest_max_rate > 0)) return "rest_max_rate must be > 0";
  if (!(min_rest_s > 2 * rest_trim_s && rest_trim_s >= 0)) return "need min_rest_s > 2 rest_trim_s >= 0";
  if (min_rests < 4) return "min_rests must be >= 4";
  if (max_iterations < 1) return "max_iterations must be >= 1";
  return "";
}

ImuCalibration CalibrateImu(const ImuStream& s, const ImuCalibrationConfig& c, const std::string& what) {
  const std::string err = c.Validate();
  if (!err.empty()) throw InputError(what, "calibration config", err);
  if (s.size() < 100) throw InputError(what, "samples", "too few samples (" + std::to_string(s.size()) + ")");
  if (!s.acc.allFinite() || !s.gyro.allFinite()) throw InputError(what, "samples", "non-finite values");
  const std::vector<Rest> rests = FindRests(s, c);
  if (!rests.empty()) {  // units: at rest the accelerometer reads |g|
    double g_rest = 0;
    for (const Rest& r : rests) g_rest += r.acc.norm() / static_cast<double>(rests.size());
    if (g_rest < 0.5 * c.gravity_mps2 || g_rest > 2 * c.gravity_mps2)
      throw InputError(what, "acc", "|a| at rest is " + std::to_string(g_rest) +
                                        ", not near g: the accelerometer must be in m/s^2");
  }
  if (static_cast<int>(rests.size()) < c.min_rests)
    throw InputError(what, "rests", "found " + std::to_string(rests.size()) + " rests of at least " +
                                        std::to_string(c.min_rest_s) + " s, need " +
                                        std::to_string(c.min_rests) +
                                        " (hold the sensor still in many orientations)");
  ImuCalibration out;
  out.rests = static_cast<int>(rests.size());
  out.turns = out.rests - 1;
  const double g2 = c.gravity_mps2 * c.gravity_mps2;

  // 2. Accelerometer: r_k = |g|^2 - |A (a_k - b)|^2, normalized by |g|^2.
  const auto acc_res = [&](const Eigen::Matrix<double, 9, 1>& x) {
    Eigen::VectorXd r(rests.size());
    const Eigen::Matrix3d A = AccMatrix(x);
    for (std::size_t k = 0; k < rests.size(); ++k)
      r[static_cast<Eigen::Index>(k)] = (g2 - (A * (rests[k].acc - x.tail<3>())).squaredNorm()) / g2;
    return r;
  };
  Eigen::Matrix<double, 9, 1> xa = Eigen::Matrix<double, 9, 1>::Zero();
  auto rms_g = [&](const Eigen::Matrix<double, 9, 1>& x) {
    double sq = 0;
    const Eigen::Matrix3d A = AccMatrix(x);
    for (const Rest& r : rests) sq += std::pow((A * (r.acc - x.tail<3>())).norm() - c.gravity_mps2, 2);
    return std::sqrt(sq / static_cast<double>(rests.size()));
  };
  out.acc_rms_before = rms_g(xa);
  xa = GaussNewton(acc_res, xa, c.max_iterations);
  out.acc_rms_after = rms_g(xa);
  out.acc_matrix = AccMatrix(xa);
  out.acc_bias = xa.tail<3>();
  if (!out.acc_matrix.allFinite() || std::abs(out.acc_matrix.determinant() - 1) > 0.2)
    throw InputError(what, "acc", "the accelerometer fit did not converge (rests too alike?)");

  // 3. Gyroscope: gravity direction carried across each turn.
  std::vector<Eigen::Vector3d> u(rests.size());
  for (std::size_t k = 0; k < rests.size(); ++k)
    u[k] = (out.acc_matrix * (rests[k].acc - out.acc_bias)).normalized();
  const auto gyro_res = [&](const Eigen::Matrix<double, 9, 1>& x) {
    const Eigen::Matrix3d G = GyroMatrix(x);
    Eigen::VectorXd r(3 * (rests.size() - 1));
    for (std::size_t k = 0; k + 1 < rests.size(); ++k) {
      // From the middle of rest k to the middle of rest k+1 (the rests' mean directions).
      const Eigen::Index b = (rests[k].begin + rests[k].end) / 2, e = (rests[k + 1].begin + rests[k + 1].end) / 2;
      const Eigen::Matrix3d dR = IntegrateTurn(s, b, e, G, rests[k].gyro, rests[k + 1].gyro);
      r.segment<3>(3 * static_cast<Eigen::Index>(k)) = u[k + 1] - dR.transpose() * u[k];
    }
    return r;
  };
  Eigen::Matrix<double, 9, 1> xg = Eigen::Matrix<double, 9, 1>::Zero();
  auto rms_deg = [&](const Eigen::Matrix<double, 9, 1>& x) {
    const Eigen::VectorXd r = gyro_res(x);
    double sq = 0;
    for (Eigen::Index k = 0; k < r.size() / 3; ++k) sq += std::pow(r.segment<3>(3 * k).norm(), 2);
    return std::sqrt(sq / static_cast<double>(r.size() / 3)) * 180.0 / M_PI;
  };
  out.gyro_rms_before_deg = rms_deg(xg);
  xg = GaussNewton(gyro_res, xg, c.max_iterations);
  out.gyro_rms_after_deg = rms_deg(xg);
  out.gyro_matrix = GyroMatrix(xg);
  out.gyro_bias_first_rest = rests.front().gyro;
  if (!out.gyro_matrix.allFinite() || std::abs(out.gyro_matrix.determinant() - 1) > 0.2)
    throw InputError(what, "gyro", "the gyroscope fit did not converge (turns too few or about one axis?)");
  return out;
}

ImuStream ApplyImuCalibration(const ImuStream& stream, const ImuCalibration& c) {
  ImuStream out = stream;
  out.acc = stream.acc * c.acc_matrix.transpose();
  out.gyro = stream.gyro * c.gyro_matrix.transpose();
  return out;
}

}  // namespace vins
