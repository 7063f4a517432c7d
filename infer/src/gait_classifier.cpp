#include "vins/infer/gait_classifier.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "vins/common/errors.hpp"
#include "vins/data/resample.hpp"
#include "vins/infer/torchscript_model.hpp"

namespace vins::infer {

struct GaitClassifier::Impl {
  TorchScriptModel model;
  std::vector<Gait> classes;
};

GaitClassifier::GaitClassifier(const std::string& path, const GaitClassifierInput& input) {
  TorchScriptModel model = TorchScriptModel::Load(path);
  ExpectedInput e;
  e.kind = "gait_classifier";
  e.window = input.window;
  e.rate_hz = input.rate_hz;
  e.channels = input.channels;
  model.Validate(e);
  std::vector<Gait> classes;
  for (std::size_t i = 0; i < model.metadata().classes.size(); ++i) {
    classes.push_back(ParseGait(model.metadata().classes[i], path + ": classes[" + std::to_string(i) + "]"));
  }
  if (classes.size() < 2) throw InputError(path, "classes", "fewer than 2 class names in the metadata");
  model.OptimizeForInference();
  impl_ = std::make_unique<Impl>(Impl{std::move(model), std::move(classes)});
}

GaitClassifier::~GaitClassifier() = default;
GaitClassifier::GaitClassifier(GaitClassifier&&) noexcept = default;
GaitClassifier& GaitClassifier::operator=(GaitClassifier&&) noexcept = default;

int64_t GaitClassifier::window() const { return impl_->model.metadata().window; }
double GaitClassifier::rate_hz() const { return impl_->model.metadata().rate_hz; }
const std::vector<Gait>& GaitClassifier::classes() const { return impl_->classes; }
const std::string& GaitClassifier::path() const { return impl_->model.metadata().path; }

std::vector<GaitPrediction> GaitClassifier::ClassifyWindows(const float* samples, int64_t n) {
  std::vector<GaitPrediction> out;
  if (n <= 0) return out;
  const int64_t w = window();
  // from_blob does not copy; the module does not write to its input.
  const torch::Tensor x = torch::from_blob(const_cast<float*>(samples), {n, w, 6}, torch::kFloat32);
  const torch::Tensor p = impl_->model.Forward(x).to(torch::kFloat64).contiguous();
  const auto k = static_cast<int64_t>(impl_->classes.size());
  VINS_CHECK(p.dim() == 2 && p.size(0) == n && p.size(1) == k,
             "gait classifier output has the wrong shape");
  const double* d = p.data_ptr<double>();
  out.reserve(static_cast<std::size_t>(n));
  for (int64_t i = 0; i < n; ++i) {
    GaitPrediction g;
    g.probs.assign(d + i * k, d + (i + 1) * k);
    const auto arg = std::max_element(g.probs.begin(), g.probs.end()) - g.probs.begin();
    g.gait = impl_->classes[static_cast<std::size_t>(arg)];
    out.push_back(std::move(g));
  }
  return out;
}

GaitPrediction GaitClassifier::ClassifyWindow(const float* samples) {
  return ClassifyWindows(samples, 1).front();
}

std::vector<GaitTimelineEntry> GaitClassifier::ClassifyStream(const ImuStream& torso,
                                                              const StreamOptions& o) {
  if (o.stride < 1) throw InputError("gait classifier", "stride", std::to_string(o.stride) + " must be >= 1");
  if (o.batch < 1) throw InputError("gait classifier", "batch", std::to_string(o.batch) + " must be >= 1");
  std::vector<GaitTimelineEntry> out;
  if (torso.size() < 2) return out;
  const double rate = rate_hz();
  const int64_t w = window();
  // Uniform torso-clock grid t_k = t0 + k / rate, as the dataset builder resamples (resample.hpp).
  const double t0 = torso.t(0);
  const auto n_grid = static_cast<int64_t>(std::floor((torso.t(torso.size() - 1) - t0) * rate)) + 1;
  std::vector<float> grid(static_cast<std::size_t>(n_grid) * 6);
  std::vector<unsigned char> valid(static_cast<std::size_t>(n_grid));
  Eigen::Index hint = 0;
  for (int64_t k = 0; k < n_grid; ++k) {
    valid[static_cast<std::size_t>(k)] =
        InterpolateImu(torso, t0 + double(k) / rate, o.max_gap_s, hint, &grid[static_cast<std::size_t>(k) * 6]) ? 1 : 0;
  }
  // Window ends every stride samples; a window with an invalid sample is skipped.
  std::vector<int64_t> ends;
  int64_t run = 0;  // valid samples ending at k
  for (int64_t k = 0; k < n_grid; ++k) {
    run = valid[static_cast<std::size_t>(k)] ? run + 1 : 0;
    if (k + 1 >= w && (k + 1 - w) % o.stride == 0 && run >= w) ends.push_back(k);
  }
  GaitFilter filter(o.filter, static_cast<int>(classes().size()));
  std::vector<float> batch;
  for (std::size_t b = 0; b < ends.size(); b += static_cast<std::size_t>(o.batch)) {
    const std::size_t nb = std::min<std::size_t>(static_cast<std::size_t>(o.batch), ends.size() - b);
    batch.resize(nb * static_cast<std::size_t>(w) * 6);
    for (std::size_t i = 0; i < nb; ++i) {
      const int64_t start = ends[b + i] - w + 1;
      std::copy(grid.begin() + start * 6, grid.begin() + (start + w) * 6,
                batch.begin() + static_cast<std::ptrdiff_t>(i * static_cast<std::size_t>(w) * 6));
    }
    const std::vector<GaitPrediction> preds = ClassifyWindows(batch.data(), static_cast<int64_t>(nb));
    for (std::size_t i = 0; i < nb; ++i) {
      GaitTimelineEntry e;
      e.t = t0 + double(ends[b + i]) / rate;
      e.raw = preds[i].gait;
      e.filtered = classes()[static_cast<std::size_t>(filter.Update(preds[i].probs))];
      e.probs = preds[i].probs;
      out.push_back(std::move(e));
    }
  }
  return out;
}

std::string GaitTimelineCsv(const std::vector<Gait>& classes, const std::vector<GaitTimelineEntry>& timeline) {
  std::string csv = "t,gait,p_walk,p_run,p_uphill,p_downhill\n";
  char buf[160];
  for (const auto& e : timeline) {
    double p[kNumGaits] = {0, 0, 0, 0};
    for (std::size_t i = 0; i < classes.size() && i < e.probs.size(); ++i) p[static_cast<int>(classes[i])] = e.probs[i];
    std::snprintf(buf, sizeof(buf), "%.6f,%s,%.6f,%.6f,%.6f,%.6f\n", e.t, GaitName(e.filtered).c_str(), p[0], p[1],
                  p[2], p[3]);
    csv += buf;
  }
  return csv;
}

}  // namespace vins::infer
