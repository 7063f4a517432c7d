#pragma once
// Initial alignment from a still period: roll and pitch from the mean specific force, with the
// gravity direction found in the data (a sensor may have z up, acc_z ~ +g, or z down, ~ -g).
// At rest the specific force points up, so R_w_b is chosen with R_w_b * fbar = (0, 0, |fbar|):
//   roll = atan2(fbar_y, fbar_z), pitch = atan2(-fbar_x, sqrt(fbar_y^2 + fbar_z^2)), yaw = 0,
//   R_w_b = Rz(0) Ry(pitch) Rx(roll).
// Heading is unobservable from a foot IMU and set to zero.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "vins/data/imu_stream.hpp"

namespace vins::ins {

struct AlignmentConfig {
  double window_s = 0.1;          ///< [s] length of the still window averaged (PyShoe: 20 samples)
  double search_s = 10.0;         ///< [s] the still window must start within this time
  double max_gyro_radps = 0.05;   ///< [rad/s] mean |omega| in a still window
  double max_acc_std_mps2 = 0.1;  ///< [m/s^2] std of |f| in a still window
  bool gyro_bias_from_still = false;  ///< initialize b_g with the mean gyro of the whole still period
  /// The still period is extended window by window while a window passes the limits above and
  /// its mean gyro and specific force, per axis, stay within still_change_sigmas standard errors
  /// of the still period's so far (k sigma sqrt(1/W + 1/N), sigma the per-axis sample std of the
  /// still so far); the last window before the first that fails is dropped too (motion starts
  /// gradually). 0: the limits alone. Why: a walk's first second turns a torso at ~0.01 rad/s,
  /// under any absolute limit a turn-on bias allows (simulated route, default seed: the BMI088's
  /// still ran 1 s into the walk and its z bias came out 1.8e-3 rad/s off, 6 deg/min of yaw).
  double still_change_sigmas = 4.0;
  /// `still`: align on a still period (above). `stance`: align on the first detected stance of
  /// at least window_s (a stream that starts mid-walk, e.g. the virtual foot switched on when
  /// LiDAR degenerates): roll/pitch from the stance's mean specific force, gravity magnitude
  /// assumed (9.80665 unless gravity_mps2 is set; a stance's |f| carries centripetal terms),
  /// no gyro bias estimate, and the attitude prior widened to stance_sigma_att_rad.
  std::string mode = "still";
  double stance_sigma_att_rad = 0.05;  ///< [rad] initial attitude sigma of a stance alignment
  bool FromStance() const { return mode == "stance"; }
  std::string IsValid() const;
};

struct AlignmentResult {
  Eigen::Index begin = 0, end = 0;   ///< still window [begin, end)
  Eigen::Vector3d mean_f_b = Eigen::Vector3d::Zero();      ///< [m/s^2]
  Eigen::Vector3d mean_omega_b = Eigen::Vector3d::Zero();  ///< [rad/s] mean gyro over the still period
  Eigen::Index still_end = 0;        ///< end of the still period (the window extended while still)
  double g_measured_mps2 = 0;        ///< |mean f|
  Eigen::Quaterniond q_w_b = Eigen::Quaterniond::Identity();
  bool z_axis_up = true;             ///< the sensor's z axis points up at rest
};

/// Roll/pitch from a mean specific force (no data checks).
Eigen::Quaterniond RollPitchFromGravity(const Eigen::Vector3d& mean_f_b);

/// Finds the first still window and aligns on it. Throws InputError naming `where` when
/// there is none, or when the accelerometer is evidently not in m/s^2 (e.g. in g).
AlignmentResult AlignFromStill(const ImuStream& imu, const AlignmentConfig& config,
                               double rate_hz, const std::string& where);

/// Aligns on the first stance run (stance[k] != 0) of at least config.window_s whose mean
/// specific force is gravity-sized (8.8-10.8 m/s^2); begin/end/still_end bound that run.
/// False when there is none (the caller decides whether that is an error).
bool AlignFromStance(const ImuStream& imu, const std::vector<std::uint8_t>& stance,
                     const AlignmentConfig& config, double rate_hz, AlignmentResult& out);

}  // namespace vins::ins
