#include "robicp/mapping/mapper.hpp"

#include <chrono>
#include <cmath>

#include "robicp/error.hpp"
#include "robicp/mapping/deskew.hpp"
#include "robicp/util/random.hpp"

namespace robicp::mapping {

namespace {
using Clock = std::chrono::steady_clock;

// Rounding in a product of rotations compounds when the product feeds the next prediction (the constant-
// velocity prior squares the last pose's error every scan): keep every pose exactly rigid.
Eigen::Isometry3d rigid(Eigen::Isometry3d T) {
  T.linear() = Eigen::Quaterniond(T.linear()).normalized().toRotationMatrix();
  return T;
}

PointCloud for_map(const Pipeline& p, PointCloud scan, std::uint64_t seed) {
  Rng rng(seed);
  apply_filters(p.reference_filters, scan, rng);
  if (!scan.has_normals())
    throw Error("map: the reference filters give no normals; add SurfaceNormalDataPointsFilter (keepNormals: 1)");
  return scan;
}
}  // namespace

Mapper::Mapper(Pipeline pipeline, MapperOptions options)
    : icp_(std::move(pipeline)), options_(options), map_(options.window, derive_seed(options.seed, 7)) {
  icp_.set_threads(options.threads);
  if (options_.gate) gate_.emplace(*options_.gate);
}

// The scan with its sweep's motion undone, when it has per-point times and two poses give a motion.
PointCloud Mapper::motion_compensated(const PointCloud& scan, ScanRecord& r) const {
  const size_t n = records_.size();
  const std::string field = options_.deskew ? time_descriptor(scan) : "";
  if (field.empty() || n < 2) return scan;
  PointCloud out = scan;
  deskew(out, field, records_[n - 2].pose.inverse() * records_[n - 1].pose);
  r.deskewed = true;
  return out;
}

Eigen::Isometry3d Mapper::predict() const {
  const size_t n = records_.size();
  if (n == 0) return Eigen::Isometry3d::Identity();
  if (n == 1) return records_.back().pose;
  const Eigen::Isometry3d& a = records_[n - 2].pose;
  const Eigen::Isometry3d& b = records_[n - 1].pose;
  Eigen::Isometry3d motion = a.inverse() * b;  // the last motion, in the scanner's frame, again
  const double step = motion.translation().norm();
  if (step > options_.max_speed_m) motion.translation() *= options_.max_speed_m / step;
  return rigid(b * rigid(motion));
}

Eigen::Isometry3d Mapper::predict(const Eigen::Isometry3d& odo_prev, const Eigen::Isometry3d& odo_cur) const {
  if (records_.empty()) return odo_cur;
  return rigid(records_.back().pose * rigid(odo_prev.inverse() * odo_cur));
}

// The scan's registration, recorded when it is MapperOptions::trace_scan.
Result Mapper::align(const PointCloud& reading, const Reference& reference, const ScanRecord& r) {
  if (r.index != options_.trace_scan) return icp_.align(reading, reference, r.prior);
  TracedScan t;
  t.index = r.index;
  t.prior = r.prior;
  t.map_points = map_.cloud().points;
  const IterationObserver observer = t.trace.observer();
  t.result = icp_.align(reading, reference, r.prior, nullptr, &observer);
  traced_ = std::move(t);
  return traced_->result;
}

std::shared_ptr<const Reference> Mapper::voxel_reference() {
  LocalMap::Centred map = map_.centred();
  return icp_.reference_of(std::move(map.cloud), map.origin, std::move(map.search));
}

const ScanRecord& Mapper::add(const PointCloud& scan, const Eigen::Isometry3d& prior) {
  const auto t0 = Clock::now();
  ScanRecord r;
  r.index = static_cast<int>(records_.size());
  r.prior = rigid(prior);
  r.pose = r.prior;
  const std::uint64_t seed = derive_seed(options_.seed, static_cast<std::uint64_t>(r.index));
  const PointCloud compensated = motion_compensated(scan, r);
  const PointCloud reading = icp_.filter_reading(compensated, derive_seed(seed, 2));
  PointCloud map_part = reading.has_normals() ? reading : for_map(icp_.pipeline(), compensated, derive_seed(seed, 1));
  if (map_.empty()) {
    r.status = "first";
  } else {
    if (gate_) icp_.set_max_distance(r.gate = gate_->distance());
    const bool voxels = options_.search == MapSearch::Voxels || (options_.search == MapSearch::Auto && map_.size() > kVoxelSearchAbove);
    const auto reference = voxels ? voxel_reference() : icp_.index_reference(map_.cloud());
    const Result res = align(reading, *reference, r);
    r.iterations = res.iterations;
    r.status = to_string(res.status);
    r.degenerate = res.degenerate;
    r.message = res.message;
    r.reading_points = reading.size();
    r.map_points = map_.size();
    const Eigen::Isometry3d correction = r.prior.inverse() * res.transform;
    const double moved = correction.translation().norm(), turned = Eigen::AngleAxisd(correction.linear()).angle() * 180 / M_PI;
    if (res.ok() && (!(moved <= options_.max_correction_m) || !(turned <= options_.max_correction_deg))) {
      r.status = "rejected";
      r.message = "moved " + std::to_string(moved) + " m, " + std::to_string(turned) + " deg from the prior";
    } else if (res.ok()) {
      r.pose = rigid(res.transform);
      if (gate_) gate_->update(r.prior, r.pose);
    }
  }
  if (r.status != "failed" && r.status != "rejected") {
    map_part.transform(r.pose);
    map_.add(map_part, r.pose);
  }
  r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  records_.push_back(r);
  return records_.back();
}

}  // namespace robicp::mapping
