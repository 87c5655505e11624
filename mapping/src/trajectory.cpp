#include "robicp/mapping/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "robicp/error.hpp"

namespace robicp::mapping {

namespace {
double angle_deg(const Eigen::Matrix3d& R) {
  return std::acos(std::clamp((R.trace() - 1) / 2, -1.0, 1.0)) * 180 / M_PI;
}

void check_counts(size_t estimated, size_t reference) {
  if (estimated != reference || reference < 2)
    throw Error("trajectory evaluation: " + std::to_string(estimated) + " estimated and " + std::to_string(reference) +
                " reference poses; expected the same number, at least 2");
}

// Distance travelled along the poses up to each of them.
std::vector<double> distances(const std::vector<Eigen::Isometry3d>& poses) {
  std::vector<double> along(poses.size(), 0.0);
  for (size_t i = 1; i < poses.size(); ++i) along[i] = along[i - 1] + (poses[i].translation() - poses[i - 1].translation()).norm();
  return along;
}

// The first pose past `length` m beyond pose `first`, or none (KITTI devkit's lastFrameFromSegmentLength).
std::optional<size_t> segment_end(const std::vector<double>& along, size_t first, double length) {
  for (size_t j = first; j < along.size(); ++j)
    if (along[j] > along[first] + length) return j;
  return std::nullopt;
}
}  // namespace

// KITTI odometry devkit, evaluate_odometry.cpp (calcSequenceErrors): lengths 100..800 m, a start every step frames.
KittiError evaluate_kitti(const std::vector<Eigen::Isometry3d>& est, const std::vector<Eigen::Isometry3d>& ref, int step) {
  check_counts(est.size(), ref.size());
  if (step < 1) throw Error("KITTI evaluation: step " + std::to_string(step) + "; expected at least 1");
  const std::vector<double> along = distances(ref);
  KittiError e;
  double t_sum = 0, r_sum = 0;
  for (size_t i = 0; i < ref.size(); i += static_cast<size_t>(step))
    for (double length = 100; length <= 800; length += 100) {
      const std::optional<size_t> j = segment_end(along, i, length);
      if (!j) continue;
      const Eigen::Isometry3d d = (ref[i].inverse() * ref[*j]).inverse() * (est[i].inverse() * est[*j]);
      t_sum += 100 * d.translation().norm() / length;
      r_sum += angle_deg(d.linear()) / length;
      ++e.segments;
    }
  if (e.segments > 0) {
    e.translation_percent = t_sum / e.segments;
    e.rotation_deg_per_m = r_sum / e.segments;
  }
  return e;
}

TrajectoryError evaluate(const std::vector<Eigen::Isometry3d>& est_in, const std::vector<Eigen::Isometry3d>& ref,
                         double segment) {
  check_counts(est_in.size(), ref.size());
  const Eigen::Isometry3d align = ref.front() * est_in.front().inverse();
  std::vector<Eigen::Isometry3d> est;
  for (const auto& T : est_in) est.push_back(align * T);

  TrajectoryError e;
  e.segment = segment;
  const std::vector<double> along = distances(ref);
  e.length = along.back();
  const Eigen::Isometry3d end = ref.back().inverse() * est.back();
  e.end_translation = (est.back().translation() - ref.back().translation()).norm();
  e.end_rotation_deg = angle_deg(end.linear());

  double t_sum = 0, r_sum = 0;
  for (size_t i = 0, j = 0; i < ref.size(); ++i) {
    j = std::max(j, i);
    while (j < ref.size() && along[j] - along[i] < segment) ++j;
    if (j == ref.size()) break;
    const double travelled = along[j] - along[i];
    const Eigen::Isometry3d d = (ref[i].inverse() * ref[j]).inverse() * (est[i].inverse() * est[j]);
    t_sum += 100 * d.translation().norm() / travelled;
    r_sum += angle_deg(d.linear()) / travelled;
    ++e.segments;
  }
  if (e.segments > 0) {
    e.rpe_translation_percent = t_sum / e.segments;
    e.rpe_rotation_deg_per_m = r_sum / e.segments;
  }
  e.kitti = evaluate_kitti(est, ref);
  return e;
}

}  // namespace robicp::mapping
