#pragma once
// SaliencyDataPointsFilter: tensor voting over each point's k nearest neighbours. Unit balls vote first; their
// stick and plate parts then vote again in closed form (Wu et al. 2016). Writes "surfaceness", "curveness",
// "pointness" (1 each), and optionally the normals and "tangents" (3), "labels" (1: 1 point, 2 curve,
// 3 surface) and the tensors "sticks" (4), "plates" (7), "balls" (1).
#include "robicp/filters/data_filter.hpp"

namespace robicp {

struct SaliencyOptions {
  int k = 50;          // neighbours, the point itself included
  float sigma = 0.2f;  // scale of the votes (m)
  bool keep_normals = true, keep_labels = true, keep_tensors = true;
};

class SaliencyFilter : public DataFilter {
 public:
  explicit SaliencyFilter(SaliencyOptions options = {}) : o_(options) {}
  static ModuleSpec spec();
  static std::unique_ptr<DataFilter> create(const Params& params);
  std::string name() const override { return "SaliencyDataPointsFilter"; }
  void apply(PointCloud& cloud, Rng& rng) const override;
  std::uint64_t working_bytes(Index points) const override {
    return (8 * static_cast<std::uint64_t>(o_.k) + 200) * static_cast<std::uint64_t>(points);
  }

 private:
  SaliencyOptions o_;
};

}  // namespace robicp
