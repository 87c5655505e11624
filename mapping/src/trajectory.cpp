#include "robicp/mapping/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "robicp/error.hpp"

namespace robicp::mapping {

namespace {
double angle_deg(const Eigen::Matrix3d& R) {
  return std::acos(std::clamp((R.trace() - 1) / 2, -1.0, 1.0)) * 180 / M_PI;
}
}  // namespace

TrajectoryError evaluate(const std::vector<Eigen::Isometry3d>& est_in, const std::vector<Eigen::Isometry3d>& ref,
                         double segment) {
  if (est_in.size() != ref.size() || ref.size() < 2)
    throw Error("trajectory evaluation: " + std::to_string(est_in.size()) + " estimated and " + std::to_string(ref.size()) +
                " reference poses; expected the same number, at least 2");
  const Eigen::Isometry3d align = ref.front() * est_in.front().inverse();
  std::vector<Eigen::Isometry3d> est;
  for (const auto& T : est_in) est.push_back(align * T);

  TrajectoryError e;
  e.segment = segment;
  std::vector<double> along(ref.size(), 0.0);  // distance travelled up to each pose
  for (size_t i = 1; i < ref.size(); ++i) along[i] = along[i - 1] + (ref[i].translation() - ref[i - 1].translation()).norm();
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
  return e;
}

}  // namespace robicp::mapping
