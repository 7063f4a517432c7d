#include "vins/train/regress_trainer.hpp"

#include <ATen/core/Generator.h>
#include <ATen/CPUGeneratorImpl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numeric>
#include <random>
#include <sstream>

#include "vins/common/atomic_file.hpp"
#include "vins/common/errors.hpp"
#include "vins/common/log.hpp"

namespace vins::train {

std::string RegressTrainOptions::Validate() const {
  auto bad = [](const char* f, double v, const char* why) {
    return std::string(f) + " = " + std::to_string(v) + ": " + why;
  };
  if (epochs < 1) return bad("epochs", epochs, "must be >= 1");
  if (batch_size < 1) return bad("batch_size", batch_size, "must be >= 1");
  if (!(lr > 0)) return bad("lr", lr, "must be > 0");
  if (weight_decay < 0) return bad("weight_decay", weight_decay, "must be >= 0");
  if (patience < 1) return bad("patience", patience, "must be >= 1");
  if (stance_weight < 0) return bad("stance_weight", stance_weight, "must be >= 0");
  if (!(stance_gyro_rad_s > 0)) return bad("stance_gyro_rad_s", stance_gyro_rad_s, "must be > 0");
  if (!(integral_weight >= 0)) return bad("integral_weight", integral_weight, "must be >= 0");
  if (max_train_seconds < 0) return bad("max_train_seconds", max_train_seconds, "must be >= 0");
  if (threads < 1) return bad("threads", threads, "must be >= 1");
  const std::string a = augment.Validate();
  if (!a.empty()) return "augment: " + a;
  return {};
}

RegressWindows RegressWindows::Index(const torch::Tensor& index) const {
  RegressWindows r;
  auto pick = [&](const torch::Tensor& t) {
    return t.defined() ? t.index_select(0, index) : torch::Tensor();
  };
  r.X = pick(X);
  r.Y = pick(Y);
  r.valid = pick(valid);
  r.contact = pick(contact);
  return r;
}

RegressWindows RegressWindows::Cat(const std::vector<RegressWindows>& parts) {
  RegressWindows r;
  auto cat = [&](auto member) {
    std::vector<torch::Tensor> v;
    for (const auto& p : parts) {
      if (p.size() == 0) continue;
      if (!(p.*member).defined()) return torch::Tensor();
      v.push_back(p.*member);
    }
    return v.empty() ? torch::Tensor() : torch::cat(v, 0);
  };
  r.X = cat(&RegressWindows::X);
  r.Y = cat(&RegressWindows::Y);
  r.valid = cat(&RegressWindows::valid);
  r.contact = cat(&RegressWindows::contact);
  return r;
}

RegressWindows AugmentRegressBatch(const RegressWindows& batch, const ImuAugmentConfig& a) {
  if (a.probability <= 0 || batch.size() == 0) return batch;
  torch::NoGradGuard ng;
  RegressWindows r;
  r.X = batch.X;
  r.Y = batch.Y;
  r.valid = batch.valid;
  if (a.time_scale > 0) {
    const int64_t B = batch.size();
    const torch::Tensor on = torch::rand({B}) < a.probability;
    const torch::Tensor s =
        torch::where(on, 1.0 + (torch::rand({B}) * 2 - 1) * a.time_scale, torch::ones({B}));
    r.X = TimeScaleWindows(batch.X.to(torch::kFloat32), s);
    r.Y = TimeScaleWindows(batch.Y.to(torch::kFloat32), s);
    if (batch.valid.defined())
      r.valid = (TimeScaleWindows(batch.valid.to(torch::kFloat32).unsqueeze(2), s).squeeze(2) >
                 1.0f - 1e-4f)
                    .to(torch::kUInt8);
  }
  ImuAugmentConfig input_only = a;
  input_only.time_scale = 0;
  r.X = AugmentImuWindows(r.X, input_only);
  return r;
}

torch::Tensor RegressLoss(models::ResNetGru& model, const torch::Tensor& pred_norm,
                          const torch::Tensor& Y, const torch::Tensor& valid,
                          const RegressTrainOptions& o) {
  const torch::Tensor y_norm = model->NormalizeOutput(Y);
  const torch::Tensor se = (pred_norm - y_norm).pow(2).mean(-1);  // (B, W), per-channel normalized
  const torch::Tensor omega = Y.slice(-1, 3, 6).norm(2, -1);       // true foot |omega| [rad/s]
  torch::Tensor w = 1.0 + o.stance_weight * (omega < o.stance_gyro_rad_s).to(torch::kFloat32);
  if (valid.defined()) w = w * valid.to(torch::kFloat32);
  torch::Tensor loss = (w * se).sum() / w.sum().clamp_min(1e-6);
  if (o.integral_weight > 0) {  // drift term (header): running sum of the normalized error
    torch::Tensor e = pred_norm - y_norm;                            // (B, W, 6)
    if (valid.defined()) e = e * valid.to(torch::kFloat32).unsqueeze(-1);
    const double window = static_cast<double>(e.size(1));
    loss = loss + o.integral_weight * e.cumsum(1).pow(2).mean() / window;
  }
  return loss;
}

double EvaluateRegressLoss(models::ResNetGru& model, const RegressWindows& data,
                           const RegressTrainOptions& o) {
  torch::NoGradGuard ng;
  model->eval();
  double sum = 0, weight = 0;
  const int64_t n = data.size(), b = 256;
  for (int64_t s = 0; s < n; s += b) {
    const int64_t e = std::min(n, s + b);
    torch::Tensor X = data.X.slice(0, s, e), Y = data.Y.slice(0, s, e);
    torch::Tensor v = data.valid.defined() ? data.valid.slice(0, s, e) : torch::Tensor();
    const double l = RegressLoss(model, model->ForwardNormalized(model->NormalizeInput(X)), Y, v, o)
                         .item<double>();
    sum += l * double(e - s);
    weight += double(e - s);
  }
  return weight > 0 ? sum / weight : 0.0;
}

torch::Tensor PredictRegressor(models::ResNetGru& model, const torch::Tensor& X, int batch) {
  torch::NoGradGuard ng;
  model->eval();
  std::vector<torch::Tensor> out;
  for (int64_t s = 0; s < X.size(0); s += batch)
    out.push_back(model->forward(X.slice(0, s, std::min<int64_t>(X.size(0), s + batch))));
  return out.empty() ? torch::empty({0, X.size(1), 6}) : torch::cat(out, 0);
}

namespace {

using Clock = std::chrono::steady_clock;

struct Progress {
  Progress(std::string label, int64_t total) : label_(std::move(label)), total_(total) {
    tty_ = isatty(fileno(stderr)) != 0;
  }
  void Step(int epoch, int epochs, int64_t done, double loss) {
    if (!tty_) return;
    const double now = Seconds();
    if (now - last_ < 0.3 && done < total_) return;
    last_ = now;
    const double frac = total_ > 0 ? double(done) / double(total_) : 1.0;
    const double eta = frac > 0 ? (now - start_) * (1 - frac) / frac : 0;
    const int width = 24, fill = static_cast<int>(frac * width);
    std::fprintf(stderr, "\r%s epoch %d/%d [%s%s] %3.0f%% loss %.4f ETA(epoch) %4.0fs ",
                 label_.c_str(), epoch, epochs, std::string(fill, '#').c_str(),
                 std::string(width - fill, '.').c_str(), 100 * frac, loss, eta);
    std::fflush(stderr);
  }
  void Restart() { start_ = Seconds(); }
  void End() {
    if (tty_) std::fprintf(stderr, "\n");
  }
  double Seconds() const {
    return std::chrono::duration<double>(Clock::now() - t0_).count();
  }
  std::string label_;
  int64_t total_;
  bool tty_ = false;
  Clock::time_point t0_ = Clock::now();
  double start_ = 0, last_ = -1;
};

std::vector<torch::Tensor> CopyState(models::ResNetGru& model) {
  std::vector<torch::Tensor> s;
  for (const auto& p : model->parameters()) s.push_back(p.detach().clone());
  for (const auto& b : model->buffers()) s.push_back(b.detach().clone());
  return s;
}

void LoadState(models::ResNetGru& model, const std::vector<torch::Tensor>& s) {
  torch::NoGradGuard ng;
  size_t i = 0;
  for (auto& p : model->parameters()) p.copy_(s.at(i++));
  for (auto& b : model->buffers()) b.copy_(s.at(i++));
}

struct RunState {
  int next_epoch = 0;
  int best_epoch = -1;
  int since_best = 0;
  double best_val = std::numeric_limits<double>::infinity();
  double elapsed = 0;
  std::vector<torch::Tensor> best;
};

void SaveCheckpoint(const std::string& path, models::ResNetGru& model, torch::optim::AdamW& opt,
                    const RunState& st) {
  torch::serialize::OutputArchive ar, m, o, b;
  model->save(m);
  opt.save(o);
  for (size_t i = 0; i < st.best.size(); ++i) b.write("t" + std::to_string(i), st.best[i], true);
  ar.write("model", m);
  ar.write("optimizer", o);
  ar.write("best", b);
  ar.write("n_best", torch::tensor(static_cast<int64_t>(st.best.size())), true);
  ar.write("ints", torch::tensor({int64_t(st.next_epoch), int64_t(st.best_epoch), int64_t(st.since_best)}),
           true);
  ar.write("doubles", torch::tensor({st.best_val, st.elapsed}, torch::kFloat64), true);
  ar.write("rng", at::detail::getDefaultCPUGenerator().get_state(), true);
  AtomicOutput out(path);
  ar.save_to(out.temp_path());
  out.Commit();
}

bool LoadCheckpoint(const std::string& path, models::ResNetGru& model, torch::optim::AdamW& opt,
                    RunState& st) {
  if (!std::ifstream(path).good()) return false;
  torch::serialize::InputArchive ar, m, o, b;
  try {
    ar.load_from(path);
    ar.read("model", m);
    ar.read("optimizer", o);
    ar.read("best", b);
    model->load(m);
    opt.load(o);
    torch::Tensor n, ints, dbl, rng;
    ar.read("n_best", n, true);
    ar.read("ints", ints, true);
    ar.read("doubles", dbl, true);
    ar.read("rng", rng, true);
    st.best.clear();
    for (int64_t i = 0; i < n.item<int64_t>(); ++i) {
      torch::Tensor t;
      b.read("t" + std::to_string(i), t, true);
      st.best.push_back(t);
    }
    st.next_epoch = static_cast<int>(ints[0].item<int64_t>());
    st.best_epoch = static_cast<int>(ints[1].item<int64_t>());
    st.since_best = static_cast<int>(ints[2].item<int64_t>());
    st.best_val = dbl[0].item<double>();
    st.elapsed = dbl[1].item<double>();
    at::Generator gen = at::detail::getDefaultCPUGenerator();
    gen.set_state(rng);
  } catch (const c10::Error& e) {
    throw InputError(path, "checkpoint", std::string("cannot be read: ") + e.what_without_backtrace());
  }
  return true;
}

}  // namespace

RegressTrainResult TrainRegressor(models::ResNetGru& model, const RegressWindows& train,
                                  const RegressWindows& val, const RegressTrainOptions& o,
                                  const std::string& checkpoint_path, bool resume,
                                  const std::string& label) {
  const std::string problem = o.Validate();
  if (!problem.empty()) throw InputError("train options", "train", problem);
  VINS_CHECK(train.size() > 0, "no training windows");
  torch::set_num_threads(o.threads);
  torch::optim::AdamW opt(model->parameters(),
                          torch::optim::AdamWOptions(o.lr).weight_decay(o.weight_decay));
  RunState st;
  RegressTrainResult result;
  if (resume && !checkpoint_path.empty() && LoadCheckpoint(checkpoint_path, model, opt, st)) {
    result.resumed = true;
    log::Info(label + ": resumed from " + checkpoint_path + " at epoch " +
              std::to_string(st.next_epoch));
  }
  const int64_t n = train.size();
  Progress progress(label, n);
  int64_t windows_seen = 0;
  const double t_start = progress.Seconds() - st.elapsed;
  const int first_epoch = st.next_epoch;
  for (int epoch = st.next_epoch; epoch < o.epochs; ++epoch) {
    if (st.since_best >= o.patience) {
      result.stopped_early = true;
      break;
    }
    if (o.max_train_seconds > 0 && progress.Seconds() - t_start > o.max_train_seconds) {
      result.hit_time_cap = true;
      break;
    }
    // Cosine decay (Loshchilov & Hutter 2017) from lr to 1% of it.
    const double lr = o.lr * (0.01 + 0.99 * 0.5 * (1 + std::cos(M_PI * epoch / o.epochs)));
    for (auto& g : opt.param_groups()) static_cast<torch::optim::AdamWOptions&>(g.options()).lr(lr);
    // Shuffle from (seed, epoch) alone, so a resumed run sees the same order.
    std::vector<int64_t> order(static_cast<size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    std::mt19937_64 rng(o.seed * 1000003ULL + static_cast<uint64_t>(epoch));
    std::shuffle(order.begin(), order.end(), rng);
    const torch::Tensor perm = torch::tensor(order, torch::kInt64);
    model->train();
    progress.Restart();
    double loss_sum = 0;
    int64_t batches = 0;
    for (int64_t s = 0; s < n; s += o.batch_size) {
      const int64_t e = std::min(n, s + o.batch_size);
      if (e - s < 2) continue;  // batch norm needs two windows
      const RegressWindows b = AugmentRegressBatch(train.Index(perm.slice(0, s, e)), o.augment);
      opt.zero_grad();
      torch::Tensor loss = RegressLoss(model, model->ForwardNormalized(model->NormalizeInput(b.X)),
                                       b.Y, b.valid, o);
      loss.backward();
      torch::nn::utils::clip_grad_norm_(model->parameters(), 5.0);
      opt.step();
      loss_sum += loss.item<double>();
      ++batches;
      windows_seen += e - s;
      progress.Step(epoch + 1, o.epochs, e, loss_sum / double(batches));
      if (o.max_train_seconds > 0 && progress.Seconds() - t_start > o.max_train_seconds) {
        result.hit_time_cap = true;  // partial epoch: validated and checkpointed below
        break;
      }
    }
    progress.End();
    const double val_loss = val.size() > 0 ? EvaluateRegressLoss(model, val, o) : loss_sum / batches;
    if (val_loss < st.best_val) {
      st.best_val = val_loss;
      st.best_epoch = epoch;
      st.since_best = 0;
      st.best = CopyState(model);
    } else {
      ++st.since_best;
    }
    st.next_epoch = epoch + 1;
    st.elapsed = progress.Seconds() - t_start;
    std::ostringstream msg;
    msg << label << ": epoch " << epoch + 1 << "/" << o.epochs << " lr " << lr << " train "
        << loss_sum / std::max<int64_t>(1, batches) << " val " << val_loss << " best "
        << st.best_val << " (epoch " << st.best_epoch + 1 << ") " << st.elapsed << " s";
    log::Info(msg.str());
    if (!checkpoint_path.empty()) SaveCheckpoint(checkpoint_path, model, opt, st);
    result.epochs_run = epoch + 1;
    if (result.hit_time_cap) break;
    if (o.stop_after_epochs > 0 && epoch + 1 - first_epoch >= o.stop_after_epochs) break;
  }
  if (st.since_best >= o.patience && st.next_epoch < o.epochs) result.stopped_early = true;
  if (!st.best.empty()) LoadState(model, st.best);
  model->eval();
  result.epochs_run = st.next_epoch;
  result.best_epoch = st.best_epoch + 1;
  result.best_val_loss = st.best_val;
  result.train_seconds = progress.Seconds() - t_start;
  const double this_run = progress.Seconds();
  result.train_windows_per_second = this_run > 0 ? double(windows_seen) / this_run : 0;
  return result;
}

}  // namespace vins::train
