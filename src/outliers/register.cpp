// register_outlier_filters: every stage-3 module, under libpointmatcher's name.
#include "robicp/outliers/generic_descriptor.hpp"
#include "robicp/outliers/hard_filters.hpp"
#include "robicp/outliers/min_dist.hpp"
#include "robicp/outliers/outlier_filter.hpp"
#include "robicp/outliers/robust_filter.hpp"
#include "robicp/outliers/surface_normal_outlier.hpp"

namespace robicp {

void register_outlier_filters(Registry<OutlierFilter>& registry) {
  registry.add(NullOutlierFilter::spec(), NullOutlierFilter::create);
  registry.add(RobustOutlierFilter::spec(), RobustOutlierFilter::create);
  registry.add(MaxDistOutlierFilter::spec(), MaxDistOutlierFilter::create);
  registry.add(MedianDistOutlierFilter::spec(), MedianDistOutlierFilter::create);
  registry.add(TrimmedDistOutlierFilter::spec(), TrimmedDistOutlierFilter::create);
  registry.add(VarTrimmedDistOutlierFilter::spec(), VarTrimmedDistOutlierFilter::create);
  registry.add(MinDistOutlierFilter::spec(), MinDistOutlierFilter::create);
  registry.add(SurfaceNormalOutlierFilter::spec(), SurfaceNormalOutlierFilter::create);
  registry.add(GenericDescriptorOutlierFilter::spec(), GenericDescriptorOutlierFilter::create);
}

}  // namespace robicp
