#include "vins/ins/stride.hpp"

#include "vins/ins/zero_velocity_detector.hpp"

namespace vins::ins {

std::vector<Eigen::Index> StanceOnsets(const std::vector<std::uint8_t>& stance, int min_stance) {
  std::vector<Eigen::Index> out;
  for (const StanceRun& r : StanceRuns(stance))
    if (r.size() >= min_stance) out.push_back(r.begin);
  return out;
}

}  // namespace vins::ins
