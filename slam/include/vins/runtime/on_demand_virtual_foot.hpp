#pragma once
// The virtual foot IMU and its VINS computed only while the fusion needs them (seed 000 §2:
// "otherwise ... the computation of the virtual inertial information is not activated").
//
// Per scan the fusion switch (fusion_switch.hpp) says whether VINS constrains LINS. When it
// switches on, a segment opens `warmup_s` back in the buffered torso IMU (the constraint needs
// strides that ended latency_s + window_s before the scan); while the switch is on, and for
// `idle_off_s` after it went off, the segment is extended to the scan time every `chunk_s`:
// the gait classifier labels the new torso windows, the per-gait ResNet-GRU synthesizes the
// foot samples that became final, and the VINS reruns over the segment's last horizon_s,
// aligned on the first stance there (no still start mid-walk); its strides replace those of
// that stretch in the fusion's track. Otherwise nothing is computed.
// Causal: a scan at time t uses torso samples up to t only.
#include <memory>
#include <string>
#include <vector>

#include "vins/data/recording.hpp"
#include "vins/fusion/vins_fusion.hpp"
#include "vins/fusion/vins_velocity_constraint.hpp"
#include "vins/ins/zupt_navigator.hpp"

namespace vins::runtime {

struct OnDemandOptions {
  fusion::VirtualImuCompute schedule;  ///< warm-up, chunk, idle tail, VINS horizon (fusion.virtual_imu)
  int threads = 1;          ///< intra-op threads of the models
  int64_t classifier_stride = 20;  ///< [samples] between classified windows
  std::string Validate() const;
};

struct OnDemandStats {
  int segments = 0;
  Eigen::Index torso_samples = 0;       ///< in the recording
  Eigen::Index synthesized_samples = 0; ///< torso samples turned into virtual foot samples
  double synth_ms = 0;                  ///< [ms] classifier + virtual IMU
  double vins_ms = 0;                   ///< [ms] VINS reruns
  int vins_runs = 0;
};

class OnDemandVirtualFoot {
 public:
  /// Loads DIR/gait_classifier.pt and the manifest's exports (InputError naming the file for a
  /// missing, corrupt or mismatched model). `nav` is the virtual foot's VINS config; its
  /// alignment is switched to `stance` (segments start mid-walk).
  OnDemandVirtualFoot(const Recording& rec, const std::string& models_dir,
                      const ins::NavigatorConfig& nav, const OnDemandOptions& options,
                      const std::string& where);
  ~OnDemandVirtualFoot();

  /// One scan (the fusion's StrideSource): t the scan's state time, active the switch state.
  void Update(double t, bool active, fusion::StrideVelocityTrack& track);

  const OnDemandStats& stats() const { return stats_; }
  /// The classified gait timeline of all segments (infer::GaitTimelineCsv).
  std::string GaitTimelineCsv() const;

 private:
  struct Impl;
  void Open(double t);
  void Extend(double t, fusion::StrideVelocityTrack& track);

  std::unique_ptr<Impl> impl_;
  OnDemandStats stats_;
};

}  // namespace vins::runtime
