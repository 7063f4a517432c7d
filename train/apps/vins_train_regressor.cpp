// vins_train_regressor: per-gait ResNet-GRU virtual foot IMU regressors (seed 000 §3.2.1).
//   vins_train_regressor --config configs/virtual_imu.yaml --dataset DATASET.h5
//       --gait walk|run|uphill|downhill|all --out DIR [--pooled] [--resume] [--device cpu]
//       [--metrics M.json]
// Writes DIR/virtual_imu_<gait>.pt (TorchScript, normalization and metadata inside),
// DIR/virtual_imu_pooled.pt with --pooled (or train.init_from_pooled: per-gait models are then
// fine-tuned from the pooled one), the manifest DIR/models.yaml, and M.json:
//   per_gait.<gait>.<model|pooled|ridge|mean>.<acc|gyro>.{rmse, m, s, nrmse, rmse_axes}
//   (acc m/s^2, gyro deg/s) and per_gait.<gait>.stance (zero-velocity detector F1).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include <filesystem>

#include "vins/common/atomic_file.hpp"
#include "vins/common/cli.hpp"
#include "vins/common/cli_parse.hpp"
#include "vins/common/errors.hpp"
#include "vins/common/log.hpp"
#include "vins/data/dataset_io.hpp"
#include "vins/data/gait.hpp"
#include "vins/models/resnet_gru_export.hpp"
#include "vins/train/regress_config.hpp"
#include "vins/train/regress_dataset.hpp"
#include "vins/train/regress_eval.hpp"
#include "vins/train/regress_manifest.hpp"
#include "vins/train/regress_stance.hpp"

namespace fs = std::filesystem;
namespace vt = vins::train;

namespace {

vins::models::VirtualImuExportMeta MakeMeta(const vins::GaitDataset& ds, const std::string& gait,
                                            const std::string& dataset_path,
                                            const std::string& config_path) {
  vins::models::VirtualImuExportMeta meta;
  meta.gait = gait;
  meta.window = ds.window;
  meta.rate_hz = ds.rate_hz;
  meta.dataset.file = dataset_path;
  meta.dataset.window = ds.window;
  meta.dataset.stride = ds.stride;
  meta.dataset.rate_hz = ds.rate_hz;
  for (const auto& r : ds.recordings) {
    meta.dataset.recordings.push_back(r.name);
    meta.dataset.splits.push_back(static_cast<int>(r.split));
  }
  meta.extra["config"] = config_path;
  return meta;
}

nlohmann::json StanceJson(const vt::StanceDetectorParams& p, const vt::StanceScore& s) {
  return {{"f1", s.f1},
          {"precision", s.precision},
          {"recall", s.recall},
          {"threshold_rad_s", p.threshold_rad_s},
          {"window", p.window}};
}

/// Stance detector on `imu_test` with the threshold tuned on `imu_val` (same source).
nlohmann::json StanceCheck(const torch::Tensor& imu_val, const vt::RegressWindows& val,
                           const torch::Tensor& imu_test, const vt::RegressWindows& test,
                           int window) {
  const torch::Tensor cv = val.contact.contiguous(), ct = test.contact.contiguous();
  const torch::Tensor iv = imu_val.contiguous(), it = imu_test.contiguous();
  const vt::StanceDetectorParams p =
      val.size() > 0 ? vt::TuneStanceThreshold(iv.data_ptr<float>(), cv.data_ptr<uint8_t>(),
                                               val.size(), val.window(), window, 0.05, 10.0, 80)
                     : vt::StanceDetectorParams{window, 0.5};
  return StanceJson(p, vt::ScoreStance(it.data_ptr<float>(), ct.data_ptr<uint8_t>(), test.size(),
                                       test.window(), p));
}

/// Copies the parameters and buffers of `from` into `to` (same options, so same names).
void CopyWeights(const vins::models::ResNetGru& from, vins::models::ResNetGru& to) {
  torch::NoGradGuard no_grad;
  const auto src_p = from->named_parameters(), src_b = from->named_buffers();
  for (auto& p : to->named_parameters()) p.value().copy_(src_p[p.key()]);
  for (auto& b : to->named_buffers()) b.value().copy_(src_b[b.key()]);
}

}  // namespace

int main(int argc, char** argv) {
  return vins::RunMain("vins_train_regressor", [&] {
    CLI::App app{"Train per-gait ResNet-GRU virtual foot IMU regressors; export, manifest, metrics"};
    std::string config = "configs/virtual_imu.yaml", dataset, gait_arg = "all", out, metrics;
    std::string device = "cpu";
    bool pooled = false, resume = false;
    int threads = 0;
    app.add_option("--config", config, "YAML config (model, train, ridge, stance_detector)");
    app.add_option("--dataset", dataset, "gait dataset HDF5 (vins_dataset)")->required();
    app.add_option("--gait", gait_arg, "walk|run|uphill|downhill|all");
    app.add_option("--out", out, "output folder")->required();
    app.add_flag("--pooled", pooled, "also train one model on all gaits (the comparison)");
    app.add_flag("--resume", resume, "continue from DIR/checkpoint_<gait>.pt");
    app.add_option("--device", device, "cpu (this libtorch build has no CUDA)");
    app.add_option("--threads", threads, "intra-op threads (overrides the config)");
    app.add_option("--metrics", metrics, "metrics JSON (default DIR/metrics_regressor.json)");
    VINS_PARSE_CLI(app, argc, argv);

    if (device != "cpu" && !(device.rfind("cuda", 0) == 0 && torch::cuda::is_available()))
      throw vins::InputError("--device", "device", "'" + device + "' is not available (cpu only)");
    if (device != "cpu") throw vins::InputError("--device", "device", "only cpu is supported");
    std::vector<int> gaits;
    if (gait_arg == "all") {
      for (int g = 0; g < vins::kNumGaits; ++g) gaits.push_back(g);
    } else {
      gaits.push_back(static_cast<int>(vins::ParseGait(gait_arg, "--gait")));
    }
    vt::RegressConfig cfg = vt::LoadRegressConfig(config);
    if (threads > 0) cfg.train.threads = threads;
    if (metrics.empty()) metrics = out + "/metrics_regressor.json";
    const vins::GaitDataset ds = vins::ReadGaitDatasetH5(dataset);
    if (!cfg.model.AcceptsWindow(ds.window))
      throw vins::InputError(config, "model.downsample",
                             "dataset window " + std::to_string(ds.window) +
                                 " is not a multiple of " + std::to_string(cfg.model.downsample));
    vins::EnsureDirectory(out);
    const std::vector<double> in_mean(ds.torso_mean.data(), ds.torso_mean.data() + 6),
        in_std(ds.torso_std.data(), ds.torso_std.data() + 6),
        out_mean(ds.foot_mean.data(), ds.foot_mean.data() + 6),
        out_std(ds.foot_std.data(), ds.foot_std.data() + 6);

    std::vector<vt::RegressSplits> splits(vins::kNumGaits);
    for (int g = 0; g < vins::kNumGaits; ++g) splits[static_cast<size_t>(g)] = vt::RegressorSplits(ds, g);
    for (int g : gaits) {
      const auto& s = splits[static_cast<size_t>(g)];
      if (s.train.size() < 2 || s.test.size() == 0)
        throw vins::InputError(dataset, "/regressor/" + vins::GaitNames()[static_cast<size_t>(g)],
                               "needs >= 2 training and >= 1 test windows, has " +
                                   std::to_string(s.train.size()) + " and " +
                                   std::to_string(s.test.size()));
    }
    auto subsample = [&](const vt::RegressWindows& w) {
      if (cfg.max_train_windows <= 0 || w.size() <= cfg.max_train_windows) return w;
      return w.Index(torch::linspace(0, double(w.size() - 1), cfg.max_train_windows).round().to(torch::kInt64));
    };
    // `init` (may be null): a trained model whose weights this one starts from (fine-tuning).
    auto train_model = [&](const vt::RegressWindows& tr, const vt::RegressWindows& va,
                           const std::string& name, nlohmann::json& info, bool per_gait,
                           const vins::models::ResNetGru& init) {
      torch::manual_seed(cfg.train.seed);
      vins::models::ResNetGru model(cfg.model);
      vt::RegressTrainOptions topt = cfg.train;
      // The pooled model sees the windows of all four gaits: the same compute as the four
      // per-gait models together (time cap x4), so the comparison is not one of budgets.
      if (!per_gait && topt.max_train_seconds > 0) topt.max_train_seconds *= vins::kNumGaits;
      model->SetNormalization(in_mean, in_std, out_mean, out_std);
      if (init) {
        CopyWeights(init, model);
        topt.lr *= cfg.finetune_lr_scale;
      }
      const vt::RegressWindows train_windows = per_gait ? subsample(tr) : tr;
      const vt::RegressTrainResult r = vt::TrainRegressor(
          model, train_windows, va, topt, out + "/checkpoint_" + name + ".pt", resume, name);
      vins::models::ExportResNetGru(model, MakeMeta(ds, name, dataset, config),
                                    out + "/virtual_imu_" + name + ".pt");
      info = {{"epochs_run", r.epochs_run},       {"best_epoch", r.best_epoch},
              {"best_val_loss", r.best_val_loss}, {"train_seconds", r.train_seconds},
              {"windows_per_second", r.train_windows_per_second},
              {"stopped_early", r.stopped_early}, {"hit_time_cap", r.hit_time_cap},
              {"resumed", r.resumed},             {"n_train", train_windows.size()}, {"n_val", va.size()},
              {"params", model->NumParameters()}, {"file", "virtual_imu_" + name + ".pt"},
              {"init", init ? "pooled" : "scratch"}, {"lr", topt.lr}};
      return model;
    };

    nlohmann::json j;
    j["dataset"] = {{"file", dataset}, {"window", ds.window}, {"rate_hz", ds.rate_hz}};
    j["units"] = {{"acc", "m/s^2"}, {"gyro", "deg/s"}};
    j["loss"] = {{"kind", "per-channel normalized MSE, stance-weighted"},
                 {"stance_weight", cfg.train.stance_weight},
                 {"stance_gyro_rad_s", cfg.train.stance_gyro_rad_s},
                 {"integral_weight", cfg.train.integral_weight}};
    vins::models::ResNetGru pooled_model{nullptr};
    if (pooled || cfg.init_from_pooled) {
      std::vector<vt::RegressWindows> tr, va;
      for (const auto& s : splits) {
        tr.push_back(subsample(s.train));  // the same windows the per-gait models see
        va.push_back(s.val);
      }
      pooled_model = train_model(vt::RegressWindows::Cat(tr), vt::RegressWindows::Cat(va), "pooled",
                                 j["training"]["pooled"], false, vins::models::ResNetGru{nullptr});
    }
    vt::ManifestSpec spec;
    spec.window = ds.window;
    spec.rate_hz = ds.rate_hz;
    spec.channels = vins::models::ImuChannelNames();
    for (int g : gaits) {
      const std::string name = vins::GaitNames()[static_cast<size_t>(g)];
      const vt::RegressSplits& s = splits[static_cast<size_t>(g)];
      vins::models::ResNetGru model = train_model(s.train, s.val, name, j["training"][name], true,
                                                  cfg.init_from_pooled ? pooled_model : vins::models::ResNetGru{nullptr});
      nlohmann::json& pg = j["per_gait"][name];
      const torch::Tensor p_model = vt::PredictRegressor(model, s.test.X);
      pg["model"] = vt::ToJson(vt::EvaluatePrediction(p_model, s.test));
      if (pooled_model)
        pg["pooled"] = vt::ToJson(vt::EvaluatePrediction(vt::PredictRegressor(pooled_model, s.test.X), s.test));
      vt::RidgeFitResult rf;
      const torch::Tensor p_ridge = vt::RidgeBaselinePredict(s.train, s.val, s.test.X, cfg, &rf);
      pg["ridge"] = vt::ToJson(vt::EvaluatePrediction(p_ridge, s.test));
      pg["ridge"]["lambda"] = rf.lambda;
      const vt::WindowNormalization gn = vt::ComputeWindowNormalization(s.train);
      pg["mean"] = vt::ToJson(
          vt::EvaluatePrediction(vt::MeanBaselinePredict(gn, s.test.size(), s.test.window()), s.test));
      pg["n_test"] = s.test.size();
      if (s.test.contact.defined() && s.val.contact.defined()) {
        const torch::Tensor v_model = vt::PredictRegressor(model, s.val.X);
        pg["stance"]["model"] = StanceCheck(v_model, s.val, p_model, s.test, cfg.stance_window);
        pg["stance"]["true_foot"] = StanceCheck(s.val.Y, s.val, s.test.Y, s.test, cfg.stance_window);
      }
      spec.models[name] = "virtual_imu_" + name + ".pt";
      vins::log::Info(name + ": model acc rmse " + std::to_string(pg["model"]["acc"]["rmse"].get<double>()) +
                      " gyro rmse " + std::to_string(pg["model"]["gyro"]["rmse"].get<double>()) +
                      " | ridge acc " + std::to_string(pg["ridge"]["acc"]["rmse"].get<double>()) +
                      " gyro " + std::to_string(pg["ridge"]["gyro"]["rmse"].get<double>()));
    }
    // The manifest lists every per-gait export in DIR (also from earlier runs) and the classifier.
    for (int g = 0; g < vins::kNumGaits; ++g) {
      const std::string f = "virtual_imu_" + vins::GaitNames()[static_cast<size_t>(g)] + ".pt";
      if (fs::exists(fs::path(out) / f)) spec.models[vins::GaitNames()[static_cast<size_t>(g)]] = f;
    }
    if (fs::exists(fs::path(out) / "virtual_imu_pooled.pt")) spec.pooled = "virtual_imu_pooled.pt";
    if (fs::exists(fs::path(out) / "gait_classifier.pt")) spec.classifier = "gait_classifier.pt";
    vt::WriteVirtualImuManifest(out, spec);
    vins::WriteTextFileAtomic(metrics, j.dump(2) + "\n");
    vins::log::Info("wrote " + out + "/models.yaml and " + metrics);
    return 0;
  });
}
