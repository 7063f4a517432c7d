#pragma once
// Multi-position IMU calibration without external equipment (Tedaldi, Pretto, Menegatti,
// ICRA 2014): the sensor rests in many orientations and is turned between them.
//  1. Rests are found from the gyro: the rate norm, averaged over `rest_window_s`, below
//     `rest_max_rate` for at least `min_rest_s`; each rest's mean specific force and rate are
//     taken over its middle (trimmed by `rest_trim_s` at both ends).
//  2. Accelerometer (Tedaldi eq. 10): a_c = A (a_m - b_a), A lower triangular (3 scales, 3
//     non-orthogonality angles; the calibrated frame has x along the accelerometer's x and y in
//     its xy-plane), 9 parameters from sum_k (|g|^2 - |a_c,k|^2)^2 over the rests.
//  3. Gyroscope (Tedaldi eq. 16-18): w_c = G (w_m - b_g(t)), G a full 3x3 (scales,
//     misalignment to the calibrated accelerometer frame), b_g interpolated linearly between the
//     rates of the two rests around a turn. Integrating w_c over the turn k -> k+1 (trapezoid,
//     unit quaternions) gives dR; the gravity direction at rest k+1 must be dR^T u_k, u_k the
//     calibrated gravity direction at rest k: residual u_{k+1} - dR^T u_k (3 per turn).
//  Both are Gauss-Newton problems with central-difference Jacobians (9 parameters each).
// Turn-on biases differ at every power-up: b_a and the rest rates are reported, but a
// navigator applies A and G only and estimates its biases itself (ApplyImuCalibration).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "vins/data/imu_stream.hpp"

namespace vins {

struct ImuCalibrationConfig {
  double gravity_mps2 = 9.80665;  ///< |g| at the calibration site
  double rest_window_s = 0.25;    ///< [s] moving average of |w| for rest detection
  double rest_max_rate = 0.03;    ///< [rad/s] a rest's averaged |w - w_first_rest| stays below
  double min_rest_s = 1.0;        ///< [s] shorter still periods are not rests
  double rest_trim_s = 0.3;       ///< [s] trimmed off both ends of a rest before averaging
  int min_rests = 10;             ///< fewer rests: error (the 9 + 9 parameters need many poses)
  int max_iterations = 50;
  std::string Validate() const;   ///< "" when valid, else the problem naming the key
};

/// Apply to a stream of the same unit: a <- acc_matrix a, w <- gyro_matrix w.
struct ImuCalibration {
  Eigen::Matrix3d acc_matrix = Eigen::Matrix3d::Identity();   ///< A
  Eigen::Vector3d acc_bias = Eigen::Vector3d::Zero();         ///< b_a of this recording [m/s^2]
  Eigen::Matrix3d gyro_matrix = Eigen::Matrix3d::Identity();  ///< G
  Eigen::Vector3d gyro_bias_first_rest = Eigen::Vector3d::Zero();  ///< [rad/s] this recording
  int rests = 0;
  int turns = 0;
  double acc_rms_before = 0, acc_rms_after = 0;    ///< [m/s^2] rms of |a| - g over the rests
  double gyro_rms_before_deg = 0, gyro_rms_after_deg = 0;  ///< [deg] rms gravity-direction miss per turn
};

/// Calibrates from one recording of the sensor through rests and turns. Throws InputError
/// (naming `what`, e.g. the file and the stream) when it finds too few rests or the fit fails.
ImuCalibration CalibrateImu(const ImuStream& stream, const ImuCalibrationConfig& config,
                            const std::string& what);

/// The stream with A and G applied (biases untouched: the navigator estimates them).
ImuStream ApplyImuCalibration(const ImuStream& stream, const ImuCalibration& calibration);

/// YAML text of a calibration (keys: sensor, acc_matrix, gyro_matrix, acc_bias,
/// gyro_bias_first_rest, rests, turns, fit rms) and its reader (strict: unknown keys and
/// non-finite or singular matrices are errors naming the file).
std::string ImuCalibrationToYaml(const ImuCalibration& c, const std::string& sensor);
ImuCalibration LoadImuCalibration(const std::string& path);

}  // namespace vins
