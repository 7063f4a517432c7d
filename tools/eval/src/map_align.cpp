#include "vins/eval/map_align.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "vins/lidar_sim/scene.hpp"

namespace vins::eval {

std::string MapAlignOptions::Validate() const {
  if (max_iterations < 1) return "max_iterations must be >= 1";
  if (!(trim_fraction >= 0 && trim_fraction < 1)) return "trim_fraction must be in [0, 1)";
  if (!(huber_k_m > 0)) return "huber_k_m must be > 0";
  if (!(gradient_step_m > 0 && gradient_step_m < 0.01)) return "gradient_step_m must be in (0, 0.01)";
  if (!(converged_rotation_rad >= 0) || !(converged_translation_m >= 0))
    return "convergence thresholds must be >= 0";
  if (max_icp_points < 6 || max_block_icp_points < 6) return "ICP point counts must be >= 6";
  if (!(block_m > 0 && std::isfinite(block_m))) return "block_m must be > 0 (finite)";
  if (min_block_points < 6) return "min_block_points must be >= 6";
  return "";
}

double RigidAlignment::rotation_deg() const {
  return Eigen::AngleAxisd(T_scene_map.rotation()).angle() * 180.0 / M_PI;
}

namespace {

/// d(p) and n = grad d(p) by forward differences; false where |grad d| is not ~1 (the point
/// lies on the surface or on the medial axis, where the distance has no gradient).
bool DistanceAndNormal(const lidar_sim::Scene& scene, const Eigen::Vector3d& p, double h,
                       double& d, Eigen::Vector3d& n) {
  d = scene.Distance(p);
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d q = p;
    q[k] += h;
    n[k] = (scene.Distance(q) - d) / h;
  }
  const double norm = n.norm();
  if (!(norm > 0.9 && norm < 1.1)) return false;
  n /= norm;
  return true;
}

/// Stride subsample of at most max_points of `points`.
std::vector<Eigen::Vector3d> Subsample(const std::vector<Eigen::Vector3d>& points,
                                       std::size_t max_points) {
  const std::size_t step = MapSubsampleStep(points.size(), max_points);
  std::vector<Eigen::Vector3d> out;
  out.reserve(points.size() / step + 1);
  for (std::size_t i = 0; i < points.size(); i += step) out.push_back(points[i]);
  return out;
}

std::vector<double> Distances(const std::vector<Eigen::Vector3d>& points_map,
                              const Eigen::Isometry3d& T_scene_map, const lidar_sim::Scene& scene) {
  std::vector<double> d;
  d.reserve(points_map.size());
  for (const auto& p : points_map) d.push_back(scene.Distance(T_scene_map * p));
  return d;
}

}  // namespace

RigidAlignment AlignToScene(const std::vector<Eigen::Vector3d>& points_map,
                            const lidar_sim::Scene& scene, const MapAlignOptions& o,
                            const Eigen::Isometry3d& T_init) {
  using Vector6d = Eigen::Matrix<double, 6, 1>;
  using Matrix6d = Eigen::Matrix<double, 6, 6>;
  RigidAlignment r;
  r.T_scene_map = T_init;
  r.points = points_map.size();
  if (points_map.size() < 6) return r;
  std::vector<Eigen::Vector3d> p(points_map.size());
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = T_init * points_map[i];
  std::vector<double> d(p.size());
  std::vector<Eigen::Vector3d> n(p.size());
  std::vector<char> valid(p.size());
  std::vector<double> sorted;
  for (int it = 0; it < o.max_iterations; ++it) {
    r.iterations = it + 1;
    // Linearize about the centroid c so rotation and translation are well conditioned.
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& x : p) c += x;
    c /= static_cast<double>(p.size());
    sorted.clear();
    for (std::size_t i = 0; i < p.size(); ++i) {
      valid[i] = DistanceAndNormal(scene, p[i], o.gradient_step_m, d[i], n[i]);
      if (valid[i]) sorted.push_back(d[i]);
    }
    if (sorted.size() < 6) break;
    // Trim: the worst trim_fraction of the distances carry no weight this iteration.
    const std::size_t keep = std::max<std::size_t>(
        6, static_cast<std::size_t>(std::ceil((1.0 - o.trim_fraction) * sorted.size())));
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(keep - 1), sorted.end());
    const double d_max = sorted[keep - 1];
    // Normal equations of r_i(xi) = d_i + n_i . (omega x (p_i - c) + t), xi = (omega, t):
    // J_i = [((p_i - c) x n_i)^T, n_i^T], Huber weight w_i = min(1, k / d_i).
    Matrix6d H = Matrix6d::Zero();
    Vector6d g = Vector6d::Zero();
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!valid[i] || d[i] > d_max) continue;
      const double w = d[i] <= o.huber_k_m ? 1.0 : o.huber_k_m / d[i];
      Vector6d J;
      J << (p[i] - c).cross(n[i]), n[i];
      H.noalias() += w * J * J.transpose();
      g.noalias() += w * J * d[i];
    }
    // Pseudo-inverse: directions with no information (eigenvalue below 1e-9 of the largest)
    // get no step.
    const Eigen::SelfAdjointEigenSolver<Matrix6d> es(H);
    const double lmax = es.eigenvalues().maxCoeff();
    if (!(lmax > 0)) break;
    Vector6d xi = Vector6d::Zero();
    for (int k = 0; k < 6; ++k) {
      const double l = es.eigenvalues()[k];
      if (l > 1e-9 * lmax) xi -= es.eigenvectors().col(k) * (es.eigenvectors().col(k).dot(g) / l);
    }
    const Eigen::Vector3d omega = xi.head<3>(), t = xi.tail<3>();
    const double angle = omega.norm();
    const Eigen::Matrix3d R =
        angle > 0 ? Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
    // p <- R (p - c) + c + t, as an isometry composed onto the estimate.
    Eigen::Isometry3d T_step = Eigen::Isometry3d::Identity();
    T_step.linear() = R;
    T_step.translation() = c + t - R * c;
    for (auto& x : p) x = T_step * x;
    r.T_scene_map = T_step * r.T_scene_map;
    if (angle < o.converged_rotation_rad && t.norm() < o.converged_translation_m) {
      r.converged = true;
      break;
    }
  }
  return r;
}

AlignedMapErrorResult AlignedMapError(const std::vector<Eigen::Vector3f>& map,
                                      const lidar_sim::Scene& scene, const MapAlignOptions& o,
                                      std::size_t max_points) {
  AlignedMapErrorResult r;
  if (map.empty()) return r;
  // MapError's points.
  const std::size_t step = MapSubsampleStep(map.size(), max_points);
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(map.size() / step + 1);
  for (std::size_t i = 0; i < map.size(); i += step) pts.push_back(map[i].cast<double>());

  r.alignment = AlignToScene(Subsample(pts, o.max_icp_points), scene, o);
  std::vector<double> d_aligned = Distances(pts, r.alignment.T_scene_map, scene);
  r.aligned = DistanceStats(d_aligned);

  // Local: cubes of block_m from the map's minimum corner (so a floor at z = 0 is not split
  // by a cube face), each aligned on its own points starting from the whole-map alignment, so
  // directions a cube does not constrain (a floor and one wall leave the slide along the wall)
  // keep the whole-map estimate.
  Eigen::Vector3d lo = pts.front();
  for (const auto& x : pts) lo = lo.cwiseMin(x);
  std::map<std::array<long, 3>, std::vector<std::size_t>> blocks;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector3d b = ((pts[i] - lo) / o.block_m).array().floor();
    blocks[{static_cast<long>(b.x()), static_cast<long>(b.y()), static_cast<long>(b.z())}].push_back(i);
  }
  r.blocks = blocks.size();
  std::vector<double> d_local = d_aligned;
  for (const auto& [key, idx] : blocks) {
    if (idx.size() < o.min_block_points) continue;
    std::vector<Eigen::Vector3d> block;
    block.reserve(idx.size());
    for (std::size_t i : idx) block.push_back(pts[i]);
    const RigidAlignment a =
        AlignToScene(Subsample(block, o.max_block_icp_points), scene, o, r.alignment.T_scene_map);
    for (std::size_t k = 0; k < idx.size(); ++k)
      d_local[idx[k]] = scene.Distance(a.T_scene_map * block[k]);
    ++r.blocks_aligned;
  }
  r.local = DistanceStats(std::move(d_local));
  return r;
}

}  // namespace vins::eval
