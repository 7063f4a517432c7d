// vins_eval: trajectory and map metrics (README "Evaluation (vins_eval)").
//   vins_eval --estimate TRAJ.tum --truth TRUTH.tum [--scene SCENE.yaml --map MAP.pcd]
//             [--map-block-m 20] [--map-errors E.csv] [--metrics M.json] [--plot DIR]
#include <cmath>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "vins/common/atomic_file.hpp"
#include "vins/common/cli.hpp"
#include "vins/common/cli_parse.hpp"
#include "vins/common/errors.hpp"
#include "vins/eval/map_align.hpp"
#include "vins/eval/map_error.hpp"
#include "vins/eval/metrics.hpp"
#include "vins/eval/plot_svg.hpp"
#include "vins/lidar_sim/scene.hpp"

int main(int argc, char** argv) {
  return vins::RunMain("vins_eval", [&]() -> int {
    CLI::App app{"Trajectory (ATE, RPE, KITTI, drift, relative error) and map error metrics"};
    std::string est_path, truth_path, scene_path, map_path, metrics_path, plot_dir, map_errors_path;
    vins::eval::EvalOptions opt;
    vins::eval::MapAlignOptions align_opt;
    app.add_option("--estimate", est_path, "estimated trajectory (TUM)")->required();
    app.add_option("--truth", truth_path, "true trajectory (TUM)")->required();
    app.add_option("--scene", scene_path, "scenario YAML with the true scene (for the map error)");
    app.add_option("--map", map_path, "map PCD (world frame of the estimate)");
    app.add_option("--metrics", metrics_path, "write metrics JSON");
    app.add_option("--plot", plot_dir, "write SVG plots (top view, error over distance) here");
    app.add_option("--rpe-delta-m", opt.rpe_delta_m, "RPE pair distance [m]");
    app.add_option("--map-block-m", align_opt.block_m,
                   "edge of the cubes aligned separately for map_rmse_local_m [m]");
    app.add_option("--map-errors", map_errors_path,
                   "write the evaluated map points and their distance to the true surfaces (CSV x,y,z,d_m)");
    VINS_PARSE_CLI(app, argc, argv);
    if (!map_errors_path.empty() && map_path.empty())
      throw vins::InputError("command line", "--map-errors", "needs --scene and --map");
    if (scene_path.empty() != map_path.empty())
      throw vins::InputError("--scene/--map", scene_path.empty() ? "--scene" : "--map",
                             "the map error needs both --scene and --map");
    if (const std::string e = align_opt.Validate(); !e.empty())
      throw vins::InputError("command line", "--map-block-m", e);
    const auto est = vins::eval::ReadTum(est_path);
    const auto truth = vins::eval::ReadTum(truth_path);
    vins::eval::EvalResult r = vins::eval::Evaluate(est, truth, opt);
    std::optional<vins::eval::MapErrorResult> me;
    std::optional<vins::eval::AlignedMapErrorResult> ma;
    if (!scene_path.empty()) {
      const vins::lidar_sim::Scene scene = vins::lidar_sim::LoadSceneFile(scene_path);
      const std::vector<Eigen::Vector3f> map = vins::eval::ReadPcd(map_path);
      const std::vector<double> d = vins::eval::MapDistances(map, scene);
      if (!map_errors_path.empty()) {  // the points map_rmse_m is computed from, with their distances
        std::ostringstream csv;
        csv << "x,y,z,d_m\n" << std::setprecision(7);
        const std::size_t step = vins::eval::MapSubsampleStep(map.size(), vins::eval::kMapErrorMaxPoints);
        for (std::size_t k = 0; k < d.size(); ++k) {
          const Eigen::Vector3f& p = map[k * step];
          csv << p.x() << ',' << p.y() << ',' << p.z() << ',' << d[k] << '\n';
        }
        vins::WriteTextFileAtomic(map_errors_path, csv.str());
      }
      me = vins::eval::DistanceStats(d);
      r.map_rmse_m = me->rmse_m;
      ma = vins::eval::AlignedMapError(map, scene, align_opt);
    }
    nlohmann::json j;
    j["matched_poses"] = r.matched;
    j["distance_m"] = r.distance_m;
    j["ate_rmse_m"] = r.ate_rmse_m;
    j["ate_rmse_unaligned_m"] = r.ate_rmse_unaligned_m;
    j["rpe_trans_rmse_m"] = r.rpe_trans_rmse_m;
    j["rpe_delta_m"] = opt.rpe_delta_m;
    j["kitti_trans_error_pct"] = r.kitti_trans_error_pct;
    j["kitti_segment_lengths_m"] = r.kitti_segment_lengths_m;
    j["end_drift_pct"] = r.end_drift_pct;
    j["relative_error_pct"] = r.relative_error_pct;
    j["mean_position_error_m"] = r.mean_position_error_m;
    j["map_rmse_m"] = r.map_rmse_m ? nlohmann::json(*r.map_rmse_m) : nlohmann::json(nullptr);
    if (me) { j["map_mean_m"] = me->mean_m; j["map_p95_m"] = me->p95_m; j["map_points_evaluated"] = me->points; }
    // Drift-free map metrics (README "Evaluation (vins_eval)"): the whole map rigidly aligned
    // to the true surfaces (p_scene = R p_map + t, rotation about the world origin), and cubes
    // of --map-block-m aligned separately.
    j["map_rmse_aligned_m"] = ma ? nlohmann::json(ma->aligned.rmse_m) : nlohmann::json(nullptr);
    j["map_rmse_local_m"] = ma ? nlohmann::json(ma->local.rmse_m) : nlohmann::json(nullptr);
    if (ma) {
      const Eigen::Vector3d t = ma->alignment.T_scene_map.translation();
      j["map_mean_aligned_m"] = ma->aligned.mean_m;
      j["map_p95_aligned_m"] = ma->aligned.p95_m;
      j["map_align_translation_m"] = {t.x(), t.y(), t.z()};
      j["map_align_rotation_deg"] = ma->alignment.rotation_deg();
      j["map_align_iterations"] = ma->alignment.iterations;
      j["map_align_converged"] = ma->alignment.converged;
      j["map_mean_local_m"] = ma->local.mean_m;
      j["map_p95_local_m"] = ma->local.p95_m;
      j["map_local_block_m"] = align_opt.block_m;
      j["map_local_blocks"] = ma->blocks;
      j["map_local_blocks_aligned"] = ma->blocks_aligned;
    }
    std::cout << j.dump(2) << "\n";
    if (!metrics_path.empty()) vins::WriteTextFileAtomic(metrics_path, j.dump(2) + "\n");
    if (!plot_dir.empty()) {
      vins::EnsureDirectory(plot_dir);
      vins::WriteTextFileAtomic(plot_dir + "/top_view.svg", vins::eval::TopViewSvg(r));
      vins::WriteTextFileAtomic(plot_dir + "/error_over_distance.svg", vins::eval::ErrorOverDistanceSvg(r));
    }
    return 0;
  });
}
