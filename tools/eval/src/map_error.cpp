#include "vins/eval/map_error.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "vins/common/atomic_file.hpp"
#include "vins/common/errors.hpp"
#include "vins/lidar_sim/scene.hpp"

namespace vins::eval {

std::vector<Eigen::Vector3f> ReadPcd(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open PCD file");
  std::vector<std::string> fields;
  std::vector<int> sizes, counts;
  std::vector<char> types;
  std::size_t npts = 0;
  std::string data, line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    std::string key;
    ss >> key;
    if (key == "FIELDS") { std::string f; while (ss >> f) fields.push_back(f); }
    else if (key == "SIZE") { int s; while (ss >> s) sizes.push_back(s); }
    else if (key == "TYPE") { char t; while (ss >> t) types.push_back(t); }
    else if (key == "COUNT") { int c; while (ss >> c) counts.push_back(c); }
    else if (key == "POINTS") ss >> npts;
    else if (key == "DATA") { ss >> data; break; }
  }
  if (counts.empty()) counts.assign(fields.size(), 1);
  if (fields.empty() || sizes.size() != fields.size() || types.size() != fields.size() ||
      counts.size() != fields.size())
    throw InputError(path, "header", "FIELDS/SIZE/TYPE/COUNT missing or inconsistent");
  int ix[3] = {-1, -1, -1};
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (fields[i] == "x") ix[0] = static_cast<int>(i);
    if (fields[i] == "y") ix[1] = static_cast<int>(i);
    if (fields[i] == "z") ix[2] = static_cast<int>(i);
  }
  for (int k = 0; k < 3; ++k)
    if (ix[k] < 0 || sizes[ix[k]] != 4 || types[ix[k]] != 'F')
      throw InputError(path, "FIELDS", "needs float x, y, z fields");
  std::vector<Eigen::Vector3f> pts;
  pts.reserve(npts);
  if (data == "ascii") {
    for (std::size_t p = 0; p < npts; ++p) {
      std::vector<double> vals;
      for (std::size_t f = 0; f < fields.size(); ++f)
        for (int c = 0; c < counts[f]; ++c) {
          double v;
          if (!(in >> v)) throw InputError(path, "DATA", "truncated at point " + std::to_string(p));
          vals.push_back(v);
        }
      std::size_t off[3];
      for (int k = 0; k < 3; ++k) {
        off[k] = 0;
        for (int f = 0; f < ix[k]; ++f) off[k] += static_cast<std::size_t>(counts[f]);
      }
      pts.emplace_back(static_cast<float>(vals[off[0]]), static_cast<float>(vals[off[1]]),
                       static_cast<float>(vals[off[2]]));
    }
  } else if (data == "binary") {
    std::size_t stride = 0;
    std::vector<std::size_t> off(fields.size());
    for (std::size_t f = 0; f < fields.size(); ++f) {
      off[f] = stride;
      stride += static_cast<std::size_t>(sizes[f] * counts[f]);
    }
    std::vector<char> buf(stride * npts);
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    if (static_cast<std::size_t>(in.gcount()) != buf.size())
      throw InputError(path, "DATA", "binary data truncated");
    for (std::size_t p = 0; p < npts; ++p) {
      float v[3];
      for (int k = 0; k < 3; ++k) std::memcpy(&v[k], buf.data() + p * stride + off[ix[k]], 4);
      pts.emplace_back(v[0], v[1], v[2]);
    }
  } else {
    throw InputError(path, "DATA", "unsupported '" + data + "' (ascii or binary)");
  }
  return pts;
}

void WritePcd(const std::string& path, const std::vector<Eigen::Vector3f>& points) {
  AtomicOutput out(path);
  {
    std::ofstream f(out.temp_path(), std::ios::binary);
    if (!f) throw InputError(path, "", "cannot write PCD file");
    f << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\n"
         "TYPE F F F\nCOUNT 1 1 1\nWIDTH " << points.size() << "\nHEIGHT 1\n"
         "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << points.size() << "\nDATA binary\n";
    for (const auto& p : points) f.write(reinterpret_cast<const char*>(p.data()), 12);
    if (!f) throw InputError(path, "", "write failed");
  }
  out.Commit();
}

MapErrorResult DistanceStats(std::vector<double> d) {
  MapErrorResult r;
  if (d.empty()) return r;
  double s2 = 0, s = 0;
  for (double x : d) { s2 += x * x; s += x; }
  r.points = d.size();
  r.rmse_m = std::sqrt(s2 / d.size());
  r.mean_m = s / d.size();
  std::nth_element(d.begin(), d.begin() + static_cast<long>(0.95 * (d.size() - 1)), d.end());
  r.p95_m = d[static_cast<std::size_t>(0.95 * (d.size() - 1))];
  return r;
}

std::size_t MapSubsampleStep(std::size_t points, std::size_t max_points) {
  return std::max<std::size_t>(1, (points + max_points - 1) / max_points);
}

std::vector<double> MapDistances(const std::vector<Eigen::Vector3f>& map, const lidar_sim::Scene& scene,
                                 std::size_t max_points) {
  std::vector<double> d;
  if (map.empty()) return d;
  const std::size_t step = MapSubsampleStep(map.size(), max_points);
  for (std::size_t i = 0; i < map.size(); i += step) d.push_back(scene.Distance(map[i].cast<double>()));
  return d;
}

MapErrorResult MapError(const std::vector<Eigen::Vector3f>& map, const lidar_sim::Scene& scene,
                        std::size_t max_points) {
  return DistanceStats(MapDistances(map, scene, max_points));
}

}  // namespace vins::eval
