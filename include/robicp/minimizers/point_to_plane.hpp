#pragma once
// PointToPlaneErrorMinimizer: linearised point-to-plane ICP step (Chen & Medioni 1992), degeneracy-aware.
#include <memory>

#include "robicp/minimizers/error_minimizer.hpp"

namespace robicp {

class PointToPlaneErrorMinimizer : public ErrorMinimizer {
 public:
  // force2D: x, y, yaw only (libpointmatcher). force4DOF: x, y, z, yaw. Exclusive.
  PointToPlaneErrorMinimizer(bool force2D, bool force4DOF, double degeneracy_threshold);
  static ModuleSpec spec();
  static std::unique_ptr<ErrorMinimizer> create(const Params& params);

  std::string name() const override { return "PointToPlaneErrorMinimizer"; }
  bool needs_reference_normals() const override { return true; }
  // Throws robicp::Error if pairs.reference_normals is null.
  MinimizerResult solve(const MatchedPairs& pairs) const override;

 private:
  bool force2D_, force4DOF_;
  double threshold_;
};

}  // namespace robicp
