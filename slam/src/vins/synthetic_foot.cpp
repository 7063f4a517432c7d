#include "vins/ins/synthetic_foot.hpp"

#include <cmath>
#include <complex>

namespace vins::ins {

namespace {
struct Kin {
  Eigen::Vector3d p, v, a;
  Eigen::Quaterniond q;   // world <- sensor
  Eigen::Vector3d w_w;    // angular velocity in world
  bool stance;
};

// Kinematics at time t (analytic derivatives).
Kin Evaluate(const SyntheticFootConfig& c, double t) {
  Kin k;
  k.p.setZero();
  k.v.setZero();
  k.a.setZero();
  k.w_w.setZero();
  k.stance = true;
  double heading = 0, pitch = 0, dheading = 0, dpitch = 0;
  Eigen::Vector2d base = Eigen::Vector2d::Zero();
  const double tm = t - c.still_s;
  int done = 0;
  double tau = -1;
  if (tm > 0) {
    done = std::min(c.strides, static_cast<int>(std::floor(tm / c.period_s)));
    const double phase = tm - done * c.period_s;
    const double t_st = c.duty * c.period_s, t_sw = (1 - c.duty) * c.period_s;
    if (done < c.strides && phase > t_st) tau = (phase - t_st) / t_sw;
    // Completed strides.
    // sum_{i<done} L (cos i*turn, sin i*turn), in closed form (geometric series).
    if (std::abs(c.turn_rad) < 1e-12) {
      base = c.length_m * done * Eigen::Vector2d::UnitX();
    } else {
      const std::complex<double> z = std::polar(1.0, c.turn_rad);
      const std::complex<double> sum = (1.0 - std::pow(z, done)) / (1.0 - z);
      base = c.length_m * Eigen::Vector2d(sum.real(), sum.imag());
    }
    heading = done * c.turn_rad;
    if (tau >= 0) {
      const double T = t_sw, s2 = 2 * M_PI;
      const double s = tau - std::sin(s2 * tau) / s2;
      const double ds = (1 - std::cos(s2 * tau)) / T;
      const double dds = s2 * std::sin(s2 * tau) / (T * T);
      const double h0 = done * c.turn_rad;
      const Eigen::Vector2d dir(std::cos(h0), std::sin(h0));
      k.p.head<2>() = base + c.length_m * s * dir;
      k.v.head<2>() = c.length_m * ds * dir;
      k.a.head<2>() = c.length_m * dds * dir;
      const double cz = std::cos(s2 * tau), sz = std::sin(s2 * tau);
      k.p.z() = c.height_m * (1 - cz) / 2;
      k.v.z() = c.height_m * s2 * sz / (2 * T);
      k.a.z() = c.height_m * s2 * s2 * cz / (2 * T * T);
      pitch = c.pitch_rad * (1 - cz) / 2;
      dpitch = c.pitch_rad * s2 * sz / (2 * T);
      heading = h0 + c.turn_rad * s;
      dheading = c.turn_rad * ds;
      k.stance = false;
    } else {
      k.p.head<2>() = base;
    }
  }
  // R = Rz(heading) Ry(pitch) R_mount; omega_w = dheading e_z + dpitch Rz(heading) e_y.
  const Eigen::Quaterniond qz(Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond qy(Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()));
  k.q = (qz * qy * c.q_foot_sensor).normalized();
  k.w_w = dheading * Eigen::Vector3d::UnitZ() + dpitch * (qz * Eigen::Vector3d::UnitY());
  return k;
}
}  // namespace

SyntheticFoot MakeSyntheticFoot(const SyntheticFootConfig& c) {
  const double dt = 1.0 / c.rate_hz;
  const double total = c.still_s + c.strides * c.period_s + 1.0;
  const auto n = static_cast<Eigen::Index>(std::floor(total / dt));
  SyntheticFoot out;
  out.imu.Resize(n);
  out.imu.sensor = "synthetic";
  out.imu.clock = "foot";
  out.imu.nominal_rate_hz = c.rate_hz;
  const Eigen::Vector3d g_w(0, 0, -c.g_mps2);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double t = k * dt;
    const Kin now = Evaluate(c, t);
    const Kin mid = c.point_samples ? now : Evaluate(c, t - 0.5 * dt);
    out.imu.t[k] = t;
    const Eigen::Vector3d w_b = mid.q.conjugate() * mid.w_w;
    const Eigen::Vector3d f_b = now.q.conjugate() * (mid.a - g_w);
    out.imu.gyro.row(k) = w_b.transpose();
    out.imu.acc.row(k) = f_b.transpose();
    out.p_w.push_back(now.p);
    out.v_w.push_back(now.v);
    out.q_w_b.push_back(now.q);
    out.stance.push_back(now.stance ? 1 : 0);
  }
  return out;
}

}  // namespace vins::ins
