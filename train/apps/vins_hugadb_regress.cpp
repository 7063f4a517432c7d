// vins_hugadb_regress: the virtual-IMU regressor on real data. HuGaDB walking recordings,
// thigh IMU -> foot IMU, split by file ("-Test" files held out), saturated samples masked out
// of loss and metrics; the same ResNet-GRU, the same metrics and baselines as
// vins_train_regressor (M.json: per_gait.walk.<model|ridge|mean>.<acc|gyro>.{rmse,m,s,nrmse,
// nrmse_pooled,rmse_axes} on the test files, and the same under validation.walk for model
// selection). With hugadb.left_mirror the left leg is trained in the right leg's frame and
// evaluated back in its own.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include <chrono>
#include <cmath>
#include <filesystem>

#include "vins/common/atomic_file.hpp"
#include "vins/common/cli.hpp"
#include "vins/common/cli_parse.hpp"
#include "vins/common/errors.hpp"
#include "vins/common/log.hpp"
#include "vins/models/resnet_gru_export.hpp"
#include "vins/train/regress_config.hpp"
#include "vins/train/regress_eval.hpp"
#include "vins/train/regress_hugadb.hpp"

namespace vt = vins::train;

int main(int argc, char** argv) {
  return vins::RunMain("vins_hugadb_regress", [&] {
    CLI::App app{"Train the ResNet-GRU thigh->foot on HuGaDB walking files; metrics vs ridge/mean"};
    std::string config = "configs/hugadb.yaml", data, out, metrics;
    bool resume = false;
    int threads = 0;
    app.add_option("--config", config, "YAML config (model, train, ridge, hugadb)");
    app.add_option("--data", data, "folder with HuGaDB_v1_walking_*.csv")->required();
    app.add_option("--out", out, "output folder (export, checkpoint)")->required();
    app.add_option("--metrics", metrics, "metrics JSON (default OUT/metrics_hugadb.json)");
    app.add_option("--threads", threads, "intra-op threads (overrides the config)");
    app.add_flag("--resume", resume, "continue from OUT/checkpoint_hugadb.pt");
    VINS_PARSE_CLI(app, argc, argv);
    if (metrics.empty()) metrics = out + "/metrics_hugadb.json";

    vt::HugadbConfig hcfg;
    vt::RegressConfig cfg = vt::LoadRegressConfig(config, &hcfg);
    if (threads > 0) cfg.train.threads = threads;
    vins::EnsureDirectory(out);
    const vt::HugadbSplits s = vt::LoadHugadb(data, hcfg);
    const vt::WindowNormalization norm = vt::ComputeWindowNormalization(s.train);

    torch::manual_seed(static_cast<uint64_t>(cfg.train.seed));
    vins::models::ResNetGru model(cfg.model);
    model->SetNormalization(norm.in_mean, norm.in_std, norm.out_mean, norm.out_std);
    vins::log::Info("ResNet-GRU: " + std::to_string(model->NumParameters()) + " parameters");
    const vt::RegressTrainResult tr = vt::TrainRegressor(
        model, s.train, s.val, cfg.train, out + "/checkpoint_hugadb.pt", resume, "hugadb");

    const auto t0 = std::chrono::steady_clock::now();
    const torch::Tensor p_model = vt::PredictRegressor(model, s.test.X);
    const double infer_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const torch::Tensor p_model_val = vt::PredictRegressor(model, s.val.X);
    // One ridge fit (lambda per channel on the validation windows) predicts validation and test.
    vt::RidgeFitResult ridge_fit;
    const int64_t n_val = s.val.size();
    const torch::Tensor p_ridge_all = vt::RidgeBaselinePredict(
        s.train, s.val, n_val > 0 ? torch::cat({s.val.X, s.test.X}, 0) : s.test.X, cfg, &ridge_fit);
    const torch::Tensor p_ridge_val = p_ridge_all.slice(0, 0, n_val);
    const torch::Tensor p_ridge = p_ridge_all.slice(0, n_val);

    // Metrics in each sensor's own frame (the left leg's mirror undone on truth and prediction).
    auto evaluate = [&](const torch::Tensor& pred, const vt::RegressWindows& w,
                        const torch::Tensor& left) {
      vt::RegressWindows own = w;
      own.Y = vt::HugadbSensorFrame(w.Y, left, hcfg);
      nlohmann::json r = vt::ToJson(vt::EvaluatePrediction(vt::HugadbSensorFrame(pred, left, hcfg), own));
      // Also RMSE over the three axes / RMS of the three axes' standard deviations (one ratio per
      // sensor instead of the mean of per-axis ratios): both NRMSE conventions appear in use.
      const torch::Tensor y = own.Y.reshape({-1, 6}).to(torch::kFloat64);
      const torch::Tensor v = own.valid.defined() ? own.valid.reshape({-1}).to(torch::kBool)
                                                  : torch::ones({y.size(0)}, torch::kBool);
      const torch::Tensor var = y.index({v}).var(0, /*unbiased=*/false);
      const double to_unit[2] = {1.0, 180.0 / M_PI};
      const char* sensor[2] = {"acc", "gyro"};
      for (int k = 0; k < 2; ++k) {
        const double sd = to_unit[k] * std::sqrt(var.slice(0, 3 * k, 3 * k + 3).mean().item<double>());
        r[sensor[k]]["nrmse_pooled"] = r[sensor[k]]["rmse"].get<double>() / std::max(1e-12, sd);
      }
      return r;
    };
    const torch::Tensor p_mean = vt::MeanBaselinePredict(norm, s.test.size(), s.test.window());
    nlohmann::json walk, walk_val;
    walk["model"] = evaluate(p_model, s.test, s.test_left);
    walk["ridge"] = evaluate(p_ridge, s.test, s.test_left);
    walk["ridge"]["lambda"] = ridge_fit.lambda;
    walk["ridge"]["lambdas_per_channel"] = ridge_fit.lambdas_per_channel;
    walk["mean"] = evaluate(p_mean, s.test, s.test_left);
    if (n_val > 0) {
      walk_val["model"] = evaluate(p_model_val, s.val, s.val_left);
      walk_val["ridge"] = evaluate(p_ridge_val, s.val, s.val_left);
      walk_val["mean"] = evaluate(vt::MeanBaselinePredict(norm, n_val, s.val.window()), s.val, s.val_left);
    }
    nlohmann::json j;
    j["dataset"] = {{"folder", data},
                    {"input", hcfg.input},
                    {"output", hcfg.output},
                    {"sides", hcfg.sides},
                    {"window", hcfg.window},
                    {"stride", hcfg.stride},
                    {"train_stride", hcfg.TrainStride()},
                    {"left_mirror", hcfg.left_mirror},
                    {"rate_hz", hcfg.rate_hz},
                    {"train_files", s.train_files},
                    {"val_files", s.val_files},
                    {"test_files", s.test_files},
                    {"n_train", s.train.size()},
                    {"n_val", s.val.size()},
                    {"n_test", s.test.size()},
                    {"mask", "samples with either sensor saturated excluded"},
                    {"frames", "metrics in each sensor's own frame"}};
    const vt::ImuAugmentConfig& aug = cfg.train.augment;
    j["augment"] = {{"probability", aug.probability}, {"noise_acc", aug.noise_acc},
                    {"noise_gyro", aug.noise_gyro},   {"bias_acc", aug.bias_acc},
                    {"bias_gyro", aug.bias_gyro},     {"rotation_deg", aug.rotation_deg},
                    {"time_scale", aug.time_scale}};
    j["units"] = {{"acc", "m/s^2"}, {"gyro", "deg/s"}};
    j["params"] = model->NumParameters();
    j["train"] = {{"epochs_run", tr.epochs_run},       {"best_epoch", tr.best_epoch},
                  {"best_val_loss", tr.best_val_loss}, {"train_seconds", tr.train_seconds},
                  {"windows_per_second", tr.train_windows_per_second},
                  {"stopped_early", tr.stopped_early}, {"hit_time_cap", tr.hit_time_cap},
                  {"resumed", tr.resumed}};
    j["inference_ms_per_window"] = 1e3 * infer_s / std::max<int64_t>(1, s.test.size());
    j["per_gait"]["walk"] = walk;
    j["validation"]["walk"] = walk_val;  // model selection reads these (test files untouched)

    vins::models::VirtualImuExportMeta meta;
    meta.gait = "walk";
    meta.window = hcfg.window;
    meta.rate_hz = hcfg.rate_hz;
    meta.dataset.file = data;
    meta.dataset.format = "hugadb_walking_csv";
    meta.dataset.window = hcfg.window;
    meta.dataset.stride = hcfg.stride;
    meta.dataset.rate_hz = hcfg.rate_hz;
    meta.extra["mapping"] = hcfg.input + "->" + hcfg.output;
    vins::models::ExportResNetGru(model, meta, out + "/virtual_imu_hugadb.pt");
    vins::WriteTextFileAtomic(metrics, j.dump(2) + "\n");
    auto line = [&](const nlohmann::json& split, const char* name, const char* m) {
      const auto& a = split[m]["acc"];
      const auto& g = split[m]["gyro"];
      return std::string(name) + " " + m + ": acc rmse " + std::to_string(a["rmse"].get<double>()) +
             " nrmse " + std::to_string(a["nrmse"].get<double>()) + " | gyro rmse " +
             std::to_string(g["rmse"].get<double>()) + " deg/s nrmse " +
             std::to_string(g["nrmse"].get<double>());
    };
    for (const char* m : {"model", "ridge", "mean"}) {
      if (n_val > 0) vins::log::Info(line(walk_val, "val", m));
      vins::log::Info(line(walk, "test", m));
    }
    return 0;
  });
}
