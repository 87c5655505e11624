// small_gicp: Registration<PointToPlaneICPFactor> (its PLANE_ICP), plain and with its Huber and Cauchy kernels;
// its kd-tree and normals (knn 20) on the reference, built once per pair; no downsampling.
#include <small_gicp/ann/kdtree_omp.hpp>
#include <small_gicp/factors/plane_icp_factor.hpp>
#include <small_gicp/factors/robust_kernel.hpp>
#include <small_gicp/points/point_cloud.hpp>
#include <small_gicp/registration/reduction.hpp>
#include <small_gicp/registration/reduction_omp.hpp>
#include <small_gicp/registration/registration.hpp>
#include <small_gicp/util/normal_estimation_omp.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <type_traits>

#include "peers.hpp"

namespace peers {

namespace sg = small_gicp;

namespace {
using Tree = sg::KdTree<sg::PointCloud>;
using HuberFactor = sg::RobustFactor<sg::Huber, sg::PointToPlaneICPFactor>;
using CauchyFactor = sg::RobustFactor<sg::Cauchy, sg::PointToPlaneICPFactor>;

// small_gicp's kernels take e = sqrt(0.5 r^2) = |r| / sqrt 2 (plane_icp_factor.hpp, robust_kernel.hpp): these
// widths give Open3D's weights for the same k (Huber k = 0.1: c = k / sqrt 2; Cauchy k = 0.20: c = k^2 / 2).
const double kHuberWidth = 0.1 / std::sqrt(2.0), kCauchyWidth = 0.20 * 0.20 / 2;
constexpr double kMaxDist = 0.40;

enum class Kernel { None, Huber, Cauchy };

struct Row {
  const char* family;
  Kernel kernel;
  std::string settings;
  double max_correspondence;  // < 0: the shared setting
};

std::vector<Row> rows() {
  return {{"L2", Kernel::None, "PLANE_ICP", -1},
          {"Huber", Kernel::Huber, "PLANE_ICP + Huber c=0.071 (Open3D's k=0.1)", -1},
          {"Cauchy", Kernel::Cauchy, "PLANE_ICP + Cauchy c=0.02 (Open3D's k=0.20)", -1},
          {"Max. Dist.", Kernel::None, "PLANE_ICP", kMaxDist}};
}

std::shared_ptr<sg::PointCloud> to_small_gicp(const robicp::Matrix3Xf& points) {
  auto c = std::make_shared<sg::PointCloud>();
  c->resize(static_cast<size_t>(points.cols()));
  for (Eigen::Index i = 0; i < points.cols(); ++i) c->point(i) << points.col(i).cast<double>(), 1.0;
  return c;
}

class SmallGicpPeer : public Peer {
 public:
  explicit SmallGicpPeer(const PeerSettings& s) : s_(s), rows_(rows()) {
    for (Row& r : rows_) {
      if (r.max_correspondence < 0) r.max_correspondence = s.max_correspondence;
      char corr[64];
      std::snprintf(corr, sizeof corr, ", max corr %.2f m, %d thread%s", r.max_correspondence, s.threads,
                    s.threads == 1 ? "" : "s");
      methods_.push_back({r.family, "small_gicp", r.settings + corr + ", point-to-plane"});
    }
  }
  const std::vector<Method>& methods() const override { return methods_; }

  void set_reference(const robicp::Matrix3Xf& reference, const robicp::Matrix3Xf* normals) override {
    target_ = to_small_gicp(reference);
    tree_ = std::make_shared<Tree>(target_, sg::KdTreeBuilderOMP(s_.threads));
    if (normals)
      for (Eigen::Index i = 0; i < normals->cols(); ++i) target_->normal(i) << normals->col(i).cast<double>(), 0.0;
    else
      sg::estimate_normals_omp(*target_, *tree_, s_.normals_knn, s_.threads);
    time_search();
  }

  // The cost of its from-scratch nearest-neighbour search, one query per point, printed beside Open3D's tree
  // time: the search is most of an iteration (robicp's loop tracks the previous match instead).
  void time_search() const {
    const Eigen::Vector4d offset(0.05, 0.05, 0.05, 0.0);
    const auto t0 = std::chrono::steady_clock::now();
    size_t index = 0, found = 0;
    double sq_dist = 0;
    for (const Eigen::Vector4d& p : target_->points) found += tree_->nearest_neighbor_search(p + offset, &index, &sq_dist);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr, "small_gicp: reference %zu points, %zu nearest-neighbour queries (5 cm off) %.2f ms\n",
                 target_->size(), found, ms);
  }

  Outcome align(size_t method, const robicp::Matrix3Xf& reading, const Eigen::Isometry3d& initial) override {
    const std::shared_ptr<sg::PointCloud> source = to_small_gicp(reading);
    const Row& r = rows_.at(method);
    if (r.kernel == Kernel::Huber) {
      HuberFactor::Setting huber;
      huber.robust_kernel.c = kHuberWidth;
      return on_threads<HuberFactor>(huber, r, *source, initial);
    }
    if (r.kernel == Kernel::Cauchy) {
      CauchyFactor::Setting cauchy;
      cauchy.robust_kernel.c = kCauchyWidth;
      return on_threads<CauchyFactor>(cauchy, r, *source, initial);
    }
    return on_threads<sg::PointToPlaneICPFactor>({}, r, *source, initial);
  }

  std::vector<std::string> unmatched() const override {
    return {"small_gicp: 1 nearest neighbour per point, matches beyond the max corr distance dropped (robicp "
            "matched: the same)",
            "small_gicp: Levenberg-Marquardt steps (its default optimizer), stops when one step is below 1 mm and "
            "1 mrad (TerminationCriteria) or at 40 iterations",
            "small_gicp: Huber and Cauchy only, fixed widths set to Open3D's k (no MAD scale); no trimming",
            "small_gicp: PointToPlaneICPFactor minimises sum_k (n_k r_k)^2 (normal times residual per axis), not "
            "(n . r)^2 as robicp, Open3D and PCL"};
  }

 private:
  // One thread: SerialReduction, as small_gicp's own single-thread benchmark; more: its OpenMP reduction.
  template <typename Factor>
  Outcome on_threads(const typename Factor::Setting& factor, const Row& r, const sg::PointCloud& source,
                     const Eigen::Isometry3d& initial) const {
    if (s_.threads == 1) return run<Factor, sg::SerialReduction>(factor, r, source, initial);
    return run<Factor, sg::ParallelReductionOMP>(factor, r, source, initial);
  }

  // The shared settings (max correspondence, iterations, the paper's 1 mm / 1 mrad steps, threads) and the call.
  template <typename Factor, typename Reduction>
  Outcome run(const typename Factor::Setting& factor, const Row& r, const sg::PointCloud& source,
              const Eigen::Isometry3d& initial) const {
    sg::Registration<Factor, Reduction> reg;  // Levenberg-Marquardt, DistanceRejector: PLANE_ICP's
    reg.point_factor = factor;
    reg.rejector.max_dist_sq = r.max_correspondence * r.max_correspondence;
    reg.criteria.translation_eps = s_.min_diff_translation;
    reg.criteria.rotation_eps = s_.min_diff_rotation;
    reg.optimizer.max_iterations = s_.max_iterations;
    if constexpr (std::is_same_v<Reduction, sg::ParallelReductionOMP>) reg.reduction.num_threads = s_.threads;
    const auto t0 = std::chrono::steady_clock::now();
    const sg::RegistrationResult result = reg.align(*target_, source, *tree_, initial);
    const auto t1 = std::chrono::steady_clock::now();
    Outcome o;
    o.transform = result.T_target_source;
    o.seconds = std::chrono::duration<double>(t1 - t0).count();
    o.iterations = static_cast<int>(result.iterations) + 1;  // the index of the last iteration
    return o;
  }

  PeerSettings s_;
  std::vector<Row> rows_;
  std::vector<Method> methods_;
  std::shared_ptr<sg::PointCloud> target_;
  std::shared_ptr<Tree> tree_;
};
}  // namespace

std::unique_ptr<Peer> make_small_gicp_peer(const PeerSettings& settings) {
  return std::make_unique<SmallGicpPeer>(settings);
}

}  // namespace peers
