#pragma once
// Analytic foot trajectories and the perfect IMU they produce, for tests and benchmarks.
// Each stride: stance (foot still) for `duty` of the period, then a swing with
//   x = x0 + L (tau - sin(2 pi tau) / (2 pi)),  z = h (1 - cos(2 pi tau)) / 2,
//   pitch = P (1 - cos(2 pi tau)) / 2,                tau in [0, 1] over the swing,
// along the current heading, which turns by `turn_rad` per stride during the swing.
// IMU sample k covers (t_{k-1}, t_k] and is sampled to match the mechanization of
// strapdown.hpp: gyro at the interval's mid time, specific force = R(t_k)^T (a_w(t_mid) - g_w).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "vins/data/imu_stream.hpp"

namespace vins::ins {

struct SyntheticFootConfig {
  double rate_hz = 200;        ///< [Hz]
  double still_s = 1.0;        ///< [s] still period at the start
  int strides = 10;
  double period_s = 1.1;       ///< [s] stride period
  double duty = 0.5;           ///< stance fraction
  double length_m = 1.2;       ///< [m] stride length
  double height_m = 0.12;      ///< [m] swing height
  double pitch_rad = 0.6;      ///< [rad] swing pitch amplitude
  double turn_rad = 0.05;      ///< [rad] heading change per stride
  double g_mps2 = 9.80665;
  /// true: a MEMS-like IMU that reports the instantaneous values at t_k (gyro and specific force
  /// at t_k) instead of the interval-matched samples above (NavigatorConfig::gyro_point_samples).
  bool point_samples = false;
  /// Mounting: body->foot-frame rotation of the sensor (e.g. z down: rotation by pi about x).
  Eigen::Quaterniond q_foot_sensor = Eigen::Quaterniond::Identity();
};

struct SyntheticFoot {
  ImuStream imu;                        ///< perfect foot IMU
  std::vector<Eigen::Vector3d> p_w;     ///< truth at each sample time
  std::vector<Eigen::Vector3d> v_w;
  std::vector<Eigen::Quaterniond> q_w_b;
  std::vector<std::uint8_t> stance;     ///< 1 in stance (velocity exactly zero)
};

SyntheticFoot MakeSyntheticFoot(const SyntheticFootConfig& config);

}  // namespace vins::ins
