#include "vins/runtime/virtual_foot.hpp"

#include <chrono>
#include <filesystem>

#include "vins/common/errors.hpp"
#include "vins/common/log.hpp"
#include "vins/infer/gait_classifier.hpp"
#include "vins/infer/virtual_imu.hpp"

namespace vins::runtime {

VirtualFootStream SynthesizeVirtualFoot(const Recording& rec, const std::string& models_dir,
                                        const VirtualFootOptions& options) {
  namespace fs = std::filesystem;
  const std::string cls_path = (fs::path(models_dir) / "gait_classifier.pt").string();
  if (!fs::exists(cls_path)) throw InputError(cls_path, "", "gait classifier export not found");
  const auto t0 = std::chrono::steady_clock::now();

  infer::GaitClassifierInput in;
  in.rate_hz = rec.torso.nominal_rate_hz;
  infer::GaitClassifier classifier(cls_path, in);
  infer::StreamOptions so;
  so.stride = options.classifier_stride;
  const auto timeline = classifier.ClassifyStream(rec.torso, so);
  std::vector<infer::GaitSpan> spans;
  for (const auto& e : timeline)
    if (spans.empty() || spans.back().gait != e.filtered) spans.push_back({e.t, e.filtered});

  infer::VirtualImuOptions vo;
  vo.threads = options.threads;
  infer::VirtualImu vimu(models_dir, vo);
  VirtualFootStream out;
  out.foot = vimu.Synthesize(rec.torso, spans);
  out.synth_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  out.gait_spans = static_cast<int>(spans.size());
  out.gait_timeline_csv = infer::GaitTimelineCsv(classifier.classes(), timeline);
  log::Info("virtual foot IMU: " + std::to_string(out.foot.size()) + " samples, " +
            std::to_string(spans.size()) + " gait spans, " + std::to_string(out.synth_ms) + " ms");
  // Gait per virtual-foot sample from the classified timeline (torso clock = foot clock here),
  // by the same rule as controller events.
  std::vector<double> span_t;
  std::vector<Gait> span_gait;
  for (const auto& sp : spans) {
    span_t.push_back(sp.t);
    span_gait.push_back(sp.gait);
  }
  out.gait = ins::GaitPerSample(out.foot.t, span_t, span_gait);
  return out;
}

FootStrides StridesFromVirtualFoot(const Recording& rec, const std::string& models_dir,
                                   const ins::NavigatorConfig& cfg,
                                   const VirtualFootOptions& options, const std::string& where) {
  const VirtualFootStream vf = SynthesizeVirtualFoot(rec, models_dir, options);
  FootStrides out = StridesFromFootStream(vf.foot, vf.gait, ClockMap{}, cfg, where + ":virtual foot");
  out.synth_ms = vf.synth_ms;
  out.gait_timeline_csv = vf.gait_timeline_csv;
  return out;
}

}  // namespace vins::runtime
