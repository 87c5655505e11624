// The error minimizers known to configurations and `robicp list`.
#include "robicp/minimizers/error_minimizer.hpp"
#include "robicp/minimizers/identity.hpp"
#include "robicp/minimizers/point_to_plane.hpp"
#include "robicp/minimizers/point_to_plane_with_cov.hpp"
#include "robicp/minimizers/point_to_point.hpp"
#include "robicp/minimizers/point_to_point_similarity.hpp"
#include "robicp/minimizers/point_to_point_with_cov.hpp"

namespace robicp {

void register_error_minimizers(Registry<ErrorMinimizer>& registry) {
  registry.add(PointToPointErrorMinimizer::spec(), PointToPointErrorMinimizer::create);
  registry.add(PointToPlaneErrorMinimizer::spec(), PointToPlaneErrorMinimizer::create);
  registry.add(IdentityErrorMinimizer::spec(), IdentityErrorMinimizer::create);
  registry.add(PointToPointSimilarityErrorMinimizer::spec(), PointToPointSimilarityErrorMinimizer::create);
  registry.add(PointToPointWithCovErrorMinimizer::spec(), PointToPointWithCovErrorMinimizer::create);
  registry.add(PointToPlaneWithCovErrorMinimizer::spec(), PointToPlaneWithCovErrorMinimizer::create);
}

}  // namespace robicp
