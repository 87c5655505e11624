// register_data_filters: every stage-1 module, under libpointmatcher's name.
#include "robicp/filters/add_descriptor.hpp"
#include "robicp/filters/angle_limit.hpp"
#include "robicp/filters/covariance_sampling.hpp"
#include "robicp/filters/crop.hpp"
#include "robicp/filters/cut_at_descriptor_threshold.hpp"
#include "robicp/filters/data_filter.hpp"
#include "robicp/filters/incidence_angle.hpp"
#include "robicp/filters/max_density.hpp"
#include "robicp/filters/normal_space.hpp"
#include "robicp/filters/octree_grid.hpp"
#include "robicp/filters/orientation.hpp"
#include "robicp/filters/random_sampling.hpp"
#include "robicp/filters/remove_sensor_bias.hpp"
#include "robicp/filters/surface_normal.hpp"
#include "robicp/filters/voxel_grid.hpp"

namespace robicp {

void register_data_filters(Registry<DataFilter>& registry) {
  registry.add(SurfaceNormalFilter::spec(), SurfaceNormalFilter::create);
  registry.add(MaxDensityFilter::spec(), MaxDensityFilter::create);
  registry.add(RandomSamplingFilter::spec(), RandomSamplingFilter::create);
  registry.add(VoxelGridFilter::spec(), VoxelGridFilter::create);
  registry.add(MaxDistFilter::spec(), MaxDistFilter::create);
  registry.add(MinDistFilter::spec(), MinDistFilter::create);
  registry.add(BoundingBoxFilter::spec(), BoundingBoxFilter::create);
  registry.add(RemoveNaNFilter::spec(), RemoveNaNFilter::create);
  registry.add(ObservationDirectionFilter::spec(), ObservationDirectionFilter::create);
  registry.add(OrientNormalsFilter::spec(), OrientNormalsFilter::create);
  registry.add(IdentityFilter::spec(), IdentityFilter::create);
  registry.add(OctreeGridFilter::spec(), OctreeGridFilter::create);
  registry.add(NormalSpaceFilter::spec(), NormalSpaceFilter::create);
  registry.add(CovarianceSamplingFilter::spec(), CovarianceSamplingFilter::create);
  registry.add(IncidenceAngleFilter::spec(), IncidenceAngleFilter::create);
  registry.add(CutAtDescriptorThresholdFilter::spec(), CutAtDescriptorThresholdFilter::create);
  registry.add(AddDescriptorFilter::spec(), AddDescriptorFilter::create);
  registry.add(RemoveSensorBiasFilter::spec(), RemoveSensorBiasFilter::create);
  registry.add(AngleLimitFilter::spec(), AngleLimitFilter::create);
}

}  // namespace robicp
