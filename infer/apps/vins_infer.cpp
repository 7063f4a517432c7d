// vins_infer: runs the exported models on a recording's torso IMU stream.
//   --out gaits.csv: the gait timeline, one row per classified window (t on the torso clock at
//   the window's end), header t,gait,p_walk,p_run,p_uphill,p_downhill; `gait` is the filtered
//   (majority + hysteresis) gait, the probabilities are the window's own.
//   --virtual-imu foot.csv: the virtual foot IMU synthesized from the torso stream with the
//   per-gait regressors of DIR/models.yaml, following that gait timeline (VirtualImu), header
//   t,acc_x,acc_y,acc_z,gyro_x,gyro_y,gyro_z (torso clock; m/s^2, rad/s).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "vins/common/atomic_file.hpp"
#include "vins/common/cli.hpp"
#include "vins/common/cli_parse.hpp"
#include "vins/common/errors.hpp"
#include "vins/common/log.hpp"
#include "vins/data/recording_io.hpp"
#include "vins/infer/gait_classifier.hpp"
#include "vins/infer/virtual_imu.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Run the exported models on a recording: gait timeline from the torso IMU."};
  std::string models_dir, recording_path, out_path, virtual_imu_path;
  vins::infer::StreamOptions stream;
  app.add_option("--models", models_dir, "folder with gait_classifier.pt (vins_train_classifier --out)")->required();
  app.add_option("--recording", recording_path, "recording .h5 (README \"Recording file\")")->required();
  app.add_option("--out", out_path, "gait timeline CSV")->required();
  app.add_option("--stride", stream.stride, "[samples] step between classified windows");
  app.add_option("--majority", stream.filter.majority_window, "[windows] majority-vote length");
  app.add_option("--hold", stream.filter.hold, "[windows] a new gait must persist this long");
  app.add_option("--switch-probability", stream.filter.switch_probability,
                 "mean probability a new gait needs to take over");
  app.add_option("--virtual-imu", virtual_imu_path,
                 "also write the virtual foot IMU CSV (needs DIR/models.yaml, vins_train_regressor)");
  VINS_PARSE_CLI(app, argc, argv);
  return vins::RunMain("vins_infer", [&] {
    const std::string problem = stream.filter.Validate();
    if (!problem.empty()) throw vins::InputError("command line", "filter", problem);
    vins::RecordingReadOptions read;
    read.require_foot = false;  // deployment: the torso IMU alone
    const vins::Recording rec = vins::ReadRecordingH5(recording_path, read);
    vins::infer::GaitClassifierInput input;
    input.rate_hz = rec.torso.nominal_rate_hz;
    const std::string model_path = (std::filesystem::path(models_dir) / "gait_classifier.pt").string();
    vins::infer::GaitClassifier clf(model_path, input);
    // Validate the virtual-IMU manifest before any output is written.
    std::optional<vins::infer::VirtualImu> vimu;
    if (!virtual_imu_path.empty()) vimu.emplace(models_dir);
    const auto timeline = clf.ClassifyStream(rec.torso, stream);
    vins::WriteTextFileAtomic(out_path, vins::infer::GaitTimelineCsv(clf.classes(), timeline));
    vins::log::Info("classified " + std::to_string(timeline.size()) + " windows of " + recording_path +
                    " -> " + out_path);
    if (vimu) {
      std::vector<vins::infer::GaitSpan> spans;
      for (const auto& e : timeline)
        if (spans.empty() || spans.back().gait != e.filtered) spans.push_back({e.t, e.filtered});
      const vins::ImuStream foot = vimu->Synthesize(rec.torso, spans);
      std::string csv = "t,acc_x,acc_y,acc_z,gyro_x,gyro_y,gyro_z\n";
      char buf[200];
      for (Eigen::Index i = 0; i < foot.size(); ++i) {
        std::snprintf(buf, sizeof(buf), "%.6f,%.6f,%.6f,%.6f,%.7f,%.7f,%.7f\n", foot.t[i], foot.acc(i, 0),
                      foot.acc(i, 1), foot.acc(i, 2), foot.gyro(i, 0), foot.gyro(i, 1), foot.gyro(i, 2));
        csv += buf;
      }
      vins::WriteTextFileAtomic(virtual_imu_path, csv);
      vins::log::Info("virtual foot IMU: " + std::to_string(foot.size()) + " samples, latency <= " +
                      std::to_string(vimu->max_latency_s()) + " s -> " + virtual_imu_path);
    }
    return 0;
  });
}
