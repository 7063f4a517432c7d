#pragma once
// Online gait classification with the SENet export (issue 3): loads DIR/gait_classifier.pt,
// checks its metadata against what the caller feeds it, classifies single windows, and turns a
// torso IMU stream into a gait timeline whose filtered gait does not flicker at transitions.
// Torch-free header (pimpl): safe to include from the SLAM runtime.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "vins/data/gait.hpp"
#include "vins/data/imu_stream.hpp"

namespace vins::infer {

/// What the caller will feed the classifier.
struct GaitClassifierInput {
  double rate_hz = 0;    ///< [Hz] torso IMU rate (0: take the model's, no check)
  int64_t window = 0;    ///< [samples] window the caller cuts (0: take the model's)
  std::vector<std::string> channels{"acc_x", "acc_y", "acc_z", "gyro_x", "gyro_y", "gyro_z"};
};

/// Majority vote over the last raw decisions plus hysteresis: the filtered gait switches only
/// when another gait has been the majority for `hold` consecutive windows and its mean
/// probability over the vote window is at least `switch_probability`.
struct GaitFilterConfig {
  int majority_window = 5;          ///< [windows] raw decisions in the vote
  int hold = 2;                     ///< [windows] the new majority must persist this long
  double switch_probability = 0.6;  ///< mean probability the new gait needs to take over

  std::string Validate() const;     ///< empty when valid
};

class GaitFilter {
 public:
  GaitFilter(GaitFilterConfig config, int num_classes);
  /// Feeds the probabilities of one window; returns the filtered class index.
  int Update(const std::vector<double>& probs);
  void Reset();
  int current() const { return current_; }

 private:
  GaitFilterConfig cfg_;
  int k_;
  std::vector<std::vector<double>> recent_;  // ring of the last majority_window probability vectors
  std::size_t next_ = 0;
  int current_ = -1;
  int candidate_ = -1;
  int candidate_count_ = 0;
};

struct GaitPrediction {
  Gait gait = Gait::kWalk;      ///< argmax
  std::vector<double> probs;    ///< in GaitClassifier::classes() order
};

struct GaitTimelineEntry {
  double t = 0;                 ///< [s] torso clock of the window's last sample
  Gait raw = Gait::kWalk;       ///< this window's argmax
  Gait filtered = Gait::kWalk;  ///< after the majority / hysteresis filter
  std::vector<double> probs;    ///< in classes() order
};

struct StreamOptions {
  int64_t stride = 20;          ///< [samples] step between window ends (at the model rate)
  double max_gap_s = 0.05;      ///< [s] raw gaps longer than this invalidate windows across them
  int batch = 64;               ///< windows per forward pass
  GaitFilterConfig filter;
};

class GaitClassifier {
 public:
  /// Loads and validates (InputError: missing/corrupt file, not a gait classifier, window,
  /// rate or channels differing from `input`, class names that are not gaits).
  GaitClassifier(const std::string& path, const GaitClassifierInput& input);
  ~GaitClassifier();
  GaitClassifier(GaitClassifier&&) noexcept;
  GaitClassifier& operator=(GaitClassifier&&) noexcept;

  int64_t window() const;
  double rate_hz() const;
  const std::vector<Gait>& classes() const;
  const std::string& path() const;

  /// One window: window() x 6 floats, time-major, raw SI (m/s^2, rad/s).
  GaitPrediction ClassifyWindow(const float* samples);
  /// n windows laid out one after the other.
  std::vector<GaitPrediction> ClassifyWindows(const float* samples, int64_t n);
  /// A torso stream on its own clock: resampled onto a uniform grid at rate_hz() (linear
  /// interpolation on its timestamps, like the dataset builder), windows ending every stride.
  std::vector<GaitTimelineEntry> ClassifyStream(const ImuStream& torso, const StreamOptions& options);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The gait timeline as CSV, one row per classified window: header
/// t,gait,p_walk,p_run,p_uphill,p_downhill (t on the torso clock at the window's end; `gait` the
/// filtered gait, the probabilities the window's own, columns in the fixed gait order).
/// `classes`: GaitClassifier::classes(), the order of each entry's probs.
std::string GaitTimelineCsv(const std::vector<Gait>& classes, const std::vector<GaitTimelineEntry>& timeline);

}  // namespace vins::infer
