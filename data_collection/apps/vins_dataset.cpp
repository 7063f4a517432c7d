// vins_dataset: recordings (HDF5, README "Recording file") -> labeled gait dataset
// (README "Gait dataset file"), plus optional build metrics JSON.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <sstream>

#include "vins/common/atomic_file.hpp"
#include "vins/common/cli.hpp"
#include "vins/common/cli_parse.hpp"
#include "vins/common/errors.hpp"
#include "vins/common/log.hpp"
#include "vins/data/dataset_io.hpp"
#include "vins/data/recording_io.hpp"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  return vins::RunMain("vins_dataset", [&]() -> int {
    CLI::App app{"Build a labeled gait dataset (HDF5) from recordings: clock sync, resampling, "
                 "gait labels, windows, split by recording, normalization."};
    std::string config_path, rec_dir, out_path, metrics_path;
    app.add_option("--config", config_path, "dataset config YAML (configs/dataset.yaml)")->required();
    app.add_option("--recordings", rec_dir, "folder of recording .h5 files (label files "
                   "<name>.labels.csv beside them are used per the config's 'labels')")->required();
    app.add_option("--out", out_path, "output dataset .h5")->required();
    app.add_option("--metrics", metrics_path, "optional metrics JSON (sync estimates, windows)");
    std::string sync_model;
    app.add_option("--sync-model", sync_model, "YAML of per-gait sync maps that replace the config's "
                   "(vins_sync_calibrate's output; one per robot, configs/sync/)");
    VINS_PARSE_CLI(app, argc, argv);

    const auto t_start = std::chrono::steady_clock::now();
    std::string config_text;
    vins::DatasetConfig cfg = vins::LoadDatasetConfig(config_path, &config_text);
    if (!sync_model.empty())
      config_text += "\n# --sync-model " + sync_model + ":\n" + vins::ApplySyncModel(sync_model, cfg.sync);
    if (!fs::is_directory(rec_dir))
      throw vins::InputError(rec_dir, "--recordings", "not a directory");
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(rec_dir))
      if (e.is_regular_file() && e.path().extension() == ".h5") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    if (files.empty())
      throw vins::InputError(rec_dir, "--recordings", "no .h5 recordings in this folder");

    vins::DatasetBuilder builder(cfg);
    for (const std::string& file : files) {
      const vins::Recording rec = vins::ReadRecordingH5(file, cfg.read);
      const std::string label_file = (fs::path(file).parent_path() /
                                      (fs::path(file).stem().string() + ".labels.csv")).string();
      std::vector<vins::GaitSegment> segs;
      const bool use_file =
          cfg.labels == "file" || (cfg.labels == "auto" && fs::exists(label_file));
      if (use_file) segs = vins::ReadLabelFileCsv(label_file);
      else if (rec.gait_events.empty())
        throw vins::InputError(file, "/gait_events",
                               "no gait events and no label file " + label_file);
      const auto& s = builder.Add(rec, use_file ? &segs : nullptr, file,
                                  use_file ? label_file : "events");
      std::ostringstream m;
      m.precision(6);
      m << rec.name << ": offset " << s.sync.map.offset_s * 1e3 << " ms, drift "
        << s.sync.map.drift_ppm << " ppm (" << s.sync.segments_used << "/" << s.sync.segments_total
        << " segments)";
      if (s.has_truth)
        m << ", error " << (s.sync.map.offset_s - s.truth.offset_s) * 1e3 << " ms, "
          << s.sync.map.drift_ppm - s.truth.drift_ppm << " ppm";
      vins::log::Info(m.str());
    }
    const vins::GaitDataset ds = builder.Finish(config_text);
    if (!metrics_path.empty()) {
      // Dataset first, then metrics; if the metrics write fails the dataset is removed again.
      vins::WriteGaitDatasetH5(ds, out_path);
      try {
        vins::WriteTextFileAtomic(metrics_path, vins::DatasetMetricsJson(ds));
      } catch (...) {
        std::error_code ec;
        fs::remove(out_path, ec);
        throw;
      }
    } else {
      vins::WriteGaitDatasetH5(ds, out_path);
    }
    std::array<long long, 3> per_split{};
    for (std::size_t i = 0; i < ds.classifier.size(); ++i) ++per_split[static_cast<std::size_t>(ds.classifier.split[i])];
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    std::ostringstream m;
    m << "wrote " << out_path << ": " << ds.recordings.size() << " recordings, "
      << ds.classifier.size() << " classifier windows (train " << per_split[0] << ", val "
      << per_split[1] << ", test " << per_split[2] << ") in " << secs << " s";
    vins::log::Info(m.str());
    return 0;
  });
}
