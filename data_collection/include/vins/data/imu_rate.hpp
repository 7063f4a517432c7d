#pragma once
// Changing an IMU stream's rate, e.g. a Go1's 400 Hz torso IMU to the 200 Hz the models were
// trained at: a band-limited (Blackman-windowed sinc) low-pass evaluated directly at the output
// instants t_k = t_0 + k / rate, so filtering and resampling are one step, with no phase delay
// (a symmetric kernel) and uneven input stamps allowed. Each output is a weighted mean of the
// inputs within +-half_width of it (weights normalized to 1: the DC gain is exactly 1).
#include "vins/data/imu_stream.hpp"

namespace vins {

struct ImuRateOptions {
  double rate_hz = 200;     ///< [Hz] output rate
  double cutoff_hz = 0;     ///< [Hz] low-pass cut-off; 0: 0.4 x rate_hz (below the output Nyquist)
  double zero_crossings = 4;  ///< half-width of the kernel in zero crossings of the sinc (1 / 2 fc)
  std::string Validate() const;  ///< empty if valid, else "field: problem"
};

/// The stream at the new rate (same sensor, clock; nominal_rate_hz = rate_hz), from its first
/// to its last sample. InputError for invalid options, a cut-off above the input's Nyquist
/// rate, or fewer than two samples.
ImuStream ResampleImuStream(const ImuStream& in, const ImuRateOptions& options);

}  // namespace vins
