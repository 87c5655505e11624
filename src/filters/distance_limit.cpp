#include "robicp/filters/distance_limit.hpp"

#include <limits>
#include <memory>

#include "robicp/filters/crop.hpp"

namespace robicp {

// libpointmatcher's tests are MinDist's (keep |p| > |dist| or p[dim] > dist) and MaxDist's (keep < ) exactly.
DistanceLimitFilter::DistanceLimitFilter(int dim, double dist, bool remove_inside) {
  if (remove_inside) crop_ = std::make_unique<MinDistFilter>(dim, dist);
  else crop_ = std::make_unique<MaxDistFilter>(dim, dist);
}

ModuleSpec DistanceLimitFilter::spec() {
  constexpr double inf = std::numeric_limits<double>::infinity();
  return {"DistanceLimitDataPointsFilter",
          "Subsampling: removes the points nearer (or farther) than dist from the origin (dim -1) or on axis dim",
          {int_param("dim", -1, "axis: x 0, y 1, z 2, or -1 for the distance to the origin", -1, 2),
           double_param("dist", 1, "distance limit (m; its absolute value for dim -1)", -inf, inf),
           bool_param("removeInside", true, "remove the points below the limit (1) or beyond it (0)")}};
}

std::unique_ptr<DataFilter> DistanceLimitFilter::create(const Params& p) {
  return std::make_unique<DistanceLimitFilter>(static_cast<int>(p.get_int("dim")), p.get_double("dist"),
                                               p.get_bool("removeInside"));
}

}  // namespace robicp
