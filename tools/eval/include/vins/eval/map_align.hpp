#pragma once
// Map accuracy separated from the trajectory drift the map inherits (README "Evaluation
// (vins_eval)"). Without loop closure a map written in the estimate's world frame carries the
// whole trajectory error, so its raw distance to the true surfaces (MapError) mostly measures
// drift. Two registered variants, as cloud-to-model comparisons usually do:
//   aligned: the whole map moved by the best rigid transform onto the true surfaces;
//   local:   the map cut into cubes of block_m, each aligned separately (from the whole-map
//            alignment), errors pooled: how crisp the map is locally (walls not doubled),
//            independent of the drift between distant parts. A cube holds every point written
//            there, so a surface mapped twice (a revisit after drift, e.g. a loop's end) counts.
// The alignment is point-to-surface ICP against the scene's analytic surfaces: each iteration
// takes every point's distance d_i to the nearest surface and its normal n_i = grad d (finite
// differences of Scene::Distance), and solves the small-angle linearized point-to-plane least
// squares  min_xi sum w_i (d_i + n_i . (omega x (p_i - c) + t))^2  (Chen & Medioni 1992; Low
// 2004) with trimmed Huber weights w_i.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "vins/eval/map_error.hpp"

namespace vins::lidar_sim { class Scene; }

namespace vins::eval {

struct MapAlignOptions {
  int max_iterations = 30;
  double trim_fraction = 0.1;          ///< worst fraction of distances left out of each step
  double huber_k_m = 0.05;             ///< [m] Huber threshold on the point-to-surface distance
  double gradient_step_m = 1e-4;       ///< [m] forward-difference step of grad d (the normal)
  double converged_rotation_rad = 1e-6;    ///< stop when the step's rotation is below this
  double converged_translation_m = 1e-5;   ///< ... and its translation below this [m]
  std::size_t max_icp_points = 20000;  ///< stride subsample that estimates the whole-map alignment
  double block_m = 20;                 ///< [m] edge of the local cubes (grid from the map's min corner)
  std::size_t min_block_points = 200;  ///< smaller blocks keep the whole-map alignment
  std::size_t max_block_icp_points = 1000;  ///< stride subsample that estimates a block's alignment
  std::string Validate() const;        ///< "" when valid
};

/// Result of AlignToScene: p_scene = T_scene_map p_map.
struct RigidAlignment {
  Eigen::Isometry3d T_scene_map = Eigen::Isometry3d::Identity();
  int iterations = 0;
  bool converged = false;
  std::size_t points = 0;  ///< points that estimated it
  double translation_m() const { return T_scene_map.translation().norm(); }
  double rotation_deg() const;  ///< angle of the rotation (axis-angle) [deg]
};

/// Point-to-surface ICP of `points_map` onto the scene's surfaces, starting from `T_init`.
/// Directions the points do not constrain (a corridor's axis, a lone floor's yaw) are left
/// unchanged (pseudo-inverse of the normal equations).
RigidAlignment AlignToScene(const std::vector<Eigen::Vector3d>& points_map,
                            const lidar_sim::Scene& scene, const MapAlignOptions& options = {},
                            const Eigen::Isometry3d& T_init = Eigen::Isometry3d::Identity());

struct AlignedMapErrorResult {
  MapErrorResult aligned;     ///< all evaluated points after the whole-map alignment
  RigidAlignment alignment;   ///< the whole-map alignment
  MapErrorResult local;       ///< all evaluated points, each block after its own alignment
  std::size_t blocks = 0;          ///< occupied cubes
  std::size_t blocks_aligned = 0;  ///< cubes with >= min_block_points (the rest: whole-map alignment)
};

/// The points evaluated are MapError's (every k-th point, at most max_points), so `aligned`
/// and `local` are comparable with MapError's numbers.
AlignedMapErrorResult AlignedMapError(const std::vector<Eigen::Vector3f>& map,
                                      const lidar_sim::Scene& scene,
                                      const MapAlignOptions& options = {},
                                      std::size_t max_points = 200000);

}  // namespace vins::eval
