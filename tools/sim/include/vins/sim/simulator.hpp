#pragma once
// One simulated session: trajectory -> ideal torso and foot IMU signals on a dense true-time
// grid -> each IMU's errors and clock -> a vins::Recording with ground truth (README
// "Recording file"). The torso IMU frame is the body frame; the foot IMU frame is the foot
// frame of motion.hpp. Gravity is included: at rest the accelerometer reads +g on the axis
// that points up.
#include <cstdint>
#include <string>

#include "vins/data/recording.hpp"
#include "vins/sim/imu_model.hpp"
#include "vins/sim/motion.hpp"

namespace vins::sim {

struct SimConfig {
  RobotGeometry robot;
  MotionOptions motion;
  GaitTable gaits = GaitTable::Go1Defaults();
  ImuSpec torso_imu = DatasheetBmi088();
  ImuSpec foot_imu = DatasheetIcm20948();
  double grid_rate_hz = 1000;  ///< [Hz] true-time grid of the ideal signals (before the filter)
  double truth_rate_hz = 200;  ///< [Hz] truth samples (tau axis)
  bool IsValid(std::string* why = nullptr) const;
};

struct SessionSpec {
  std::string name;
  Route route;
  std::uint64_t seed = 0;  ///< draws the motion variation, IMU errors and clocks
};

/// Ideal specific force and angular rate of the torso / foot IMU on the grid tau_k = tau0 + k dt,
/// k < n: second differences of positions, rotation-vector differences of attitudes (O(dt^2)).
IdealImuSignal IdealTorsoSignal(const Trajectory& traj, double tau0, double dt, Eigen::Index n);
IdealImuSignal IdealFootSignal(const Trajectory& traj, double tau0, double dt, Eigen::Index n);

/// The session's trajectory, exactly as SimulateSession builds it (same seed derivation).
Trajectory BuildSessionTrajectory(const SimConfig& config, const SessionSpec& session);

/// The unit errors (ImuUnitErrors) of the two IMUs of a session.
struct SessionImuUnits {
  ImuUnitErrors torso, foot;
};

/// Simulates one session. Throws InputError for an invalid configuration or route.
/// `units` (optional) receives the unit errors the session drew for its two IMUs.
Recording SimulateSession(const SimConfig& config, const SessionSpec& session,
                          SessionImuUnits* units = nullptr);

/// A multi-position IMU calibration (Tedaldi et al., ICRA 2014, §III): the sensor rests in
/// `poses` orientations for `hold_s` each (the first for `first_hold_s`), turned between them
/// in `turn_s` about a random axis by a random angle in [min_turn_deg, max_turn_deg] with a
/// smooth (zero-rate at both ends) profile. The sensor does not translate, so it measures
/// gravity and the turn rates only.
struct ImuCalibrationMotion {
  int poses = 30;
  double first_hold_s = 10.0;  ///< [s] the first rest (the gyro noise level, the start bias)
  double hold_s = 3.0;         ///< [s]
  double turn_s = 2.0;         ///< [s]
  double min_turn_deg = 60.0;
  double max_turn_deg = 150.0;
  bool IsValid(std::string* why = nullptr) const;
};

/// Both IMU units of a session (`units`, as SimulateSession drew them: the same physical
/// sensors) through a calibration motion: the torso and the foot IMU each turned the same way
/// (e.g. on one calibration cube before mounting). Everything that belongs to a power-up, not
/// to the unit (turn-on bias, bias processes, noise, clocks), is drawn afresh from `seed`.
/// The truth holds the attitudes (torso and foot, the same), zero positions, no contact.
Recording SimulateImuCalibration(const SimConfig& config, const ImuCalibrationMotion& motion,
                                 const SessionImuUnits& units, std::uint64_t seed,
                                 const std::string& name);

}  // namespace vins::sim
