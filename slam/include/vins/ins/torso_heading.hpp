#pragma once
// Heading aid for the foot VINS from the torso IMU of the same robot (`vins_zupt --heading torso`).
//
// Yaw is not observable from zero-velocity updates. A calf/foot IMU pitches by about 1 rad every
// step, so its gyro's scale-factor and cross-axis errors (ICM-20948: 0.5 %, 0.67 %) integrate
// into 17-41 deg of heading drift over the 350 m route even with a perfect tilt (measured,
// issue 5 note). The torso turns only when the robot turns, so the same kind of errors cost it
// orders of magnitude less. The foot keeps what it measures well (stride length, from ZUPT
// between stances); the torso supplies the heading changes:
//
//   torso yaw  psi_T(t): q <- q (x) Exp((omega_k - b_g) dt), started from the still-start
//              alignment (roll/pitch from gravity, b_g = mean still gyro), yaw of the body x axis;
//   correction at each stance onset k (anchors, the foot at rest):
//              c_k = [psi_T(t_k) - psi_T(t_0)] - [psi_F(k) - psi_F(0)]   (psi_F: filter yaw, unwrapped),
//              linear in the sample index between anchors, 0 before the first, held after the last;
//   re-headed  p'_i = p'_{i-1} + R_z(c_i) (p_i - p_{i-1}),   q'_i = R_z(c_i) q_i.
//
// A clock offset dt between foot and torso gives an error psi_T' dt at a turn, which the next
// anchors remove (c is re-evaluated from absolute yaw differences), so it does not accumulate.
#include <Eigen/Core>
#include <string>

#include "vins/data/imu_stream.hpp"
#include "vins/ins/alignment.hpp"
#include "vins/ins/zupt_navigator.hpp"

namespace vins::ins {

/// Heading of a body over time [rad], unwrapped.
struct YawTrack {
  Eigen::VectorXd t;
  Eigen::VectorXd yaw;
  /// Linear interpolation, clamped to the ends.
  double At(double t_query) const;
};

/// Torso yaw by gyro integration from the still-start alignment (header). InputError (naming
/// `where`) when the torso has no still start or fewer than 2 samples.
YawTrack TorsoYawTrack(const ImuStream& torso, const AlignmentConfig& alignment, double rate_hz,
                       const std::string& where);

/// Replaces the filter's heading changes by the track's between stance onsets (header), in
/// place: samples' p_w and q_w_b, strides' displacement and heading change. Needs stored
/// samples (RunOptions::store_samples). The foot's heading is that of `heading_axis_b`
/// (NavigatorConfig::heading_axis_b). Returns the correction at the last anchor [rad].
double ApplyHeadingTrack(ZuptResult& result, const YawTrack& track,
                         const Eigen::Vector3d& heading_axis_b = Eigen::Vector3d::UnitX());

}  // namespace vins::ins
