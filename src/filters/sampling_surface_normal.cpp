#include "robicp/filters/sampling_surface_normal.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "box_split.hpp"
#include "pca.hpp"

namespace robicp {

namespace {

// The items [first, last) of one leaf box, and what their PCA gives.
struct Box {
  int first = 0, last = 0;
  int representative = 0;  // lowest column among the box's points
  bool fit = false;        // kept: narrow enough and, if eigen descriptors are asked for, a surface
  Eigen::Vector3f mean = Eigen::Vector3f::Zero();
  Pca pca;
  int size() const { return last - first; }
};

// The box's PCA (relative to its first point) and whether it is kept.
void analyse_box(const std::vector<BoxItem>& items, const SamplingSurfaceNormalOptions& o, Box& box) {
  const BoxItem* it = items.data() + box.first;
  const bool eigen = o.keep_normals || o.keep_eigen_values || o.keep_eigen_vectors;
  Eigen::Vector3f lo = it[0].p, hi = it[0].p;
  int rep = it[0].id;
  for (int j = 1; j < box.size(); ++j) {
    lo = lo.cwiseMin(it[j].p), hi = hi.cwiseMax(it[j].p);
    rep = std::min(rep, it[j].id);
  }
  box.representative = rep;
  box.pca = analyse_points([it](int j) { return it[j].p; }, box.size(), it[0].p, eigen ? Need::kEigen : Need::kDensity);
  box.mean = it[0].p + box.pca.mean_offset;
  box.fit = !((hi - lo).maxCoeff() > o.max_box_dim) && !(eigen && box.pca.degenerate);
}

// The descriptors the filter writes, one column per kept point, from its box.
struct NewDescriptors : PcaDescriptors<SamplingSurfaceNormalOptions> {
  using PcaDescriptors::PcaDescriptors;
  void write(Index col, const Box& box) {
    write_eigen(col, box.pca);
    // Without an eigen descriptor a flat box is kept, and its density may be infinite, as in libpointmatcher.
    if (o.keep_densities) densities(0, col) = sphere_density(box.size(), box.pca.radius);
  }
};

// samplingMethod 0: each point of a kept box survives with probability ratio, in column order (one draw per
// such point), with its own other descriptors and its box's new ones.
void sample_points(PointCloud& cloud, const std::vector<BoxItem>& items, const std::vector<Box>& boxes,
                   const SamplingSurfaceNormalOptions& o, Rng& rng) {
  std::vector<int> box_of(static_cast<size_t>(cloud.size()), -1);
  for (size_t b = 0; b < boxes.size(); ++b)
    if (boxes[b].fit)
      for (int j = boxes[b].first; j < boxes[b].last; ++j)
        box_of[static_cast<size_t>(items[static_cast<size_t>(j)].id)] = static_cast<int>(b);
  std::vector<Index> keep;
  keep.reserve(static_cast<size_t>(o.ratio * static_cast<double>(cloud.size())) + 16);
  for (Index i = 0; i < cloud.size(); ++i)
    if (box_of[static_cast<size_t>(i)] >= 0 && rng.uniform() < o.ratio) keep.push_back(i);
  NewDescriptors out(o, static_cast<Index>(keep.size()));
  for (size_t j = 0; j < keep.size(); ++j)
    out.write(static_cast<Index>(j), boxes[static_cast<size_t>(box_of[static_cast<size_t>(keep[j])])]);
  cloud.select(keep);
  out.move_into(cloud);
}

// Column `col` of `out`: the mean of `in` over the box's points, or the representative's column.
void merge_column(const Eigen::MatrixXf& in, const std::vector<BoxItem>& items, const Box& box, bool average,
                  Eigen::MatrixXf& out, Index col) {
  if (!average) {
    out.col(col) = in.col(box.representative);
    return;
  }
  out.col(col).setZero();
  for (int j = box.first; j < box.last; ++j) out.col(col) += in.col(items[static_cast<size_t>(j)].id);
  out.col(col) /= static_cast<float>(box.size());
}

// samplingMethod 1: one point per kept box, its mean, at the place of its lowest column; the other descriptors
// averaged over the box (averageExistingDescriptors) or taken from that point (libpointmatcher takes whichever
// point its partition put first).
void sample_boxes(PointCloud& cloud, const std::vector<BoxItem>& items, const std::vector<Box>& boxes,
                  const SamplingSurfaceNormalOptions& o) {
  std::vector<const Box*> kept;  // sorted by pointer: a box is too large to move around
  for (const Box& box : boxes)
    if (box.fit) kept.push_back(&box);
  std::sort(kept.begin(), kept.end(), [](const Box* a, const Box* b) { return a->representative < b->representative; });
  const Index m = static_cast<Index>(kept.size());
  const auto box = [&kept](Index b) -> const Box& { return *kept[static_cast<size_t>(b)]; };
  PointCloud out;
  out.points.resize(3, m);
  NewDescriptors made(o, m);
  for (Index b = 0; b < m; ++b) {
    out.points.col(b) = box(b).mean;
    made.write(b, box(b));
  }
  const bool avg = o.average_existing_descriptors;
  if (cloud.has_normals() && !o.keep_normals) {  // averaged as any descriptor: not re-normalised, as libpointmatcher
    Eigen::MatrixXf merged(3, m);
    for (Index b = 0; b < m; ++b) merge_column(cloud.normals, items, box(b), avg, merged, b);
    out.normals = merged;
  }
  for (const auto& [name, values] : cloud.descriptors) {
    Eigen::MatrixXf merged(values.rows(), m);
    for (Index b = 0; b < m; ++b) merge_column(values, items, box(b), avg, merged, b);
    out.descriptors[name] = std::move(merged);
  }
  made.move_into(out);
  cloud = std::move(out);
}

}  // namespace

SamplingSurfaceNormalFilter::SamplingSurfaceNormalFilter(SamplingSurfaceNormalOptions options) : o_(options) {
  o_.knn = std::max(1, o_.knn);  // a box of one point is never split
}

void SamplingSurfaceNormalFilter::apply(PointCloud& cloud, Rng& rng) const {
  if (cloud.empty()) return;
  // A non-finite point has no box and is dropped (libpointmatcher's split assumes none).
  std::vector<BoxItem> items = box_items(cloud.points, true);
  std::vector<Box> boxes;
  boxes.reserve(items.size() / static_cast<size_t>(std::max(1, o_.knn / 2)) + 2);
  split_boxes(items, o_.knn, [&boxes](int first, int last) {
    Box box;
    box.first = first, box.last = last;
    boxes.push_back(box);
  });
  for (Box& box : boxes) analyse_box(items, o_, box);
  if (o_.sampling_method == 0) sample_points(cloud, items, boxes, o_, rng);
  else sample_boxes(cloud, items, boxes, o_);
}

ModuleSpec SamplingSurfaceNormalFilter::spec() {
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::vector<ParamSpec> params = {
      double_param("ratio", 0.5, "samplingMethod 0: probability of keeping a point", 0.0000001, 1.0),
      int_param("knn", 7, "most points in a box, whose PCA gives their normal", 3, 2147483647),
      int_param("samplingMethod", 0, "0: keep each point with probability ratio; 1: one mean per box", 0, 1),
      double_param("maxBoxDim", inf, "boxes with a wider side are dropped (m)"),
      bool_param("averageExistingDescriptors", true,
                 "samplingMethod 1: average the other descriptors over the box (else keep one point's)")};
  for (ParamSpec& switch_param : pca_switch_params("points per m^3 of the box"))
    params.push_back(std::move(switch_param));
  return {"SamplingSurfaceNormalDataPointsFilter",
          "Subsampling and normals: splits space into boxes of at most knn points, a normal per box (PCA), then "
          "keeps points at random or one mean per box",
          std::move(params)};
}

std::unique_ptr<DataFilter> SamplingSurfaceNormalFilter::create(const Params& p) {
  SamplingSurfaceNormalOptions o;
  o.ratio = p.get_double("ratio");
  o.knn = static_cast<int>(p.get_int("knn"));
  o.sampling_method = static_cast<int>(p.get_int("samplingMethod"));
  o.max_box_dim = static_cast<float>(p.get_double("maxBoxDim"));
  o.average_existing_descriptors = p.get_bool("averageExistingDescriptors");
  read_pca_switches(p, o);
  return std::make_unique<SamplingSurfaceNormalFilter>(o);
}

}  // namespace robicp
