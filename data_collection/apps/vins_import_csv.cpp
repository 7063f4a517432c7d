// vins_import_csv: CSV logs (torso and foot IMU streams) -> one recording file (README
// "Recording file"). Layouts through configs/import/*.yaml (README "CSV import").
#include <filesystem>

#include "vins/common/cli.hpp"
#include "vins/common/cli_parse.hpp"
#include "vins/common/errors.hpp"
#include "vins/data/csv_import.hpp"
#include "vins/data/imu_rate.hpp"
#include "vins/data/recording_io.hpp"

namespace {

struct Source {
  std::string file, stream;
};

Source ParseSource(const std::string& arg) {
  // FILE or FILE:STREAM (a stream name has no '/').
  const auto c = arg.rfind(':');
  if (c != std::string::npos && arg.find('/', c) == std::string::npos && c + 1 < arg.size())
    return {arg.substr(0, c), arg.substr(c + 1)};
  return {arg, ""};
}

vins::ImuStream Load(const Source& s, const vins::CsvImportConfig& cfg, const std::string& role) {
  if (!cfg.Covers(s.file)) {
    std::string patterns;
    for (const std::string& p : cfg.files) patterns += (patterns.empty() ? "" : ", ") + p;
    throw vins::InputError(s.file, "--" + role, "not a file of this import layout (files: " + patterns + ")");
  }
  const std::vector<vins::ImuStream> streams = vins::ImportImuCsv(s.file, cfg);
  vins::ImuStream out = vins::PickStream(streams, s.stream, s.file);
  out.clock = role;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  return vins::RunMain("vins_import_csv", [&]() -> int {
    CLI::App app{"Import torso and foot IMU CSV logs into a recording .h5. FILE[:STREAM] picks a "
                 "stream of the import config (e.g. hugadb.csv:right_thigh)."};
    std::string config, torso_config, foot_config, torso, foot, out, name, gait, source = "csv import";
    bool synced = false;
    app.add_option("--config", config, "import config YAML for both files (default layout if absent)");
    app.add_option("--torso-config", torso_config, "import config for the torso file");
    app.add_option("--foot-config", foot_config, "import config for the foot file");
    app.add_option("--torso", torso, "torso IMU CSV, FILE[:STREAM]")->required();
    app.add_option("--foot", foot, "foot IMU CSV, FILE[:STREAM]; absent: a torso-only recording "
                                   "(what a deployed robot logs, for vins_infer)");
    double rate_hz = 0;
    app.add_option("--rate-hz", rate_hz, "resample both streams to this rate [Hz] (low-pass at 0.4 x "
                                         "the rate first), e.g. 200 for models trained at 200 Hz");
    app.add_option("--out", out, "output recording .h5")->required();
    app.add_option("--name", name, "recording name (default: output file stem)");
    app.add_option("--gait", gait, "gait for the whole recording (walk, run, uphill, downhill); "
                                   "else label it with a label file later");
    app.add_option("--source", source, "provenance text");
    app.add_flag("--hardware-synced", synced, "both streams share one clock (one logger)");
    VINS_PARSE_CLI(app, argc, argv);

    const vins::CsvImportConfig tc = vins::LoadCsvImportConfig(torso_config.empty() ? config : torso_config);
    const vins::CsvImportConfig fc = vins::LoadCsvImportConfig(foot_config.empty() ? config : foot_config);
    vins::Recording rec;
    rec.name = name.empty() ? std::filesystem::path(out).stem().string() : name;
    rec.source = source;
    rec.hardware_synced = synced;
    rec.torso = Load(ParseSource(torso), tc, "torso");
    if (!foot.empty()) rec.foot = Load(ParseSource(foot), fc, "foot");
    if (rate_hz != 0) {
      vins::ImuRateOptions ro;
      ro.rate_hz = rate_hz;
      const std::string why = ro.Validate();
      if (!why.empty()) throw vins::InputError("--rate-hz: " + why);
      rec.torso = vins::ResampleImuStream(rec.torso, ro);
      if (!rec.foot.empty()) rec.foot = vins::ResampleImuStream(rec.foot, ro);
    }
    if (!gait.empty()) rec.gait_events.push_back({rec.torso.t(0), vins::ParseGait(gait, "--gait")});
    vins::WriteRecordingH5(rec, out);
    return 0;
  });
}
