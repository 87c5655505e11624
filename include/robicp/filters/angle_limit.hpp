#pragma once
// AngleLimitDataPointsFilter: removes the points inside (removeInside) or outside a spherical wedge
// phiMin <= phi <= phiMax, thetaMin <= theta <= thetaMax (degrees; physics convention: theta the polar angle
// from +z in [0, 180], phi the azimuth from +x in [-180, 180], positive towards +y).
#include "robicp/filters/data_filter.hpp"

namespace robicp {

struct AngleWedge {
  double phi_min, phi_max, theta_min, theta_max;  // degrees
};

class AngleLimitFilter : public DataFilter {
 public:
  AngleLimitFilter(AngleWedge wedge, bool remove_inside = true) : w_(wedge), remove_inside_(remove_inside) {}
  static ModuleSpec spec();
  static std::unique_ptr<DataFilter> create(const Params& params);
  std::string name() const override { return "AngleLimitDataPointsFilter"; }
  void apply(PointCloud& cloud, Rng& rng) const override;

 private:
  AngleWedge w_;
  bool remove_inside_;
};

}  // namespace robicp
