// The transformation checkers known to configurations and `robicp list`.
#include "robicp/checkers/bound_checker.hpp"
#include "robicp/checkers/counter_checker.hpp"
#include "robicp/checkers/differential_checker.hpp"
#include "robicp/checkers/error_change_checker.hpp"

namespace robicp {

void register_transformation_checkers(Registry<TransformationChecker>& registry) {
  registry.add(CounterTransformationChecker::spec(), CounterTransformationChecker::create);
  registry.add(DifferentialTransformationChecker::spec(), DifferentialTransformationChecker::create);
  registry.add(ErrorChangeTransformationChecker::spec(), ErrorChangeTransformationChecker::create);
  registry.add(BoundTransformationChecker::spec(), BoundTransformationChecker::create);
}

}  // namespace robicp
