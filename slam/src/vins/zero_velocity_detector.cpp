#include "vins/ins/zero_velocity_detector.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "vins/common/errors.hpp"

namespace vins::ins {

std::string DetectorParams::IsValid() const {
  if (window < 1) return "window must be >= 1 sample, got " + std::to_string(window);
  if (kind == DetectorKind::kShoe && (!(sigma_a_mps2 > 0) || !(sigma_w_radps > 0) || !(g_mps2 > 0)))
    return "SHOE sigma_a, sigma_w and g must be > 0";
  if (!(min_stance_s >= 0)) return "min_stance_s must be >= 0";
  if (mode == ThresholdMode::kFixed && !(threshold > 0))
    return "threshold must be > 0, got " + std::to_string(threshold);
  if (mode == ThresholdMode::kAdaptive) {
    if (!(adaptive_window_s > 0)) return "adaptive_window_s must be > 0";
    if (!(adaptive_margin_log10 >= 0)) return "adaptive_margin_log10 must be >= 0";
    if (!(max_threshold > min_threshold)) return "max_threshold must exceed min_threshold";
  }
  return {};
}

std::string DetectorConfig::IsValid() const {
  if (per_gait.empty()) return "no gait has detector parameters";
  for (const auto& [g, p] : per_gait) {
    const std::string e = p.IsValid();
    if (!e.empty()) return GaitName(g) + ": " + e;
  }
  return {};
}

namespace {
// Window [begin, end) of sample k.
inline void WindowOf(Eigen::Index k, Eigen::Index n, const DetectorParams& p, Eigen::Index& b,
                     Eigen::Index& e) {
  const Eigen::Index W = p.window;
  if (p.block_windows) {
    b = (k / W) * W;
    e = b + W;
    if (e > n) {  // PyShoe leaves the incomplete last block at 0 (always stance); keep that.
      b = e = k;
    }
  } else {
    b = std::max<Eigen::Index>(0, k - W / 2);
    e = std::min<Eigen::Index>(n, b + W);
    b = std::max<Eigen::Index>(0, e - W);
  }
}

double ShoeOfWindow(const ImuStream& imu, Eigen::Index b, Eigen::Index e, const DetectorParams& p) {
  if (e <= b) return 0.0;
  Eigen::Vector3d sum_f = Eigen::Vector3d::Zero();
  for (Eigen::Index i = b; i < e; ++i) sum_f += imu.acc.row(i).transpose();
  const double nf = sum_f.norm();
  const Eigen::Vector3d u = nf > 0 ? Eigen::Vector3d(p.g_mps2 * sum_f / nf) : Eigen::Vector3d::Zero();
  double ta = 0, tw = 0;
  for (Eigen::Index i = b; i < e; ++i) {
    ta += (imu.acc.row(i).transpose() - u).squaredNorm();
    tw += imu.gyro.row(i).squaredNorm();
  }
  const double W = static_cast<double>(p.window);  // PyShoe divides by W
  return (ta / (p.sigma_a_mps2 * p.sigma_a_mps2) + tw / (p.sigma_w_radps * p.sigma_w_radps)) / W;
}

double MeanRateOfWindow(const ImuStream& imu, Eigen::Index b, Eigen::Index e) {
  if (e <= b) return 0.0;
  double s = 0;
  for (Eigen::Index i = b; i < e; ++i) s += imu.gyro.row(i).norm();
  return s / static_cast<double>(e - b);
}
}  // namespace

Eigen::VectorXd ShoeStatistic(const ImuStream& imu, const DetectorParams& p) {
  const Eigen::Index n = imu.size();
  Eigen::VectorXd T(n);
  Eigen::Index b = 0, e = 0;
  if (p.block_windows) {  // one value per block of W (PyShoe); incomplete last block: 0
    const Eigen::Index W = p.window;
    for (b = 0; b < n; b += W) {
      e = std::min(n, b + W);
      T.segment(b, e - b).setConstant(e - b == W ? ShoeOfWindow(imu, b, e, p) : 0.0);
    }
    return T;
  }
  for (Eigen::Index k = 0; k < n; ++k) {
    WindowOf(k, n, p, b, e);
    T[k] = ShoeOfWindow(imu, b, e, p);
  }
  return T;
}

Eigen::VectorXd MeanRateStatistic(const ImuStream& imu, const DetectorParams& p) {
  const Eigen::Index n = imu.size();
  Eigen::VectorXd T(n);
  Eigen::Index b = 0, e = 0;
  for (Eigen::Index k = 0; k < n; ++k) {
    WindowOf(k, n, p, b, e);
    T[k] = MeanRateOfWindow(imu, b, e);
  }
  return T;
}

Eigen::VectorXd SlidingMin(const Eigen::VectorXd& x, int window, bool causal) {
  const Eigen::Index n = x.size();
  const Eigen::Index L = std::max(1, window);
  // out[k] = min of x over [j - L + 1, j] clipped to [0, n), j = k + shift: causal (shift 0) or
  // centred (shift L/2, the window truncated at both ends). A monotonic deque of indices in a
  // ring of L + 1 (at most L live): one pass, no array of n besides the output.
  const Eigen::Index shift = causal ? 0 : L / 2;
  const size_t cap = static_cast<size_t>(L) + 1;
  std::vector<Eigen::Index> ring(cap);
  size_t head = 0, tail = 0;  // live entries ring[head % cap .. (tail - 1) % cap]
  Eigen::VectorXd out(n);
  for (Eigen::Index j = 0; j < n + shift; ++j) {
    if (j < n) {
      while (tail > head && x[ring[(tail - 1) % cap]] >= x[j]) --tail;
      ring[tail++ % cap] = j;
    }
    while (ring[head % cap] <= j - L) ++head;
    if (j >= shift) out[j - shift] = x[ring[head % cap]];
  }
  return out;
}

StanceDetection DetectStance(const ImuStream& imu, const std::vector<Gait>& gait,
                             const DetectorConfig& config, double rate_hz,
                             const std::string& where) {
  const Eigen::Index n = imu.size();
  if (!gait.empty() && static_cast<Eigen::Index>(gait.size()) != n)
    throw InputError(where, "gait labels", "have " + std::to_string(gait.size()) +
                                               " entries for " + std::to_string(n) + " samples");
  std::set<Gait> present;
  if (gait.empty()) present.insert(config.default_gait);
  else present.insert(gait.begin(), gait.end());
  for (Gait g : present)
    if (!config.per_gait.count(g))
      throw InputError(where, "gait", "'" + GaitName(g) +
                                          "' has no zero-velocity detector thresholds in the config "
                                          "(zupt.gaits)");
  StanceDetection out;
  out.stance.assign(static_cast<size_t>(n), 0);
  const bool one_gait = present.size() == 1;  // the arrays are moved, not copied sample by sample
  if (!one_gait) {
    out.statistic.resize(n);
    out.threshold.resize(n);
  }
  // Statistic and threshold of each present gait, then pick per sample.
  for (Gait g : present) {
    const DetectorParams& p = config.per_gait.at(g);
    Eigen::VectorXd T = p.kind == DetectorKind::kShoe ? ShoeStatistic(imu, p) : MeanRateStatistic(imu, p);
    Eigen::VectorXd gamma;
    if (p.mode == ThresholdMode::kFixed) {
      gamma = Eigen::VectorXd::Constant(n, p.threshold);
    } else {
      const int L = std::max(1, static_cast<int>(std::lround(p.adaptive_window_s * rate_hz)));
      const double scale = std::pow(10.0, p.adaptive_margin_log10);
      gamma = SlidingMin(T, L, p.adaptive_causal);
      gamma = (gamma * scale).cwiseMax(p.min_threshold).cwiseMin(p.max_threshold);  // in place
    }
    for (Eigen::Index k = 0; k < n; ++k) {
      const Gait gk = gait.empty() ? config.default_gait : gait[static_cast<size_t>(k)];
      if (gk != g) continue;
      if (!one_gait) {
        out.statistic[k] = T[k];
        out.threshold[k] = gamma[k];
      }
      out.stance[static_cast<size_t>(k)] = T[k] < gamma[k] ? 1 : 0;
    }
    if (one_gait) {
      out.statistic = std::move(T);
      out.threshold = std::move(gamma);
    }
  }
  // Drop stance runs shorter than the minimum of the gait they start in.
  bool any_min = false;
  for (Gait g : present) any_min = any_min || config.per_gait.at(g).min_stance_s > 0;
  if (any_min) {
    for (const StanceRun& r : StanceRuns(out.stance)) {
      const Gait gb = gait.empty() ? config.default_gait : gait[static_cast<size_t>(r.begin)];
      const double min_s = config.per_gait.at(gb).min_stance_s;
      if (min_s > 0 && static_cast<double>(r.size()) < min_s * rate_hz)
        std::fill(out.stance.begin() + r.begin, out.stance.begin() + r.end, std::uint8_t{0});
    }
  }
  return out;
}

std::vector<StanceRun> StanceRuns(const std::vector<std::uint8_t>& stance) {
  std::vector<StanceRun> out;
  const auto n = static_cast<Eigen::Index>(stance.size());
  for (Eigen::Index k = 0; k < n;) {
    if (!stance[static_cast<size_t>(k)]) { ++k; continue; }
    StanceRun r{k, k};
    while (r.end < n && stance[static_cast<size_t>(r.end)]) ++r.end;
    out.push_back(r);
    k = r.end;
  }
  return out;
}

std::vector<Gait> GaitPerSample(const Eigen::VectorXd& t, const std::vector<double>& event_t,
                                const std::vector<Gait>& event_gait) {
  std::vector<Gait> out(static_cast<size_t>(t.size()), Gait::kWalk);
  if (event_t.empty()) return out;
  size_t e = 0;
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    while (e + 1 < event_t.size() && event_t[e + 1] <= t[k]) ++e;
    out[static_cast<size_t>(k)] = event_gait[e];
  }
  return out;
}

}  // namespace vins::ins
