#include "robicp/datasets/perturbation.hpp"

#include <algorithm>
#include <cmath>

#include "robicp/util/random.hpp"

namespace robicp {

Eigen::Isometry3d random_perturbation(std::uint64_t seed, double max_translation, double max_angle_deg) {
  Rng rng(seed);
  Eigen::Vector3d t;
  do {  // rejection sampling: uniform in the unit ball
    t = Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  } while (t.squaredNorm() > 1.0);
  Eigen::Vector3d axis(rng.normal(), rng.normal(), rng.normal());  // isotropic direction
  axis.normalize();
  const double angle = rng.uniform(0, max_angle_deg) * M_PI / 180.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  T.translation() = t * max_translation;
  return T;
}

double translation_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.inverse() * b).translation().norm();
}

double rotation_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const double c = ((a.inverse() * b).linear().trace() - 1.0) / 2.0;
  return std::acos(std::clamp(c, -1.0, 1.0));
}

}  // namespace robicp
