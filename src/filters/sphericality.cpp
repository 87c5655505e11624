#include "robicp/filters/sphericality.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "util/descriptors.hpp"

namespace robicp {

SphericalityValues SphericalityFilter::of(Eigen::Vector3f l) {
  std::sort(l.data(), l.data() + 3);
  constexpr float tiny = std::numeric_limits<float>::min();
  if (!(l[2] >= tiny) || l[1] < 0 || l[0] < 0) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    return {nan, nan, nan};
  }
  if (l[1] < tiny) return {0, 0, 0};
  // Kubelka et al. (JFR 2020) eq. 1, as libpointmatcher's Sphericality.cpp evaluates it.
  const float unstructured = l[0] / l[2];
  const float structured = (l[1] / l[2]) * (l[1] - l[0]) / std::sqrt(l[0] * l[0] + l[1] * l[1]);
  return {unstructured - structured, unstructured, structured};
}

void SphericalityFilter::apply(PointCloud& cloud, Rng& /*rng*/) const {
  const Eigen::MatrixXf& eig = require_descriptor(cloud, "eigValues", name(), 3);
  const Index n = cloud.size();
  Eigen::MatrixXf sph(1, n), unstructured(1, n), structured(1, n);
  for (Index i = 0; i < n; ++i) {
    const SphericalityValues v = of(eig.col(i));
    sph(0, i) = v.sphericality;
    unstructured(0, i) = v.unstructureness;
    structured(0, i) = v.structureness;
  }
  cloud.set_descriptor("sphericality", std::move(sph));
  if (keep_unstructureness_) cloud.set_descriptor("unstructureness", std::move(unstructured));
  if (keep_structureness_) cloud.set_descriptor("structureness", std::move(structured));
}

ModuleSpec SphericalityFilter::spec() {
  return {"SphericalityDataPointsFilter",
          "Sphericality in [-1, 1] of each point's neighbourhood (-1 plane, +1 uniform) from its eigValues",
          {bool_param("keepUnstructureness", false, "add 'unstructureness': smallest / largest eigenvalue"),
           bool_param("keepStructureness", false, "add 'structureness', the planar part subtracted from it")}};
}

std::unique_ptr<DataFilter> SphericalityFilter::create(const Params& p) {
  return std::make_unique<SphericalityFilter>(p.get_bool("keepUnstructureness"), p.get_bool("keepStructureness"));
}

}  // namespace robicp
