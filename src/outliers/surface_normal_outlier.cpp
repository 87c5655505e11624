#include "robicp/outliers/surface_normal_outlier.hpp"

#include <cmath>

#include "outliers/filter_checks.hpp"

namespace robicp {

namespace {
constexpr const char* kName = "SurfaceNormalOutlierFilter";
constexpr double kMaxAngle = 3.1416;  // libpointmatcher's bound (pi, rounded up)
}  // namespace

SurfaceNormalOutlierFilter::SurfaceNormalOutlierFilter(double max_angle)
    : min_cos_(static_cast<float>(std::cos(max_angle))) {
  filter_checks::require(max_angle >= 0 && max_angle <= kMaxAngle, kName,
                         "parameter 'maxAngle' must be in [0, 3.1416]");
}

MatchNeeds SurfaceNormalOutlierFilter::match_needs() const {
  MatchNeeds n;
  n.reading_normals = n.reference_normals = true;
  return n;
}

void SurfaceNormalOutlierFilter::apply(const Eigen::ArrayXf& errors, OutlierState& state,
                                       Eigen::ArrayXf& weights) const {
  if (filter_checks::nothing_to_do(kName, errors, weights)) return;
  const MatchView& v = filter_checks::matches_of(kName, state, errors.size());
  if (!v.reading_normals || !v.reference_normals)
    throw Error(std::string(kName) + ": needs the normals of both clouds");
  const std::vector<int>& p = *v.reading_ids;
  const std::vector<int>& q = *v.reference_ids;
  for (Eigen::Index m = 0; m < errors.size(); ++m) {
    const auto a = v.reading_normals->col(p[m]);
    const auto b = v.reference_normals->col(q[m]);
    // cos = a.b / (|a| |b|) with one square root; a zero normal has cos 0, as libpointmatcher's normalized() gives.
    const float norms = std::sqrt(a.squaredNorm() * b.squaredNorm());
    const bool rejected = norms > 0 ? a.dot(b) < min_cos_ * norms : 0.f < min_cos_;
    weights[m] *= rejected ? 0.f : 1.f;
  }
}

ModuleSpec SurfaceNormalOutlierFilter::spec() {
  return {"SurfaceNormalOutlierFilter",
          "Hard rejection of matches whose reading and reference normals differ by more than maxAngle",
          {double_param("maxAngle", 1.57, "largest angle between the two unit normals (rad)", 0, kMaxAngle)}};
}

std::unique_ptr<OutlierFilter> SurfaceNormalOutlierFilter::create(const Params& p) {
  return std::make_unique<SurfaceNormalOutlierFilter>(p.get_double("maxAngle"));
}

}  // namespace robicp
