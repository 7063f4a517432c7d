#pragma once
// The loop closure's record as JSON (slam.json of vins_slam, vins_bench_lins's output).
#include <nlohmann/json.hpp>

#include "vins/lins/loop_closure.hpp"

inline nlohmann::json LoopClosureJson(const vins::lins::LoopClosure& lc) {
  nlohmann::json ev = nlohmann::json::array();
  for (const auto& e : lc.events())
    ev.push_back({{"t", e.t}, {"keyframe", e.keyframe}, {"matched", e.matched}, {"accepted", e.accepted},
                  {"reason", e.reason}, {"inliers", e.inliers}, {"source_points", e.source_points},
                  {"rms_m", e.rms_m}, {"eig_ratio", e.eig_ratio}, {"probe_disagreement_m", e.probe_disagreement_m},
                  {"shift_m", {e.shift_m.x(), e.shift_m.y(), e.shift_m.z()}}, {"shift_yaw_deg", e.shift_yaw_deg},
                  {"correction_m", {e.correction_m.x(), e.correction_m.y(), e.correction_m.z()}},
                  {"correction_yaw_deg", e.correction_yaw_deg}});
  return {{"closures", lc.closures()}, {"keyframes", lc.keyframes().size()}, {"tried", ev}};
}
