#pragma once
// Point clouds as PCD files (x y z float; ascii or binary) and the map error: the RMSE of
// map points to the true scene surfaces.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace vins::lidar_sim { class Scene; }

namespace vins::eval {

/// Reads x, y, z of a PCD v0.7 file (DATA ascii or binary; other fields skipped).
/// Throws InputError for a missing file, no x/y/z fields, or truncated data.
std::vector<Eigen::Vector3f> ReadPcd(const std::string& path);
/// Writes a binary PCD with fields x y z (atomic).
void WritePcd(const std::string& path, const std::vector<Eigen::Vector3f>& points);

struct MapErrorResult {
  double rmse_m = 0;
  double mean_m = 0;
  double p95_m = 0;
  std::size_t points = 0;  ///< points evaluated (subsampled to at most max_points)
};

/// RMSE, mean and 95th percentile (nearest rank below) of the distances d [m].
MapErrorResult DistanceStats(std::vector<double> d);
/// The stride of MapError's subsample: every step-th point, at most max_points.
std::size_t MapSubsampleStep(std::size_t points, std::size_t max_points);

/// Points MapError evaluates at most (an even subsample of a larger map).
inline constexpr std::size_t kMapErrorMaxPoints = 200000;

/// Distances to the true surfaces of map[k * MapSubsampleStep(map.size(), max_points)], k = 0, 1, ...
std::vector<double> MapDistances(const std::vector<Eigen::Vector3f>& map, const lidar_sim::Scene& scene,
                                 std::size_t max_points = kMapErrorMaxPoints);
/// DistanceStats of MapDistances.
MapErrorResult MapError(const std::vector<Eigen::Vector3f>& map, const lidar_sim::Scene& scene,
                        std::size_t max_points = kMapErrorMaxPoints);

}  // namespace vins::eval
