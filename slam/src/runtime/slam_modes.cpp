#include "vins/runtime/slam_modes.hpp"

#include <filesystem>

#include "vins/common/errors.hpp"
#include "vins/data/dataset_io.hpp"
#include "vins/ins/vins_config.hpp"
#include "vins/runtime/virtual_foot.hpp"

namespace vins::runtime {

bool IsFusionMode(const std::string& mode) { return mode == "lins+vins" || mode == "lins+foot"; }

FusionMode SetupFusionMode(const std::string& mode, const FusionModeInputs& in) {
  VINS_CHECK(in.recording != nullptr, "recording required");
  YamlMap root = YamlMap::LoadFile(in.slam_config);
  YamlMap fsec = root.Child("fusion");
  fusion::FusionConfig fcfg = fusion::ParseFusionConfig(fsec);
  if (mode == "lins+foot" && fcfg.stride_scale.virtual_foot_only) fcfg.stride_scale.enabled = false;
  if (fcfg.vins_config.empty()) throw InputError(in.slam_config, "fusion.vins_config", "required for mode " + mode);
  const std::string vins_cfg_path =
      mode == "lins+vins" && !fcfg.virtual_vins_config.empty() ? fcfg.virtual_vins_config : fcfg.vins_config;
  YamlMap vroot = YamlMap::LoadFile(vins_cfg_path);
  vroot.Accept("input");
  const ins::NavigatorConfig nav = ins::ParseNavigatorConfig(vroot);
  vroot.Finish();

  FusionMode m;
  m.config = fcfg;
  const std::string where = in.slam_config;
  if (mode == "lins+foot") {
    if (fcfg.foot_sync_config.empty())
      throw InputError(in.slam_config, "fusion.foot_sync_config", "required for mode lins+foot");
    const DatasetConfig dcfg = LoadDatasetConfig(fcfg.foot_sync_config);
    m.strides = StridesFromRealFoot(*in.recording, nav, dcfg.sync, where);
    m.description = "VINS on the recorded foot IMU (signal-synchronized), " +
                    std::to_string(m.strides.strides.size()) + " strides";
  } else if (mode == "lins+vins") {
    if (in.models_dir.empty()) throw InputError("--models", "", "mode lins+vins needs --models DIR");
    if (fcfg.virtual_imu.on_demand) {
      OnDemandOptions od;
      od.schedule = fcfg.virtual_imu;
      od.threads = in.threads;
      m.on_demand = std::make_unique<OnDemandVirtualFoot>(*in.recording, in.models_dir, nav, od, where);
      m.description = "VINS on the virtual foot IMU from " + in.models_dir +
                      ", computed while the fusion is on (warm-up " + std::to_string(od.schedule.warmup_s) + " s)";
    } else {
      VirtualFootOptions vo;
      vo.threads = in.threads;
      m.strides = StridesFromVirtualFoot(*in.recording, in.models_dir, nav, vo, where);
      m.description = "VINS on the virtual foot IMU from " + in.models_dir + ", " +
                      std::to_string(m.strides.strides.size()) + " strides (whole stream up front)";
    }
  } else {
    throw InputError("--mode", mode, "not a fusion mode");
  }
  m.fusion = std::make_unique<fusion::VinsFusion>(fcfg, fusion::StrideVelocityTrack(m.strides.strides));
  if (m.on_demand) {
    OnDemandVirtualFoot* od = m.on_demand.get();
    m.fusion->SetStrideSource([od](double t, bool active, fusion::StrideVelocityTrack& track) {
      od->Update(t, active, track);
    });
  }
  return m;
}

void FusionMode::Finish() {
  if (!on_demand) return;
  const OnDemandStats& s = on_demand->stats();
  strides.synth_ms = s.synth_ms;
  strides.vins_ms = s.vins_ms;
  strides.samples = s.synthesized_samples;
  strides.gait_timeline_csv = on_demand->GaitTimelineCsv();
}

}  // namespace vins::runtime
