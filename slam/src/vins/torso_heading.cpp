#include "vins/ins/torso_heading.hpp"

#include <algorithm>
#include <cmath>

#include "vins/common/errors.hpp"
#include "vins/ins/rotation.hpp"

namespace vins::ins {

double YawTrack::At(double tq) const {
  const Eigen::Index n = t.size();
  if (n == 0) return 0.0;
  if (tq <= t[0]) return yaw[0];
  if (tq >= t[n - 1]) return yaw[n - 1];
  const Eigen::Index j = std::upper_bound(t.data(), t.data() + n, tq) - t.data();  // t[j-1] <= tq < t[j]
  const double u = (tq - t[j - 1]) / (t[j] - t[j - 1]);
  return (1 - u) * yaw[j - 1] + u * yaw[j];
}

YawTrack TorsoYawTrack(const ImuStream& torso, const AlignmentConfig& alignment, double rate_hz,
                       const std::string& where) {
  if (torso.size() < 2) throw InputError(where, "/torso", "fewer than 2 torso samples for the heading aid");
  const AlignmentResult a = AlignFromStill(torso, alignment, rate_hz, where + ":/torso");
  const Eigen::Vector3d b_g = a.mean_omega_b;  // the torso's turn-on bias, from its still start
  YawTrack track;
  track.t = torso.t;
  track.yaw.resize(torso.size());
  Eigen::Quaterniond q = a.q_w_b;
  double prev = YawOf(q), unwrapped = prev;
  for (Eigen::Index k = 0; k < torso.size(); ++k) {
    if (k > a.begin) {
      const double dt = torso.t[k] - torso.t[k - 1];
      q = (q * ExpQuat((torso.gyro.row(k - 1).transpose() - b_g) * dt)).normalized();
    }
    const double y = YawOf(q);
    unwrapped += std::remainder(y - prev, 2.0 * M_PI);
    prev = y;
    track.yaw[k] = unwrapped;
  }
  return track;
}

double ApplyHeadingTrack(ZuptResult& r, const YawTrack& track, const Eigen::Vector3d& heading_axis_b) {
  const auto n = static_cast<Eigen::Index>(r.samples.size());
  if (n == 0 || r.strides.empty()) return 0.0;
  // Anchors: stance onsets (stride ends, and the first stride's start).
  std::vector<Eigen::Index> k_anchor{r.strides.front().begin};
  for (const auto& s : r.strides) k_anchor.push_back(s.end);
  std::vector<double> c(k_anchor.size(), 0.0);
  const auto& s0 = r.samples[static_cast<size_t>(k_anchor[0])];
  const double psiT0 = track.At(s0.t);
  const double psiF0 = HeadingOf(s0.q_w_b, heading_axis_b);
  double psiF = psiF0, psiF_prev = psiF0;
  for (size_t a = 1; a < k_anchor.size(); ++a) {
    const auto& s = r.samples[static_cast<size_t>(k_anchor[a])];
    const double y = HeadingOf(s.q_w_b, heading_axis_b);
    psiF += std::remainder(y - psiF_prev, 2.0 * M_PI);
    psiF_prev = y;
    c[a] = (track.At(s.t) - psiT0) - (psiF - psiF0);
  }
  // Correction per sample: 0 before the first anchor, linear between anchors, held after.
  auto correction = [&](Eigen::Index i) {
    if (i <= k_anchor.front()) return 0.0;
    if (i >= k_anchor.back()) return c.back();
    const size_t a = static_cast<size_t>(std::upper_bound(k_anchor.begin(), k_anchor.end(), i) - k_anchor.begin());
    const double u = double(i - k_anchor[a - 1]) / double(k_anchor[a] - k_anchor[a - 1]);
    return (1 - u) * c[a - 1] + u * c[a];
  };
  Eigen::Vector3d p_prev_in = r.samples[0].p_w, p_out = r.samples[0].p_w;
  for (Eigen::Index i = 0; i < n; ++i) {
    NavSample& s = r.samples[static_cast<size_t>(i)];
    const Eigen::AngleAxisd Rz(correction(i), Eigen::Vector3d::UnitZ());
    if (i > 0) p_out += Rz * (s.p_w - p_prev_in);
    p_prev_in = s.p_w;
    s.p_w = p_out;
    s.v_w = Rz * s.v_w;
    s.q_w_b = Eigen::Quaterniond(Rz) * s.q_w_b;
  }
  for (auto& st : r.strides) {
    const auto& b = r.samples[static_cast<size_t>(st.begin)];
    const auto& e = r.samples[static_cast<size_t>(st.end)];
    st.displacement_w = e.p_w - b.p_w;
    st.heading_change_rad =
        std::remainder(HeadingOf(e.q_w_b, heading_axis_b) - HeadingOf(b.q_w_b, heading_axis_b), 2.0 * M_PI);
  }
  return c.back();
}

}  // namespace vins::ins
