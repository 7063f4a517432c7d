#pragma once
// Foot strides on the torso clock, the input of the VINS constraint (fusion/).
//  * real foot IMU (mode lins+foot, an upper bound): the recorded foot stream, on its own clock,
//    synchronized to the torso clock from the signals (data_collection clock_sync);
//  * virtual foot IMU (mode lins+vins): synthesized from the torso IMU alone by the exported
//    models (infer/), already on the torso clock.
// Both run the same VINS (ins/zupt_navigator) with the gait-switched detector.
#include <string>
#include <vector>

#include "vins/data/clock_sync.hpp"
#include "vins/data/recording.hpp"
#include "vins/ins/zupt_navigator.hpp"

namespace vins::runtime {

struct FootStrides {
  std::vector<ins::StrideResult> strides;  ///< t_begin / t_end on the torso clock
  ClockMap foot_to_torso;                  ///< clock map used (identity for the virtual foot)
  double vins_ms = 0;                      ///< [ms] VINS compute (all samples)
  double synth_ms = 0;                     ///< [ms] virtual IMU synthesis (0 for the real foot)
  Eigen::Index samples = 0;
  std::string gait_timeline_csv;           ///< classified gait timeline (virtual foot only; vins_infer's CSV)
};

/// Gait per foot sample from the recording's controller events (torso clock), mapped through
/// `foot_to_torso`.
std::vector<Gait> GaitForFootSamples(const Recording& rec, const ImuStream& foot,
                                     const ClockMap& foot_to_torso);

/// Runs VINS on `foot` (timestamps on `foot_to_torso`'s source clock) and returns its strides
/// with times on the torso clock.
FootStrides StridesFromFootStream(const ImuStream& foot, const std::vector<Gait>& gait,
                                  const ClockMap& foot_to_torso, const ins::NavigatorConfig& cfg,
                                  const std::string& where);

/// The recorded foot IMU: clock sync from the signals, then StridesFromFootStream.
FootStrides StridesFromRealFoot(const Recording& rec, const ins::NavigatorConfig& cfg,
                                const ClockSyncConfig& sync, const std::string& where);

}  // namespace vins::runtime
