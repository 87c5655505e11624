#include "robicp/filters/cut_at_descriptor_threshold.hpp"

#include <memory>

#include "keep_if.hpp"
#include "util/descriptors.hpp"

namespace robicp {

void CutAtDescriptorThresholdFilter::apply(PointCloud& cloud, Rng&) const {
  if (cloud.empty()) return;
  // libpointmatcher keeps normals among the descriptors: "normals" cuts on their x.
  const Eigen::MatrixXf values = descriptor_ == "normals" ? Eigen::MatrixXf(require_normals(cloud, name()).row(0))
                                                          : require_descriptor(cloud, descriptor_, name()).row(0);
  const float t = static_cast<float>(threshold_);  // compared in the descriptor's precision, as libpointmatcher
  if (cut_larger_) keep_if(cloud, [&](Index i) { return values(0, i) <= t; });
  else keep_if(cloud, [&](Index i) { return values(0, i) >= t; });
}

ModuleSpec CutAtDescriptorThresholdFilter::spec() {
  return {"CutAtDescriptorThresholdDataPointsFilter",
          "Subsampling: removes points whose descriptor descName (first row) is above (or below) threshold",
          {string_param("descName", "none", "descriptor to cut on (its first row)"),
           bool_param("useLargerThan", true, "1: remove values above threshold; 0: remove values below it"),
           double_param("threshold", 0, "value at which to cut (equal values are kept)")}};
}

std::unique_ptr<DataFilter> CutAtDescriptorThresholdFilter::create(const Params& p) {
  return std::make_unique<CutAtDescriptorThresholdFilter>(p.get_string("descName"), p.get_bool("useLargerThan"),
                                                          p.get_double("threshold"));
}

}  // namespace robicp
