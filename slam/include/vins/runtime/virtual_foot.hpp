#pragma once
// The virtual foot IMU of a recording, from its torso IMU alone (mode lins+vins): the gait
// classifier (DIR/gait_classifier.pt) labels the stream online, the per-gait ResNet-GRU
// exports of the manifest (DIR/models.yaml) synthesize the foot IMU, and the VINS runs on it
// with the classified gait switching its detector. Torch stays behind infer/'s pimpl headers.
#include <string>

#include "vins/runtime/foot_strides.hpp"

namespace vins::runtime {

struct VirtualFootOptions {
  int threads = 1;       ///< intra-op threads of the models
  int64_t classifier_stride = 20;  ///< [samples] between classified windows
};

/// The virtual foot IMU of a recording, on the torso clock, with the classified gait per sample.
struct VirtualFootStream {
  ImuStream foot;                 ///< synthesized foot IMU at the torso's time stamps
  std::vector<Gait> gait;         ///< classified (filtered) gait per sample
  int gait_spans = 0;             ///< gait changes + 1
  std::string gait_timeline_csv;  ///< the classifier's timeline (infer::GaitTimelineCsv)
  double synth_ms = 0;            ///< [ms] classifier + virtual IMU compute
};

/// Classifies the torso stream and synthesizes the foot with the manifest's models.
/// InputError (naming the file) for a missing, corrupt or mismatched model.
VirtualFootStream SynthesizeVirtualFoot(const Recording& rec, const std::string& models_dir,
                                        const VirtualFootOptions& options);

/// Strides of the virtual foot (times on the torso clock). InputError (naming the file) for a
/// missing, corrupt or mismatched model.
FootStrides StridesFromVirtualFoot(const Recording& rec, const std::string& models_dir,
                                   const ins::NavigatorConfig& cfg,
                                   const VirtualFootOptions& options, const std::string& where);

}  // namespace vins::runtime
