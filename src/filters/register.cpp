// register_data_filters: every stage-1 module, under libpointmatcher's name.
#include "robicp/filters/add_descriptor.hpp"
#include "robicp/filters/angle_limit.hpp"
#include "robicp/filters/covariance_sampling.hpp"
#include "robicp/filters/crop.hpp"
#include "robicp/filters/cut_at_descriptor_threshold.hpp"
#include "robicp/filters/data_filter.hpp"
#include "robicp/filters/distance_limit.hpp"
#include "robicp/filters/elipsoids.hpp"
#include "robicp/filters/fix_step_sampling.hpp"
#include "robicp/filters/gestalt.hpp"
#include "robicp/filters/incidence_angle.hpp"
#include "robicp/filters/max_density.hpp"
#include "robicp/filters/max_point_count.hpp"
#include "robicp/filters/max_quantile_on_axis.hpp"
#include "robicp/filters/normal_space.hpp"
#include "robicp/filters/octree_grid.hpp"
#include "robicp/filters/orientation.hpp"
#include "robicp/filters/random_sampling.hpp"
#include "robicp/filters/remove_sensor_bias.hpp"
#include "robicp/filters/saliency.hpp"
#include "robicp/filters/sampling_surface_normal.hpp"
#include "robicp/filters/shadow.hpp"
#include "robicp/filters/simple_sensor_noise.hpp"
#include "robicp/filters/spectral_decomposition.hpp"
#include "robicp/filters/sphericality.hpp"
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
  registry.add(SamplingSurfaceNormalFilter::spec(), SamplingSurfaceNormalFilter::create);
  registry.add(MaxQuantileOnAxisFilter::spec(), MaxQuantileOnAxisFilter::create);
  registry.add(MaxPointCountFilter::spec(), MaxPointCountFilter::create);
  registry.add(FixStepSamplingFilter::spec(), FixStepSamplingFilter::create);
  registry.add(DistanceLimitFilter::spec(), DistanceLimitFilter::create);
  registry.add(ShadowFilter::spec(), ShadowFilter::create);
  registry.add(SimpleSensorNoiseFilter::spec(), SimpleSensorNoiseFilter::create);
  registry.add(SphericalityFilter::spec(), SphericalityFilter::create);
  registry.add(ElipsoidsFilter::spec(), ElipsoidsFilter::create);
  registry.add(GestaltFilter::spec(), GestaltFilter::create);
  registry.add(SaliencyFilter::spec(), SaliencyFilter::create);
  registry.add(SpectralDecompositionFilter::spec(), SpectralDecompositionFilter::create);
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
