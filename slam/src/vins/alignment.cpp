#include "vins/ins/alignment.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "vins/common/errors.hpp"
#include "vins/ins/zero_velocity_detector.hpp"

namespace vins::ins {

std::string AlignmentConfig::IsValid() const {
  if (!(window_s > 0)) return "alignment.window_s must be > 0";
  if (!(search_s >= window_s)) return "alignment.search_s must be >= window_s";
  if (!(max_gyro_radps > 0) || !(max_acc_std_mps2 > 0)) return "alignment limits must be > 0";
  if (!(still_change_sigmas >= 0)) return "alignment.still_change_sigmas must be >= 0 (0: off)";
  if (mode != "still" && mode != "stance") return "alignment.mode '" + mode + "' must be still or stance";
  if (!(stance_sigma_att_rad > 0)) return "alignment.stance_sigma_att_rad must be > 0";
  return {};
}

Eigen::Quaterniond RollPitchFromGravity(const Eigen::Vector3d& f) {
  const double roll = std::atan2(f.y(), f.z());
  const double pitch = std::atan2(-f.x(), std::sqrt(f.y() * f.y() + f.z() * f.z()));
  return (Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .normalized();
}

AlignmentResult AlignFromStill(const ImuStream& imu, const AlignmentConfig& config,
                               double rate_hz, const std::string& where) {
  const Eigen::Index n = imu.size();
  const Eigen::Index W = std::max<Eigen::Index>(2, std::lround(config.window_s * rate_hz));
  if (n < W) {
    throw InputError(where, "samples", "only " + std::to_string(n) +
                                           " samples; alignment needs a still window of " +
                                           std::to_string(W));
  }
  const double t_limit = imu.t[0] + config.search_s;
  double best_gyro = 1e300, best_std = 1e300;
  for (Eigen::Index b = 0; b + W <= n && imu.t[b] <= t_limit; ++b) {
    double sn = 0, sn2 = 0, sw = 0;
    Eigen::Vector3d sf = Eigen::Vector3d::Zero(), sg = Eigen::Vector3d::Zero();
    for (Eigen::Index i = b; i < b + W; ++i) {
      const double fn = imu.acc.row(i).norm();
      sn += fn;
      sn2 += fn * fn;
      sw += imu.gyro.row(i).norm();
      sf += imu.acc.row(i).transpose();
      sg += imu.gyro.row(i).transpose();
    }
    const double mean_n = sn / W;
    const double std_n = std::sqrt(std::max(0.0, sn2 / W - mean_n * mean_n));
    const double mean_w = sw / W;
    best_gyro = std::min(best_gyro, mean_w);
    best_std = std::min(best_std, std_n);
    if (mean_w > config.max_gyro_radps || std_n > config.max_acc_std_mps2) continue;
    AlignmentResult r;
    r.begin = b;
    r.end = b + W;
    r.mean_f_b = sf / W;
    r.mean_omega_b = sg / W;
    r.g_measured_mps2 = r.mean_f_b.norm();
    if (r.g_measured_mps2 > 0.5 && r.g_measured_mps2 < 1.5) {
      std::ostringstream m;
      m << "still-period specific force is " << r.g_measured_mps2
        << "; the accelerometer looks like it is in g, not m/s^2 (set the CSV acc unit to g)";
      throw InputError(where, "acc", m.str());
    }
    if (r.g_measured_mps2 < 8.8 || r.g_measured_mps2 > 10.8) {
      std::ostringstream m;
      m << "still-period specific force is " << r.g_measured_mps2
        << " m/s^2, not gravity (9.8): wrong unit or scale";
      throw InputError(where, "acc", m.str());
    }
    // Extend the still period window by window for the gyro bias estimate
    // (AlignmentConfig::still_change_sigmas).
    r.still_end = r.end;
    Eigen::Matrix<double, 6, 1> sum = Eigen::Matrix<double, 6, 1>::Zero(), sum2 = sum;
    const auto sample = [&](Eigen::Index i) {
      Eigen::Matrix<double, 6, 1> x;
      x << imu.gyro.row(i).transpose(), imu.acc.row(i).transpose();
      return x;
    };
    for (Eigen::Index i = r.begin; i < r.end; ++i) {
      const Eigen::Matrix<double, 6, 1> x = sample(i);
      sum += x;
      sum2 += x.cwiseAbs2();
    }
    bool extended = false;
    while (r.still_end + W <= n) {
      double wn = 0, fn = 0, fn2 = 0;
      Eigen::Matrix<double, 6, 1> win = Eigen::Matrix<double, 6, 1>::Zero(), win2 = win;
      for (Eigen::Index i = r.still_end; i < r.still_end + W; ++i) {
        const double a = imu.acc.row(i).norm();
        wn += imu.gyro.row(i).norm();
        fn += a;
        fn2 += a * a;
        const Eigen::Matrix<double, 6, 1> x = sample(i);
        win += x;
        win2 += x.cwiseAbs2();
      }
      const double m_f = fn / W;
      bool still = wn / W <= config.max_gyro_radps &&
                   std::sqrt(std::max(0.0, fn2 / W - m_f * m_f)) <= config.max_acc_std_mps2;
      if (still && config.still_change_sigmas > 0) {
        const double N = static_cast<double>(r.still_end - r.begin);
        const Eigen::Matrix<double, 6, 1> mean = sum / N;
        // Floors far below MEMS noise keep a quantized, nearly constant axis from failing on one LSB.
        Eigen::Matrix<double, 6, 1> floor2;
        floor2 << Eigen::Vector3d::Constant(1e-8), Eigen::Vector3d::Constant(1e-6);
        const Eigen::Matrix<double, 6, 1> var = (sum2 / N - mean.cwiseAbs2()).cwiseMax(floor2);
        const double se = std::sqrt(1.0 / W + 1.0 / N);
        for (int j = 0; j < 6 && still; ++j)
          still = std::abs(win[j] / W - mean[j]) <= config.still_change_sigmas * std::sqrt(var[j]) * se;
      }
      if (!still) break;
      sum += win;
      sum2 += win2;
      r.still_end += W;
      extended = true;
    }
    if (extended && config.still_change_sigmas > 0) r.still_end -= W;
    r.mean_omega_b = imu.gyro.middleRows(r.begin, r.still_end - r.begin).colwise().mean().transpose();
    r.q_w_b = RollPitchFromGravity(r.mean_f_b);
    r.z_axis_up = r.mean_f_b.z() > 0;
    return r;
  }
  std::ostringstream m;
  m << "no still period of " << config.window_s << " s in the first " << config.search_s
    << " s to align on (quietest window: mean |gyro| " << best_gyro << " rad/s > "
    << config.max_gyro_radps << " or |acc| std " << best_std << " m/s^2 > "
    << config.max_acc_std_mps2 << ")";
  throw InputError(where, "imu", m.str());
}

bool AlignFromStance(const ImuStream& imu, const std::vector<std::uint8_t>& stance,
                     const AlignmentConfig& config, double rate_hz, AlignmentResult& out) {
  const Eigen::Index W = std::max<Eigen::Index>(2, std::lround(config.window_s * rate_hz));
  for (const StanceRun& r : StanceRuns(stance)) {
    if (r.size() < W || r.end > imu.size()) continue;
    const Eigen::Vector3d f = imu.acc.middleRows(r.begin, r.size()).colwise().mean().transpose();
    if (!(f.norm() > 8.8 && f.norm() < 10.8)) continue;
    out = AlignmentResult{};
    out.begin = r.begin;
    out.end = r.end;
    out.still_end = r.end;
    out.mean_f_b = f;
    out.g_measured_mps2 = f.norm();
    out.q_w_b = RollPitchFromGravity(f);
    out.z_axis_up = f.z() > 0;
    return true;
  }
  return false;
}

}  // namespace vins::ins
