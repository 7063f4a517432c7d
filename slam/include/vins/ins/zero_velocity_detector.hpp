#pragma once
// Zero-velocity (stance) detection for a foot IMU.
//  * Mean angular rate (seed 000, sec. 3.2.2): T_k = (1/W) sum_{i in window} |omega_i|  [rad/s].
//  * SHOE / GLRT (Skog et al., "Zero-velocity detection - an algorithm evaluation", IEEE TBME
//    2010, eq. 13):  T_k = (1/W) sum_i ( |f_i - g fbar/|fbar||^2 / sigma_a^2 + |omega_i|^2 / sigma_w^2 )
//    with fbar the window mean; PyShoe's form (its g, its sigmas, non-overlapping blocks of W).
// Stance where T_k < gamma_k. Window, noise scales and threshold are per gait, switched by a
// gait label per sample (the classifier's output, or given labels).
//
// Staying right across speeds within one gait: a fixed gamma does not. The stance floor of the
// statistic rises by orders of magnitude with speed (faster strides hit harder and rest
// shorter: on the 19 PyShoe trials the per-trial oracle SHOE threshold spans 7e5..6.5e8), while
// the swing peaks saturate near the same level. The adaptive mode therefore sets the threshold
// relative to the recent stance floor: gamma_k = clamp(10^margin * min_{j in window L} T_j,
// gamma_min, gamma_max), i.e. "stance = within `margin` decades of the quietest moment of the
// recent stride(s)". With L longer than one stride the window always holds a stance; the
// clamp keeps long still periods (floor at the noise level) and swing-only stretches sane.
#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "vins/data/gait.hpp"
#include "vins/data/imu_stream.hpp"

namespace vins::ins {

enum class DetectorKind { kShoe, kMeanAngularRate };
enum class ThresholdMode { kFixed, kAdaptive };

/// Detector parameters of one gait.
struct DetectorParams {
  DetectorKind kind = DetectorKind::kShoe;
  int window = 5;                  ///< [samples] W
  bool block_windows = false;      ///< true: PyShoe's non-overlapping blocks; false: centered sliding
  double sigma_a_mps2 = 0.00098;   ///< [m/s^2] SHOE accelerometer scale (PyShoe MicroStrain value)
  double sigma_w_radps = 8.7266463e-5;  ///< [rad/s] SHOE gyroscope scale
  double g_mps2 = 9.8029;          ///< [m/s^2] gravity inside the SHOE statistic (PyShoe value)
  ThresholdMode mode = ThresholdMode::kFixed;
  double threshold = 1e7;          ///< fixed gamma (SHOE: dimensionless; mean rate: rad/s)
  double adaptive_window_s = 1.5;  ///< [s] L, window of the stance-floor minimum
  bool adaptive_causal = false;    ///< floor from the past L only (online) instead of centered
  double adaptive_margin_log10 = 0.6;  ///< [decades] gamma = floor * 10^margin
  double min_threshold = 0;        ///< clamp of the adaptive gamma (statistic units)
  double max_threshold = 1e300;
  /// [s] stance runs shorter than this are dropped (0: keep all). A foot's stance lasts
  /// > 0.1 s at any gait; a shorter run is the SHOE statistic dipping in mid-swing, where the
  /// foot moves at ~constant velocity with little rotation (seen at 1.5 m/s on 15 deg slopes).
  double min_stance_s = 0;
  std::string IsValid() const;     ///< empty when valid, else what is wrong
};

struct DetectorConfig {
  std::map<Gait, DetectorParams> per_gait;  ///< gaits without an entry are an input error
  Gait default_gait = Gait::kWalk;          ///< used when no gait labels are given
  std::string IsValid() const;
};

/// Per-sample detector output.
struct StanceDetection {
  Eigen::VectorXd statistic;        ///< T_k
  Eigen::VectorXd threshold;        ///< gamma_k used
  std::vector<std::uint8_t> stance; ///< 1 = zero velocity
};

/// A run of consecutive stance samples, [begin, end).
struct StanceRun {
  Eigen::Index begin = 0, end = 0;
  Eigen::Index size() const { return end - begin; }
};
/// The stance runs of a label sequence, in order.
std::vector<StanceRun> StanceRuns(const std::vector<std::uint8_t>& stance);

/// SHOE statistic per sample for one parameter set.
Eigen::VectorXd ShoeStatistic(const ImuStream& imu, const DetectorParams& p);
/// Mean angular-rate statistic per sample.
Eigen::VectorXd MeanRateStatistic(const ImuStream& imu, const DetectorParams& p);
/// Sliding minimum of x over `window` samples, causal (ending at k) or centered on k.
Eigen::VectorXd SlidingMin(const Eigen::VectorXd& x, int window, bool causal);

/// Runs the detector. `gait` holds one label per sample, or is empty (default gait).
/// `rate_hz` converts the adaptive window to samples. Throws InputError (naming `where`)
/// for a gait without parameters or a label vector of the wrong length.
StanceDetection DetectStance(const ImuStream& imu, const std::vector<Gait>& gait,
                             const DetectorConfig& config, double rate_hz,
                             const std::string& where);

/// Gait label per sample from controller events (t, gait) on the same clock; samples before
/// the first event take the first event's gait.
std::vector<Gait> GaitPerSample(const Eigen::VectorXd& t, const std::vector<double>& event_t,
                                const std::vector<Gait>& event_gait);

}  // namespace vins::ins
