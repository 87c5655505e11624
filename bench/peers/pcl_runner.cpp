// PCL 1.13: IterativeClosestPointWithNormals (point-to-plane, linear least squares) with each
// correspondence rejector; normals (NormalEstimation, KSearch) on the reference only.
#include <pcl/features/normal_3d.h>
#include <pcl/filters/filter.h>
#include <pcl/registration/correspondence_rejection_distance.h>
#include <pcl/registration/correspondence_rejection_median_distance.h>
#include <pcl/registration/correspondence_rejection_trimmed.h>
#include <pcl/registration/correspondence_rejection_var_trimmed.h>
#include <pcl/registration/icp.h>
#include <pcl/search/kdtree.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "peers.hpp"

namespace peers {

namespace {
using Point = pcl::PointNormal;
using Cloud = pcl::PointCloud<Point>;
namespace preg = pcl::registration;

// Reading points with zero normals: point-to-plane (non-symmetric) uses only the reference's normals.
Cloud::Ptr to_pcl(const robicp::Matrix3Xf& points) {
  Cloud::Ptr c(new Cloud);
  c->resize(static_cast<size_t>(points.cols()));
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    Point& p = (*c)[static_cast<size_t>(i)];
    p.getVector3fMap() = points.col(i);
    p.getNormalVector3fMap().setZero();
  }
  return c;
}

// Reference points with the given normals.
Cloud::Ptr with_normals(const robicp::Matrix3Xf& points, const robicp::Matrix3Xf& normals) {
  Cloud::Ptr c = to_pcl(points);
  for (Eigen::Index i = 0; i < points.cols(); ++i) (*c)[static_cast<size_t>(i)].getNormalVector3fMap() = normals.col(i);
  return c;
}

// Reference points with their knn normals; points whose normal is undefined are dropped.
Cloud::Ptr with_normals(const robicp::Matrix3Xf& points, int knn) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr xyz(new pcl::PointCloud<pcl::PointXYZ>);
  for (Eigen::Index i = 0; i < points.cols(); ++i) xyz->push_back({points(0, i), points(1, i), points(2, i)});
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(xyz);
  ne.setSearchMethod(pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
  ne.setKSearch(knn);
  pcl::PointCloud<pcl::Normal> normals;
  ne.compute(normals);
  Cloud::Ptr all(new Cloud), kept(new Cloud);
  pcl::concatenateFields(*xyz, normals, *all);
  pcl::Indices unused;
  pcl::removeNaNNormalsFromPointCloud(*all, *kept, unused);
  return kept;
}

// PCL's ICP keeps its iteration count protected.
class CountingIcp : public pcl::IterativeClosestPointWithNormals<Point, Point> {
 public:
  int iterations() const { return nr_iterations_; }
};

struct Rejector {
  const char* family;
  std::string settings;
  preg::CorrespondenceRejector::Ptr rejector;  // null: none
};

std::vector<Rejector> rejectors() {
  auto dist = std::make_shared<preg::CorrespondenceRejectorDistance>();
  dist->setMaximumDistance(0.40);  // the paper's Max. Dist.
  auto median = std::make_shared<preg::CorrespondenceRejectorMedianDistance>();
  median->setMedianFactor(1.0);    // keep matches <= the median distance, like robicp's Median (trim 0.5)
  auto trim = std::make_shared<preg::CorrespondenceRejectorTrimmed>();
  trim->setOverlapRatio(0.68f);    // the paper's Trim
  auto var = std::make_shared<preg::CorrespondenceRejectorVarTrimmed>();
  var->setMinRatio(0.4);           // the paper's bounds; PCL's lambda is fixed at 0.95 (paper: 1.91)
  var->setMaxRatio(1.0);
  return {{"L2", "no rejector", nullptr},
          {"Max. Dist.", "RejectorDistance 0.40 m", dist},
          {"Trim", "RejectorTrimmed ratio 0.68", trim},
          {"Var. Trim.", "RejectorVarTrimmed 0.4-1.0 (lambda 0.95 fixed)", var},
          {"Median", "RejectorMedianDistance factor 1", median}};
}

class PclPeer : public Peer {
 public:
  explicit PclPeer(const PeerSettings& s) : s_(s), rejectors_(rejectors()) {
    char corr[64];
    std::snprintf(corr, sizeof corr, ", max corr %.2f m", s.max_correspondence);
    for (const Rejector& r : rejectors_) methods_.push_back({r.family, "pcl", r.settings + corr + ", point-to-plane"});
    icp_.setMaxCorrespondenceDistance(s.max_correspondence);
    icp_.setMaximumIterations(s.max_iterations);
    // PCL compares the squared translation step with transformation_epsilon, and cos(rotation step) with
    // the rotation epsilon: the steps robicp matched's Differential checker gets (without its smoothing).
    icp_.setTransformationEpsilon(s.min_diff_translation * s.min_diff_translation);
    icp_.setTransformationRotationEpsilon(std::cos(s.min_diff_rotation));
  }
  const std::vector<Method>& methods() const override { return methods_; }

  void set_reference(const robicp::Matrix3Xf& reference, const robicp::Matrix3Xf* normals) override {
    target_ = normals ? with_normals(reference, *normals) : with_normals(reference, s_.normals_knn);
    icp_.setInputTarget(target_);
    // The target tree is built here, once per pair, and reused by every align (not timed, like robicp's).
    pcl::search::KdTree<Point>::Ptr tree(new pcl::search::KdTree<Point>);
    tree->setInputCloud(target_);
    icp_.setSearchMethodTarget(tree, true);
  }

  Outcome align(size_t method, const robicp::Matrix3Xf& reading, const Eigen::Isometry3d& initial) override {
    const Cloud::Ptr source = to_pcl(reading);
    icp_.clearCorrespondenceRejectors();
    if (rejectors_.at(method).rejector) icp_.addCorrespondenceRejector(rejectors_[method].rejector);
    icp_.setInputSource(source);
    Cloud aligned;
    const Eigen::Matrix4f guess = initial.matrix().cast<float>();
    const auto t0 = std::chrono::steady_clock::now();
    icp_.align(aligned, guess);
    const auto t1 = std::chrono::steady_clock::now();
    Outcome o;
    o.transform.matrix() = icp_.getFinalTransformation().cast<double>();
    o.seconds = std::chrono::duration<double>(t1 - t0).count();
    o.iterations = icp_.iterations();
    return o;
  }

  std::vector<std::string> unmatched() const override {
    return {"pcl: 1 nearest neighbour per point, matches beyond the max corr distance dropped (robicp matched: "
            "the same; paper: 3 neighbours, no gate)",
            "pcl: stops when one step is below robicp's minDiffTransErr and minDiffRotErr (robicp averages 3 "
            "steps), or on a relative MSE change < 1e-5 (PCL default)",
            "pcl: float registration (Matrix4f); point-to-plane LLS (small-angle linearisation)",
            "pcl: RejectorVarTrimmed has a fixed lambda 0.95 (robicp Var. Trim.: lambda 1.91)",
            "pcl: reference points whose normal is undefined (NaN) are dropped",
            "pcl: no M-estimator weights in ICP: only hard rejectors (no L1/Huber/Cauchy/GM/Tukey rows)"};
  }

 private:
  PeerSettings s_;
  std::vector<Rejector> rejectors_;
  std::vector<Method> methods_;
  Cloud::Ptr target_;
  CountingIcp icp_;
};
}  // namespace

std::unique_ptr<Peer> make_pcl_peer(const PeerSettings& settings) { return std::make_unique<PclPeer>(settings); }

}  // namespace peers
