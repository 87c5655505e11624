#include "robicp/filters/max_quantile_on_axis.hpp"

#include <algorithm>
#include <memory>
#include <vector>

#include "keep_if.hpp"

namespace robicp {

MaxQuantileOnAxisFilter::MaxQuantileOnAxisFilter(int dim, double ratio, bool remove_beyond)
    : dim_(dim), ratio_(ratio), remove_beyond_(remove_beyond) {}

// libpointmatcher: with n points, removeBeyond keeps p < v[floor(n ratio)] (so at most floor(n ratio) points),
// otherwise p > v[n - floor(n (1 - ratio))], v sorted ascending. libpointmatcher reads the second rank after a
// selection made for the first, which is the sorted value only where the two ranks agree; here it is always it.
void MaxQuantileOnAxisFilter::apply(PointCloud& cloud, Rng&) const {
  const Index n = cloud.size();
  if (n == 0) return;
  const auto row = cloud.points.row(dim_);
  std::vector<float> v;
  v.reserve(static_cast<size_t>(n));
  for (Index i = 0; i < n; ++i) v.push_back(row(i));
  const double nd = static_cast<double>(n);
  const Index rank = remove_beyond_ ? static_cast<Index>(nd * ratio_) : n - static_cast<Index>(nd * (1 - ratio_));
  const size_t at = static_cast<size_t>(std::min(rank, n - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(at), v.end());
  const float limit = v[at];
  if (remove_beyond_) keep_if(cloud, [&](Index i) { return row(i) < limit; });
  else keep_if(cloud, [&](Index i) { return row(i) > limit; });
}

ModuleSpec MaxQuantileOnAxisFilter::spec() {
  return {
      "MaxQuantileOnAxisDataPointsFilter",
      "Subsampling: removes the points beyond (or under) a quantile of one coordinate",
      {int_param("dim", 0, "axis: x 0, y 1, z 2", 0, 2),
       double_param("ratio", 0.5, "quantile beyond which (or under which) points are removed", 0.0000001, 0.9999999),
       bool_param("removeBeyond", true, "remove the points beyond the quantile (1) or under it (0)")}};
}

std::unique_ptr<DataFilter> MaxQuantileOnAxisFilter::create(const Params& p) {
  return std::make_unique<MaxQuantileOnAxisFilter>(static_cast<int>(p.get_int("dim")), p.get_double("ratio"),
                                                   p.get_bool("removeBeyond"));
}

}  // namespace robicp
