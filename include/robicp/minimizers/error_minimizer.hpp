#pragma once
// Stage 4: error minimizers solve for the motion that minimizes sum w e^2 (paper Eq. 3).
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "robicp/cloud.hpp"
#include "robicp/registry.hpp"

namespace robicp {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

// The valid matches of one iteration, as views (nothing copied).
struct MatchedPairs {
  const Matrix3Xf& reading;            // reading points, current estimate applied (reference frame)
  const Matrix3Xf& reference;          // reference points
  const Matrix3Xf* reference_normals;  // null when the reference has no normals
  const std::vector<int>& reading_ids;    // pair m: reading.col(reading_ids[m]) ...
  const std::vector<int>& reference_ids;  // ... matched to reference.col(reference_ids[m])
  const Eigen::ArrayXf& weights;          // w_m >= 0
};

// The step p -> delta * (scale * p), applied to the pairs' reading points. Rigid minimizers leave scale at exactly 1.
struct MinimizerResult {
  Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();  // apply as T <- delta * T
  double scale = 1;                                         // uniform scale (PointToPointSimilarityErrorMinimizer)
  bool degenerate = false;  // some direction is unobservable (plane, corridor, too few pairs)
  std::string degeneracy;   // which, in words
};

class ErrorMinimizer {
 public:
  virtual ~ErrorMinimizer() = default;
  virtual std::string name() const = 0;
  virtual bool needs_reference_normals() const { return false; }
  virtual MinimizerResult solve(const MatchedPairs& pairs) const = 0;
  // The covariance of `step` (solve's answer on these pairs) as an estimate, or none: only the *WithCov
  // minimizers give one. In the pairs' frame, of the left perturbation xi = (rx, ry, rz [rad], tx, ty, tz [m]):
  // true step = exp(xi) * step, rotating about the frame's origin. The ICP loop asks once, for its last step.
  virtual std::optional<Matrix6d> covariance(const MatchedPairs& /*pairs*/, const MinimizerResult& /*step*/) const {
    return std::nullopt;
  }
};

// Adds PointToPoint, PointToPlane, Identity, PointToPointSimilarity, PointToPointWithCov and
// PointToPlaneWithCov (libpointmatcher's names, with "ErrorMinimizer" appended) to the registry.
void register_error_minimizers(Registry<ErrorMinimizer>& registry);

}  // namespace robicp
