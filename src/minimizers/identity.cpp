// IdentityErrorMinimizer: no motion, whatever the pairs (libpointmatcher's Identity error minimizer).
#include "robicp/minimizers/identity.hpp"

namespace robicp {

ModuleSpec IdentityErrorMinimizer::spec() {
  return {"IdentityErrorMinimizer", "The step is the identity: the transform stays at the initial guess", {}};
}

std::unique_ptr<ErrorMinimizer> IdentityErrorMinimizer::create(const Params&) {
  return std::make_unique<IdentityErrorMinimizer>();
}

MinimizerResult IdentityErrorMinimizer::solve(const MatchedPairs&) const { return {}; }

}  // namespace robicp
