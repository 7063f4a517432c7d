// vins_sync_calibrate: per-gait latency of the clock-sync signature from recordings whose
// foot->torso map is known (simulated truth, or hardware-synced recordings). Writes the
// `gait_latency_s`, `gait_latency_per_hz_s`, `gait_latency_per_peak_s`, `gait_sign` and
// `gait_weight` entries for the `sync:` section of the dataset config (--constant: the first,
// the sign and the weight only). --evaluate runs the sync on recordings with truth instead and
// prints each one's offset/drift error (a check on held-out recordings).
#include <algorithm>
#include <filesystem>
#include <sstream>

#include "vins/common/atomic_file.hpp"
#include "vins/common/cli.hpp"
#include "vins/common/cli_parse.hpp"
#include "vins/common/errors.hpp"
#include "vins/common/log.hpp"
#include "vins/common/yaml_reader.hpp"
#include "vins/data/dataset_io.hpp"
#include "vins/data/gait_labels.hpp"
#include "vins/data/recording_io.hpp"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  return vins::RunMain("vins_sync_calibrate", [&]() -> int {
    CLI::App app{"Calibrate the per-gait latency of the signal-based clock sync on recordings with "
                 "a known foot->torso map (truth or hardware sync); prints YAML for the config."};
    std::string config, dir, out;
    double search_s = 0.05, min_ratio = 1.3, max_spread_s = 0.001;
    app.add_option("--config", config, "dataset config (its sync section)")->required();
    app.add_option("--recordings", dir, "folder of recordings with /truth or hardware_synced")->required();
    app.add_option("--out", out, "YAML snippet to write (stdout if absent)");
    app.add_option("--search", search_s, "[s] half range searched around the known map")
        ->check(CLI::Range(0.005, 0.1));
    app.add_option("--min-ratio", min_ratio, "peak/side-lobe ratio below which a gait gets weight 0");
    app.add_option("--max-spread", max_spread_s,
                   "[s] per-recording latency std above which a gait gets weight 0");
    std::string eval_csv, model;
    bool constant = false;
    app.add_flag("--constant", constant,
                 "calibrate one constant latency per gait (no stride-frequency/peak model)");
    app.add_option("--model", model,
                   "YAML of per-gait maps (gait_latency_s, gait_latency_per_hz_s, "
                   "gait_latency_per_peak_s, gait_sign, gait_weight; as this tool writes) that "
                   "replace the config's")->check(CLI::ExistingFile);
    bool evaluate = false;
    app.add_flag("--evaluate", evaluate,
                 "instead of calibrating: run the configured sync on every recording with truth "
                 "and print its offset/drift error (a check on held-out recordings)");
    app.add_option("--segments-csv", eval_csv,
                   "with --evaluate: per-segment lag errors (recording, t_foot, gait, error, peak, inlier, "
                   "stride_hz)");
    VINS_PARSE_CLI(app, argc, argv);
    vins::DatasetConfig cfg = vins::LoadDatasetConfig(config);
    if (!model.empty()) vins::ApplySyncModel(model, cfg.sync);
    if (!fs::is_directory(dir)) throw vins::InputError(dir, "--recordings", "not a directory");
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".h5") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    std::vector<vins::Recording> recs;
    for (const auto& f : files) {
      vins::Recording r = vins::ReadRecordingH5(f, cfg.read);
      if (r.truth || r.hardware_synced) recs.push_back(std::move(r));
    }
    if (recs.empty()) throw vins::InputError(dir, "--recordings", "no recording with truth or hardware sync");
    if (evaluate) {
      // Error of the estimate at the session's ends (what the resampling uses) and in the map's
      // parameters; a recording passes at 2 ms and 10 ppm (issue 2).
      std::ostringstream o, csv;
      csv << "recording,t_foot,gait,lag_error_ms,peak,inlier,stride_hz\n";
      int pass = 0, n = 0;
      double max_off = 0, max_drift = 0;
      for (const auto& r : recs) {
        if (!r.truth) continue;
        const vins::ClockMap tm = r.truth->foot_to_torso;
        const vins::ClockSyncResult res = vins::SynchronizeRecording(r, cfg.sync);
        const double e_off = res.map.offset_s - tm.offset_s;
        const double e_drift = res.map.drift_ppm - tm.drift_ppm;
        max_off = std::max(max_off, std::abs(e_off));
        max_drift = std::max(max_drift, std::abs(e_drift));
        const bool ok = std::abs(e_off) <= 0.002 && std::abs(e_drift) <= 10;
        pass += ok ? 1 : 0;
        ++n;
        o << r.name << " offset_err_ms " << e_off * 1e3 << " drift_err_ppm " << e_drift << " segs "
          << res.segments_used << "/" << res.segments_total << (ok ? "" : "  MISS") << "\n";
        const auto gaits = vins::SegmentsFromEvents(r.gait_events);
        for (const auto& sg : res.segments) {
          const double t_torso = tm.ToTorso(sg.t_foot);
          std::string g = "-";
          for (const auto& gs : gaits)
            if (t_torso >= gs.t_start && t_torso < gs.t_end) g = vins::GaitNames()[static_cast<std::size_t>(gs.gait)];
          csv << r.name << "," << sg.t_foot << "," << g << "," << (sg.lag_s - (t_torso - sg.t_foot)) * 1e3
              << "," << sg.peak << "," << (sg.inlier ? 1 : 0) << "," << sg.stride_hz << "\n";
        }
      }
      o << "max |offset error| " << max_off * 1e3 << " ms, max |drift error| " << max_drift
        << " ppm, within 2 ms and 10 ppm: " << pass << "/" << n << "\n";
      std::fputs(o.str().c_str(), stdout);
      if (!eval_csv.empty()) vins::WriteTextFileAtomic(eval_csv, csv.str());
      return 0;
    }
    std::vector<vins::KnownSyncRecording> known;
    for (const auto& r : recs)
      known.push_back({&r, r.hardware_synced ? vins::ClockMap{0, 0} : r.truth->foot_to_torso});
    const vins::SyncLatencyCalibration cal = vins::CalibrateSyncLatencies(known, cfg.sync, search_s);
    // The model (default): latency = gait_latency_s + per_hz * f_stride + per_peak * peak; a
    // gait votes when what the model leaves per recording spreads by <= max_spread_s.
    // --constant: one latency per gait (the summed profile's peak), spread of the raw latency.
    const auto& lat = constant ? cal.latency_s : cal.model_latency_s;
    const auto& spread = constant ? cal.spread_s : cal.model_spread_s;
    std::ostringstream y;
    y.precision(6);
    y << "  # vins_sync_calibrate on " << recs.size() << " recordings in " << dir
      << (constant ? " (constant latency per gait)" : " (latency model: stride frequency, peak)")
      << "\n  gait_latency_s:\n";
    for (int g = 0; g < vins::kNumGaits; ++g) {
      const auto i = static_cast<std::size_t>(g);
      y << "    " << vins::GaitNames()[i] << ": " << lat[i] << "   # " << cal.segments[i]
        << " segments, peak/side-lobe " << cal.peak_ratio[i] << ", spread " << spread[i] * 1e3
        << " ms over " << cal.recordings[i] << " recordings";
      if (!constant) y << ", segment rms " << cal.model_rms_s[i] * 1e3 << " ms";
      y << "\n";
    }
    auto map = [&](const char* key, const std::array<double, vins::kNumGaits>& v) {
      y << "  " << key << ":\n";
      for (int g = 0; g < vins::kNumGaits; ++g)
        y << "    " << vins::GaitNames()[static_cast<std::size_t>(g)] << ": " << v[static_cast<std::size_t>(g)] << "\n";
    };
    if (!constant) {
      map("gait_latency_per_hz_s", cal.per_hz_s);
      map("gait_latency_per_peak_s", cal.per_peak_s);
    }
    map("gait_sign", cal.sign);
    std::array<double, vins::kNumGaits> weight{};
    for (int g = 0; g < vins::kNumGaits; ++g) {
      const auto i = static_cast<std::size_t>(g);
      weight[i] = cal.segments[i] > 0 && cal.peak_ratio[i] >= min_ratio && spread[i] <= max_spread_s ? 1 : 0;
    }
    map("gait_weight", weight);
    if (out.empty()) std::fputs(y.str().c_str(), stdout);
    else vins::WriteTextFileAtomic(out, y.str());
    return 0;
  });
}
