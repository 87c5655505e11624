#include "robicp/filters/max_density.hpp"

#include <limits>
#include <memory>

#include "keep_if.hpp"
#include "util/descriptors.hpp"

namespace robicp {

MaxDensityFilter::MaxDensityFilter(double max_density) : max_density_(max_density) {}

void MaxDensityFilter::apply(PointCloud& cloud, Rng& rng) const {
  const Eigen::MatrixXf& density = require_descriptor(cloud, "densities", "MaxDensityDataPointsFilter", 1);
  keep_if(cloud, [&](Index i) { return keeps(density(0, i), rng); });
}

// libpointmatcher: a point denser than the cap survives with probability cap / density. Its saturation
// correction only acts when every density is equal (integer division), where it drops the whole cloud: left out.
bool MaxDensityFilter::keeps(float density, Rng& rng) const {
  const double d = density;
  return !(d > max_density_) || rng.uniform() < max_density_ / d;
}

ModuleSpec MaxDensityFilter::spec() {
  constexpr double inf = std::numeric_limits<double>::infinity();
  return {"MaxDensityDataPointsFilter",
          "Subsampling: keeps a point denser than maxDensity with probability maxDensity / density (needs densities)",
          {double_param("maxDensity", 10, "maximum density to keep (points per m^3)", 0, inf, true)}};
}

std::unique_ptr<DataFilter> MaxDensityFilter::create(const Params& p) {
  return std::make_unique<MaxDensityFilter>(p.get_double("maxDensity"));
}

}  // namespace robicp
