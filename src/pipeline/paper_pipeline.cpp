// A pipeline with the outlier stage of one of the paper's Table III filters (apart from presets.cpp, which
// needs no registry).
#include <cmath>

#include "robicp/pipeline/config.hpp"
#include "robicp/pipeline/presets.hpp"

namespace robicp {

Pipeline paper_pipeline(Pipeline base, const std::string& name, double parameter) {
  if (std::isnan(parameter)) parameter = paper_parameter(name);
  const PaperFilter f = paper_filter(name, std::isnan(parameter) ? 1.0 : parameter);  // 1: ignored (L1, L2)
  base.outlier_filters = {registries().outlier_filters.create(f.module, f.params)};
  return base;
}

}  // namespace robicp
