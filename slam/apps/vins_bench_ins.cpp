// vins_bench_ins: throughput of the VINS on one core (issue 5: >= 5 million IMU samples/s).
// A synthetic foot IMU (synthetic_foot.hpp, with white noise) is run through the detector
// and the full navigator (alignment, SHOE + adaptive threshold, ESKF + ZUPT, strides) with
// the filter at 9 states (biases off, PyShoe) and 15 states, covariance every sample or
// every N samples. Writes JSON.
//   vins_bench_ins --samples 4000000 [--keep-memory] --out bench.json
#include <malloc.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>

#include "vins/common/atomic_file.hpp"
#include "vins/common/cli.hpp"
#include "vins/common/cli_parse.hpp"
#include "vins/ins/synthetic_foot.hpp"
#include "vins/ins/zupt_navigator.hpp"

namespace {
using Clock = std::chrono::steady_clock;

vins::ins::NavigatorConfig BenchConfig(bool biases, int step) {
  vins::ins::NavigatorConfig c;
  c.rate_hz = 200;
  c.covariance_step = step;
  if (biases) {
    c.noise.sigma_acc_bias_rw = 1e-4;
    c.noise.sigma_gyro_bias_rw = 1e-5;
    c.init.sigma_ba_mps2 = 0.05;
    c.init.sigma_bg_radps = 0.002;
  }
  vins::ins::DetectorParams p;
  p.block_windows = true;
  p.sigma_a_mps2 = 0.01;
  p.sigma_w_radps = 0.01;
  p.g_mps2 = 9.80665;
  p.mode = vins::ins::ThresholdMode::kAdaptive;
  p.adaptive_margin_log10 = 1.0;
  c.detector.per_gait[vins::Gait::kWalk] = p;
  c.alignment.max_acc_std_mps2 = 0.2;
  return c;
}
}  // namespace

int main(int argc, char** argv) {
  return vins::RunMain("vins_bench_ins", [&]() -> int {
    CLI::App app{"VINS throughput benchmark (one core), JSON output"};
    long samples = 4000000;
    int repeats = 3;
    std::string out;
    app.add_option("--samples", samples, "IMU samples per run");
    app.add_option("--repeats", repeats, "runs per case (best is reported)");
    app.add_option("--out", out, "JSON output");
    bool keep_memory = false;
    app.add_flag("--keep-memory", keep_memory,
                 "let glibc keep freed memory (no mmap/trim of large blocks), as a long-running process reuses "
                 "its heap: the repeats then measure the filter, not the kernel's first-touch page faults of "
                 "fresh 32 MB arrays (on a VM these halve the rate)");
    VINS_PARSE_CLI(app, argc, argv);
    if (keep_memory) {
      mallopt(M_MMAP_THRESHOLD, 1 << 30);
      mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
    }

    vins::ins::SyntheticFootConfig sc;
    sc.strides = static_cast<int>(samples / (sc.period_s * sc.rate_hz)) + 1;
    vins::ins::SyntheticFoot full = vins::ins::MakeSyntheticFoot(sc);
    vins::ImuStream imu;
    const Eigen::Index n = std::min<Eigen::Index>(full.imu.size(), samples);
    imu.t = full.imu.t.head(n);
    imu.acc = full.imu.acc.topRows(n);
    imu.gyro = full.imu.gyro.topRows(n);
    std::mt19937 rng(1);
    std::normal_distribution<double> nd(0.0, 1.0);
    for (Eigen::Index k = 0; k < n; ++k)
      for (int j = 0; j < 3; ++j) {
        imu.acc(k, j) += 0.01 * nd(rng);
        imu.gyro(k, j) += 0.002 * nd(rng);
      }

    nlohmann::json cases = nlohmann::json::array();
    auto bench = [&](const std::string& name, bool biases, int step, bool store, bool point = false,
                     bool coning = false) {
      auto cfg = BenchConfig(biases, step);
      cfg.gyro_point_samples = point;  // gyro_samples: point (configs/vins.yaml, vins_sim_go1.yaml)
      cfg.coning_correction = coning;  // coning_correction: true (the same two configs)
      double best = 1e300, best_wall = 1e300;  // CPU seconds of this thread's process, wall
      size_t strides = 0;
      for (int r = 0; r < repeats; ++r) {
        vins::ins::RunOptions o;
        const auto t0 = Clock::now();
        const std::clock_t c0 = std::clock();
        o.store_samples = store;
        const auto res = vins::ins::RunZuptNavigator(imu, {}, cfg, "bench", o);
        const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
        best_wall = std::min(best_wall, std::chrono::duration<double>(Clock::now() - t0).count());
        best = std::min(best, cpu);
        strides = res.strides.size();
      }
      const double rate = double(n) / best;
      std::printf("%-40s cpu %7.3f s  %6.2f M samples/s  (wall %7.3f s; %zu strides)\n", name.c_str(), best,
                  rate / 1e6, best_wall, strides);
      cases.push_back({{"case", name}, {"states", biases ? 15 : 9}, {"covariance_step", step},
                       {"store_samples", store}, {"gyro_point_samples", point}, {"coning_correction", coning},
                       {"cpu_seconds", best}, {"wall_seconds", best_wall},
                       {"samples_per_cpu_s", rate},
                       {"strides", strides}});
    };
    {
      vins::ins::DetectorConfig dc = BenchConfig(false, 1).detector;
      double best = 1e300;
      for (int r = 0; r < repeats; ++r) {
        const std::clock_t c0 = std::clock();
        const auto d = vins::ins::DetectStance(imu, {}, dc, 200, "bench");
        best = std::min(best, double(std::clock() - c0) / CLOCKS_PER_SEC);
        if (d.stance.empty()) return 1;
      }
      std::printf("%-40s cpu %7.3f s  %6.2f M samples/s\n", "detector only (SHOE + adaptive)", best, n / best / 1e6);
      cases.push_back({{"case", "detector only (SHOE + adaptive)"}, {"cpu_seconds", best}, {"samples_per_cpu_s", n / best}});
    }
    bench("navigator 9-state, cov every sample", false, 1, false);
    bench("navigator 15-state, cov every sample", true, 1, false);
    bench("navigator 9-state, cov every 4 samples", false, 4, false);
    bench("navigator 9-state, cov every 4, point", false, 4, false, true);
    bench("navigator 9-state, cov every 4, point + coning (shipped)", false, 4, false, true, true);
    bench("navigator 15-state, cov every 4 samples", true, 4, false);
    bench("navigator 15-state, cov every 4, stored", true, 4, true);
    if (!out.empty()) {
      nlohmann::json j = {{"samples", n}, {"rate_hz", sc.rate_hz}, {"threads", 1}, {"keep_memory", keep_memory},
                          {"cases", cases}};
      vins::WriteTextFileAtomic(out, j.dump(1) + "\n");
    }
    return 0;
  });
}
