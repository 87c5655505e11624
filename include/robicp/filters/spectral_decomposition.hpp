#pragma once
// SpectralDecompositionDataPointsFilter (Labussiere et al. 2020): tensor voting gives each point's saliencies;
// points of an over-dense primitive (point, curve or surface, compared with the vote a uniform distribution of
// scale `radius` would give) are thinned at random, and the vote is repeated until fewer than 5 points go or
// itMax rounds are done. A last vote from the stick and plate tokens labels the points and drops those below
// 10 % of their primitive's saliency range. Writes "surfaceness", "curveness", "pointness", and optionally the
// normals and "tangents", "labels", "lambda1..3" (the tensor's |eigenvalues|) and "sticks", "plates", "balls".
#include "robicp/filters/data_filter.hpp"

namespace robicp {

struct SpectralDecompositionOptions {
  int k = 50;           // neighbours, the point itself included
  float sigma = 0.2f;   // scale of the votes
  float radius = 0.4f;  // scale of the uniform distribution the densities are compared with
  int it_max = 10;      // most thinning rounds
  bool keep_normals = true, keep_labels = true, keep_lambdas = true, keep_tensors = true;
};

class SpectralDecompositionFilter : public DataFilter {
 public:
  explicit SpectralDecompositionFilter(SpectralDecompositionOptions options = {}) : o_(options) {}
  static ModuleSpec spec();
  static std::unique_ptr<DataFilter> create(const Params& params);
  std::string name() const override { return "SpectralDecompositionDataPointsFilter"; }
  void apply(PointCloud& cloud, Rng& rng) const override;
  std::uint64_t working_bytes(Index points) const override {
    return (8 * static_cast<std::uint64_t>(o_.k) + 250) * static_cast<std::uint64_t>(points);
  }
  // Mean of the decay exp(-d^2 / sigma) over a uniform segment (dim 1), disc (2) or ball (3) of this radius.
  static double expected_decay(int dim, double sigma, double radius);

 private:
  SpectralDecompositionOptions o_;
};

}  // namespace robicp
