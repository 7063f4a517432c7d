#pragma once
// The LINS navigation state and IMU forward propagation (strapdown, right-perturbation error
// state). Error-state order (18): [dtheta, dp, dv, dbg, dba, dg] (see kIdx*).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

namespace vins::lins {

constexpr int kStateDim = 18;
constexpr int kIdxRot = 0, kIdxPos = 3, kIdxVel = 6, kIdxBg = 9, kIdxBa = 12, kIdxGrav = 15;
using StateVec = Eigen::Matrix<double, kStateDim, 1>;
using StateCov = Eigen::Matrix<double, kStateDim, kStateDim>;

struct NavState {
  double t = 0;                                         ///< [s] torso clock
  Eigen::Matrix3d R_w_b = Eigen::Matrix3d::Identity();  ///< body (torso IMU) -> world
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();        ///< [m]
  Eigen::Vector3d v_w = Eigen::Vector3d::Zero();        ///< [m/s]
  Eigen::Vector3d bg = Eigen::Vector3d::Zero();         ///< [rad/s] gyro bias
  Eigen::Vector3d ba = Eigen::Vector3d::Zero();         ///< [m/s^2] accelerometer bias
  Eigen::Vector3d g_w = Eigen::Vector3d(0, 0, -9.80665);  ///< [m/s^2] gravity, world frame

  /// x (+) dx: R Exp(dtheta), the rest additive.
  NavState BoxPlus(const StateVec& dx) const;
  /// x (-) y: the dx with y (+) dx = x.
  StateVec BoxMinus(const NavState& y) const;
  Eigen::Isometry3d T_w_b() const;
};

/// IMU white-noise densities and bias random walks used by the filter.
struct ImuNoise {
  double acc_noise_density = 2e-3;   ///< [m/s^2/sqrt(Hz)]
  double gyro_noise_density = 3e-4;  ///< [rad/s/sqrt(Hz)]
  double acc_bias_walk = 2e-4;       ///< [m/s^2/sqrt(s)]
  double gyro_bias_walk = 2e-5;      ///< [rad/s/sqrt(s)]
  double gravity_walk = 0.0;         ///< [m/s^2/sqrt(s)] (0: gravity constant)
  std::string Validate() const;
};

/// One strapdown step over dt with measured specific force acc_b and rate gyro_b (held
/// constant over the step). If F is given, fills the error-state transition
/// dx(t+dt) = F dx(t) (first order), the Jacobian checked numerically in the tests.
NavState Propagate(const NavState& x, const Eigen::Vector3d& acc_b, const Eigen::Vector3d& gyro_b,
                   double dt, StateCov* F = nullptr);

/// Process noise over dt for the error state.
StateCov ProcessNoise(const ImuNoise& n, double dt);

/// The still-start ambiguity: a still IMU measures only f_b = R^T g e_z + b_a, so roll and
/// pitch aligned with b_a = 0 are off by the right-perturbed tilt error dtheta = A db_a with
/// A = [f_b]x / |f_b|^2 (first order; from u x dtheta = -db_a, u = g up_b, across u). Returns A
/// for the mean specific force f_b of the still window.
Eigen::Matrix3d TiltErrorPerAccBias(const Eigen::Vector3d& f_b);

}  // namespace vins::lins
