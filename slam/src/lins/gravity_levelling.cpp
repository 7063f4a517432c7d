#include "vins/lins/gravity_levelling.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "vins/common/errors.hpp"

namespace vins::lins {

std::string LevellingConfig::Validate() const {
  if (!(window_s > 0)) return "levelling.window_s: must be > 0, got " + std::to_string(window_s);
  if (!(max_tilt_std_mrad > 0))
    return "levelling.max_tilt_std_mrad: must be > 0, got " + std::to_string(max_tilt_std_mrad);
  if (min_windows < 3) return "levelling.min_windows: must be >= 3, got " + std::to_string(min_windows);
  return "";
}

Eigen::Matrix3d LevellingRotation(const Eigen::Vector3d& g_w) {
  return Eigen::Quaterniond::FromTwoVectors(g_w, -Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

namespace {

/// Attitude at t between poses at t_a < t_b with attitudes q_a, q_b (slerp).
Eigen::Matrix3d AttitudeAt(double t_a, const Eigen::Quaterniond& q_a, double t_b, const Eigen::Quaterniond& q_b,
                           double t) {
  const double s = std::clamp((t - t_a) / (t_b - t_a), 0.0, 1.0);
  return q_a.slerp(s, q_b).toRotationMatrix();
}

/// One window of (1): y = mean(R f) - dv/T and Rbar.
struct Window {
  Eigen::Vector3d y;
  Eigen::Matrix3d R_mean;
};

}  // namespace

GravityLevel EstimateGravityLevel(const std::vector<LevellingPose>& poses, const ImuStream& imu,
                                  double gravity_mps2, const LevellingConfig& cfg) {
  const std::string e = cfg.Validate();
  if (!e.empty()) throw InputError("lins.levelling", e.substr(0, e.find(':')), e);
  if (!(gravity_mps2 > 0)) throw InputError("lins.levelling", "gravity_mps2", "must be > 0");
  for (std::size_t i = 1; i < poses.size(); ++i)
    if (!(poses[i].t > poses[i - 1].t))
      throw InputError("levelling poses", "t", "not increasing at t = " + std::to_string(poses[i].t));
  GravityLevel out;
  if (!cfg.enabled) {
    out.reason = "disabled";
    return out;
  }
  // Windows: whole pose intervals, each at least window_s long; the IMU samples inside.
  std::vector<Eigen::Quaterniond> q(poses.size());  // converted once, not per IMU sample
  for (std::size_t i = 0; i < poses.size(); ++i) q[i] = Eigen::Quaterniond(poses[i].R_w_b);
  std::vector<Window> win;
  Eigen::Index k = 0;
  // The rate the gap test below expects: the configured one, else the stream's own mean rate.
  const double span = imu.size() > 1 ? imu.t[imu.size() - 1] - imu.t[0] : 0.0;
  const double rate = imu.nominal_rate_hz > 0 ? imu.nominal_rate_hz : span > 0 ? (imu.size() - 1) / span : 0.0;
  for (std::size_t a = 0; a + 1 < poses.size();) {
    std::size_t b = a + 1;
    while (b + 1 < poses.size() && poses[b].t - poses[a].t < cfg.window_s) ++b;
    const double T = poses[b].t - poses[a].t;
    if (T < cfg.window_s) break;
    while (k < imu.size() && imu.t[k] < poses[a].t) ++k;
    Eigen::Vector3d sum_Rf = Eigen::Vector3d::Zero();
    Eigen::Matrix3d sum_R = Eigen::Matrix3d::Zero();
    int n = 0;
    for (std::size_t j = a; j < b; ++j) {
      for (; k < imu.size() && imu.t[k] < poses[j + 1].t; ++k) {
        const Eigen::Matrix3d R = AttitudeAt(poses[j].t, q[j], poses[j + 1].t, q[j + 1], imu.t[k]);
        sum_Rf += R * imu.acc.row(k).transpose();
        sum_R += R;
        ++n;
      }
    }
    // A window with a gap in the IMU (half its samples lost) is not used.
    if (n >= 0.5 * rate * T) {
      Window w;
      w.y = sum_Rf / n - (poses[b].v_w - poses[a].v_w) / T;
      w.R_mean = sum_R / n;
      win.push_back(w);
    }
    a = b;
  }
  out.windows = static_cast<int>(win.size());
  if (out.windows < cfg.min_windows) {
    out.reason = "only " + std::to_string(out.windows) + " windows of " + std::to_string(cfg.window_s) + " s";
    return out;
  }
  // x = [g_x, g_y, b_a]: rows of (1) are y + g_z e_z = [-I_3x2 | Rbar] x, g_z = -sqrt(g^2 - g_xy^2).
  const int m = 3 * out.windows;
  Eigen::MatrixXd A(m, 5);
  for (int i = 0; i < out.windows; ++i) {
    A.block<3, 2>(3 * i, 0) = -Eigen::Matrix<double, 3, 2>::Identity();
    A.block<3, 3>(3 * i, 2) = win[i].R_mean;
  }
  const Eigen::MatrixXd AtA = A.transpose() * A;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(AtA);
  if (!(eig.eigenvalues()(0) > 1e-9 * eig.eigenvalues()(4))) {
    out.reason = "one heading: the bias and the tilt cannot be told apart";
    return out;
  }
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(AtA);
  // |g_w| = g: the vertical part of the horizontal part x(0), x(1).
  const auto g_z_of = [gravity_mps2](const Eigen::VectorXd& x) {
    return -std::sqrt(std::max(0.0, gravity_mps2 * gravity_mps2 - (x(0) * x(0) + x(1) * x(1))));
  };
  Eigen::VectorXd x = Eigen::VectorXd::Zero(5), y(m);
  for (int it = 0; it < 3; ++it) {
    const double g_z = g_z_of(x);
    for (int i = 0; i < out.windows; ++i) y.segment<3>(3 * i) = win[i].y + Eigen::Vector3d(0, 0, g_z);
    x = ldlt.solve(A.transpose() * y);
  }
  const Eigen::VectorXd r = y - A * x;
  const double sigma2 = r.squaredNorm() / std::max(1, m - 5);
  out.residual_rms_mps2 = std::sqrt(r.squaredNorm() / m);
  const Eigen::Matrix2d C_gxy = sigma2 * ldlt.solve(Eigen::MatrixXd::Identity(5, 5)).topLeftCorner<2, 2>();
  out.tilt_std_mrad = 1e3 * std::sqrt(std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(C_gxy).eigenvalues()(1))) /
                      gravity_mps2;
  out.g_w = Eigen::Vector3d(x(0), x(1), g_z_of(x));
  out.ba_b = x.tail<3>();
  out.tilt_mrad = 1e3 * std::atan2(out.g_w.head<2>().norm(), -out.g_w.z());
  if (!(out.tilt_std_mrad <= cfg.max_tilt_std_mrad)) {
    out.reason = "tilt std " + std::to_string(out.tilt_std_mrad) + " mrad > max_tilt_std_mrad " +
                 std::to_string(cfg.max_tilt_std_mrad);
    return out;
  }
  out.R_level = LevellingRotation(out.g_w);
  out.applied = true;
  return out;
}

}  // namespace vins::lins
