#pragma once
// Random rigid-body vibration of the torso: what the smooth gait model (bob, stride-harmonic
// attitude) lacks on a real legged robot. Two physical sources, both measured on the real Go1
// (configs/sim/go1_trot_realism.yaml cites the recording and the statistic of each number):
// - stride-to-stride variability and actuator/frame vibration: band-limited Gaussian noise of
//   the body's linear acceleration and angular rate, flat within each configured band;
// - touchdown bursts: bands marked `bursts` are amplitude-modulated by every leg's touchdowns,
//   m(t) = floor + peak * sum_td A_td exp(-((t - t_td - delay) / width)^2 / 2) with a
//   lognormal amplitude A_td of unit mean per touchdown, normalized to unit
//   mean square over the moving time, so a band's configured RMS is its RMS while moving.
// Both are scaled by the motion envelope (0 standing, 1 moving: a standing robot's servos
// hold still). The perturbation is a displacement dp_b and a small rotation dtheta_b in the
// body frame, tabulated with exact first and second derivatives (spectral synthesis) and
// interpolated C2, so the IMU (from finite differences of the pose) and the LiDAR see the same
// motion. Eigen only.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace vins::sim {

/// One band of the vibration spectrum: RMS of the body's acceleration and rate per body axis.
struct VibrationBand {
  double lo_hz = 20, hi_hz = 40;                          ///< [Hz] band edges, lo < hi
  Eigen::Vector3d acc_rms_mps2 = Eigen::Vector3d::Zero();  ///< [m/s^2] x y z, RMS while moving
  Eigen::Vector3d gyro_rms_rads = Eigen::Vector3d::Zero(); ///< [rad/s] x y z, RMS while moving
  bool bursts = false;  ///< modulated by the touchdowns (else stationary while moving)
};

struct TorsoVibrationParams {
  std::vector<VibrationBand> bands;  ///< empty: no vibration (the smooth model alone)
  double burst_floor = 0.35;    ///< [-] modulation level between touchdowns (before normalization)
  double burst_peak = 0.6;      ///< [-] added at a touchdown's burst centre, per leg
  double burst_delay_s = 0.01;  ///< [s] burst centre after the touchdown
  double burst_width_s = 0.03;  ///< [s] Gaussian width (sigma) of a burst
  /// [-] std of the log of each touchdown's burst amplitude (lognormal, unit mean): impacts
  /// differ from step to step (touchdown speed, terrain)
  double burst_log_std = 0.0;
  double grid_rate_hz = 500;    ///< [Hz] table rate; the highest band edge must be below 0.4x this
  bool enabled() const { return !bands.empty(); }
  bool IsValid(std::string* why = nullptr) const;
};

class TorsoVibration {
 public:
  TorsoVibration();  ///< none: At() gives zero
  /// Draws the vibration over [0, duration_s]. `touchdowns_s`: every leg's touchdown times;
  /// `moving(tau)` in [0, 1]: the motion envelope (its derivatives are taken numerically: it
  /// must be smooth on the scale of 1 ms). Deterministic for a seed. Throws InputError
  /// ("torso_vibration: ...") for invalid parameters.
  static TorsoVibration Build(const TorsoVibrationParams& params, double duration_s,
                              std::vector<double> touchdowns_s,
                              const std::function<double(double)>& moving, std::uint64_t seed);

  bool empty() const;
  /// Body-frame displacement [m] and rotation vector [rad] at true time tau.
  void At(double tau, Eigen::Vector3d* dp_b, Eigen::Vector3d* dtheta_b) const;

  TorsoVibration(const TorsoVibration&);
  TorsoVibration& operator=(const TorsoVibration&);
  TorsoVibration(TorsoVibration&&) noexcept;
  TorsoVibration& operator=(TorsoVibration&&) noexcept;
  ~TorsoVibration();

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;  // immutable once built: copies share the tables
};

}  // namespace vins::sim
