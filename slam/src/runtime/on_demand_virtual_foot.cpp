#include "vins/runtime/on_demand_virtual_foot.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "vins/common/errors.hpp"
#include "vins/infer/gait_classifier.hpp"
#include "vins/infer/virtual_imu.hpp"

namespace vins::runtime {

std::string OnDemandOptions::Validate() const {
  const std::string e = schedule.Validate();
  if (!e.empty()) return e;
  if (threads < 1) return "threads must be >= 1";
  if (classifier_stride < 1) return "classifier_stride must be >= 1";
  return {};
}

struct OnDemandVirtualFoot::Impl {
  const ImuStream* torso = nullptr;
  ins::NavigatorConfig nav;
  OnDemandOptions opt;
  std::string where;
  infer::GaitClassifier classifier;
  infer::VirtualImu vimu;
  infer::GaitFilter filter;
  std::vector<infer::GaitTimelineEntry> timeline;  // all segments
  std::vector<float> window;                       // W x 6, time-major

  // The open segment.
  bool open = false;
  double t_begin = 0;            // [s] its first torso sample
  Eigen::Index next = 0;         // next torso sample to feed
  Eigen::Index fed = 0;          // torso samples fed since it opened
  Eigen::Index chunk = 1;        // [samples] chunk_s at the torso rate
  double last_active_t = -1e300;
  bool have_gait = false;
  std::vector<Eigen::Index> pending;  // fed before the first classification
  std::vector<infer::FootSample> foot;  // its virtual foot within the VINS horizon

  Impl(const Recording& rec, const std::string& models_dir, const ins::NavigatorConfig& n,
       const OnDemandOptions& o, const std::string& w)
      : torso(&rec.torso), nav(n), opt(o), where(w),
        classifier(ClassifierPath(models_dir), ClassifierInput(rec)),
        vimu(models_dir, VimuOptions(o)),
        filter(infer::StreamOptions{}.filter, static_cast<int>(classifier.classes().size())) {
    window.resize(static_cast<std::size_t>(classifier.window()) * 6);
    chunk = std::max<Eigen::Index>(1, std::lround(o.schedule.chunk_s * rec.torso.nominal_rate_hz));
  }

  static std::string ClassifierPath(const std::string& models_dir) {
    const std::string p = (std::filesystem::path(models_dir) / "gait_classifier.pt").string();
    if (!std::filesystem::exists(p)) throw InputError(p, "", "gait classifier export not found");
    return p;
  }
  static infer::GaitClassifierInput ClassifierInput(const Recording& rec) {
    infer::GaitClassifierInput in;
    in.rate_hz = rec.torso.nominal_rate_hz;
    return in;
  }
  static infer::VirtualImuOptions VimuOptions(const OnDemandOptions& o) {
    infer::VirtualImuOptions v;
    v.threads = o.threads;
    return v;
  }

  /// Classifies the window that ends at torso sample i (the classifier's own raw input).
  void Classify(Eigen::Index i) {
    const Eigen::Index W = classifier.window();
    for (Eigen::Index r = 0; r < W; ++r) {
      const Eigen::Index k = i - W + 1 + r;
      for (int c = 0; c < 3; ++c) {
        window[static_cast<std::size_t>(r * 6 + c)] = static_cast<float>(torso->acc(k, c));
        window[static_cast<std::size_t>(r * 6 + 3 + c)] = static_cast<float>(torso->gyro(k, c));
      }
    }
    const infer::GaitPrediction p = classifier.ClassifyWindow(window.data());
    const int f = filter.Update(p.probs);
    infer::GaitTimelineEntry e;
    e.t = torso->t[i];
    e.raw = p.gait;
    e.filtered = classifier.classes()[static_cast<std::size_t>(f)];
    e.probs = p.probs;
    timeline.push_back(e);
    if (!have_gait || vimu.gait() != e.filtered) vimu.SetGait(e.filtered);
    have_gait = true;
  }

  void Feed(Eigen::Index i) {
    ++fed;
    pending.push_back(i);
    const Eigen::Index W = classifier.window();
    if (fed >= W && (fed - W) % opt.classifier_stride == 0) Classify(i);
    if (!have_gait) return;
    for (Eigen::Index k : pending)
      vimu.Push(torso->t[k], torso->acc.row(k).transpose(), torso->gyro.row(k).transpose(), &foot);
    pending.clear();
  }
};

OnDemandVirtualFoot::OnDemandVirtualFoot(const Recording& rec, const std::string& models_dir,
                                         const ins::NavigatorConfig& nav,
                                         const OnDemandOptions& options, const std::string& where) {
  const std::string e = options.Validate();
  if (!e.empty()) throw InputError(where, "fusion.virtual_imu", e);
  ins::NavigatorConfig n = nav;
  n.alignment.mode = "stance";
  impl_ = std::make_unique<Impl>(rec, models_dir, n, options, where);
  stats_.torso_samples = rec.torso.size();
}

OnDemandVirtualFoot::~OnDemandVirtualFoot() = default;

void OnDemandVirtualFoot::Open(double t) {
  Impl& m = *impl_;
  const Eigen::VectorXd& ts = m.torso->t;
  const double* b = ts.data();
  m.next = std::lower_bound(b, b + ts.size(), t - m.opt.schedule.warmup_s) - b;
  m.t_begin = m.next < ts.size() ? ts[m.next] : t;
  m.fed = 0;
  m.have_gait = false;
  m.pending.clear();
  m.foot.clear();
  m.vimu.Reset();
  m.filter.Reset();
  m.open = true;
  ++stats_.segments;
}

void OnDemandVirtualFoot::Update(double t, bool active, fusion::StrideVelocityTrack& track) {
  Impl& m = *impl_;
  if (active) m.last_active_t = t;
  if (!m.open) {
    if (!active) return;
    Open(t);
    Extend(t, track);
    return;
  }
  if (!active && t - m.last_active_t > m.opt.schedule.idle_off_s) {  // close: compute stays off
    m.open = false;
    return;
  }
  Extend(t, track);
}

void OnDemandVirtualFoot::Extend(double t, fusion::StrideVelocityTrack& track) {
  Impl& m = *impl_;
  const Eigen::VectorXd& ts = m.torso->t;
  const double* b = ts.data();
  const Eigen::Index end = std::upper_bound(b, b + ts.size(), t) - b;  // samples up to t
  // A fresh segment is computed at once; an open one waits for a chunk of new data.
  if (m.fed > 0 && end - m.next < m.chunk) return;
  if (end <= m.next) return;
  const auto t0 = std::chrono::steady_clock::now();
  for (Eigen::Index i = m.next; i < end; ++i) m.Feed(i);
  stats_.synthesized_samples += end - m.next;
  m.next = end;
  const auto t1 = std::chrono::steady_clock::now();
  stats_.synth_ms += std::chrono::duration<double, std::milli>(t1 - t0).count();

  // The VINS rerun covers the last horizon_s; older foot samples are no longer needed.
  const double t_from = std::max(m.t_begin, t - m.opt.schedule.horizon_s);
  const auto first = std::lower_bound(m.foot.begin(), m.foot.end(), t_from,
                                      [](const infer::FootSample& f, double tq) { return f.t < tq; });
  m.foot.erase(m.foot.begin(), first);
  const Eigen::Index n = static_cast<Eigen::Index>(m.foot.size());
  if (n < 2) return;
  ImuStream s;
  s.clock = "torso";
  s.nominal_rate_hz = m.torso->nominal_rate_hz;
  s.Resize(n);
  std::vector<Gait> gait(static_cast<std::size_t>(n));
  for (Eigen::Index k = 0; k < n; ++k) {
    const infer::FootSample& f = m.foot[static_cast<std::size_t>(k)];
    s.t[k] = f.t;
    s.acc.row(k) = f.acc.transpose();
    s.gyro.row(k) = f.gyro.transpose();
    gait[static_cast<std::size_t>(k)] = f.gait;
  }
  ins::RunOptions ro;
  ro.store_samples = false;
  ro.allow_unaligned = true;  // a young segment may not have a stance yet
  ins::ZuptResult r = ins::RunZuptNavigator(s, gait, m.nav, m.where + ":virtual foot (on demand)", ro);
  stats_.vins_ms +=
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
  ++stats_.vins_runs;
  if (!r.aligned) return;
  if (r.strides.empty()) return;
  // The run covers strides from its aligning stance on; earlier ones stay as they were.
  const double t_cover = r.strides.front().t_begin;
  track.ReplaceFrom(t_cover, std::move(r.strides));
}

std::string OnDemandVirtualFoot::GaitTimelineCsv() const {
  return infer::GaitTimelineCsv(impl_->classifier.classes(), impl_->timeline);
}

}  // namespace vins::runtime
