#pragma once
// IdentityErrorMinimizer: the step is the identity (the estimate stays at the start; for testing a pipeline).
#include <memory>

#include "robicp/minimizers/error_minimizer.hpp"

namespace robicp {

class IdentityErrorMinimizer : public ErrorMinimizer {
 public:
  static ModuleSpec spec();
  static std::unique_ptr<ErrorMinimizer> create(const Params& params);

  std::string name() const override { return "IdentityErrorMinimizer"; }
  MinimizerResult solve(const MatchedPairs& pairs) const override;
};

}  // namespace robicp
