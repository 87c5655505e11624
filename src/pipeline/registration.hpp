#pragma once
// One registration in progress: the stages Icp::align runs each iteration (paper Fig. 1, Eq. 3).
#include <chrono>
#include <map>
#include <string>
#include <vector>

#include "prepared_start.hpp"
#include "robicp/pipeline/icp.hpp"

namespace robicp {

using Clock = std::chrono::steady_clock;
inline double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The checkers' joint answer on one iteration.
struct Verdict {
  CheckStatus status = CheckStatus::Continue;
  bool capped = false;  // some checker said MaxIterations or Failed (a Converged of the same iteration outranks it)
  std::string why;      // the deciding checker and its message
};

// The state and buffers of the loop, sized once so that iterations do not allocate. Each stage adds its wall
// time to the Result given at construction and returns false when the registration failed (the Result says why).
class Registration {
 public:
  struct Needs {
    bool point_to_plane = false;    // an outlier filter weighs point-to-plane errors
    bool match_statistics = false;  // a checker reads the matches' fraction and RMS distance
  };
  Registration(const Pipeline& pipeline, Needs needs, const Reference& ref, const PreparedStart& start,
               TrackedKnn knn, const Eigen::Isometry3d& T0, Result& r);
  Registration(const Registration&) = delete;  // the filters' MatchView points into it
  Registration& operator=(const Registration&) = delete;
  // Gives the outlier filters the matched pairs (OutlierState::matches) from the next iteration on, with the
  // reading's normals and descriptors `needs` names in loop order (start.order). Once, before the loop.
  void view_matches(const PointCloud& reading, const std::vector<Index>& order, const MatchNeeds& needs);

  bool match(const Eigen::Isometry3d& T, int iteration, double scale = 1);  // the reading moved by T (scale p)
  bool weigh(int iteration);
  bool minimize(MinimizerResult& step);
  // The minimizer's covariance of `step`, the last minimize's answer, from that iteration's pairs.
  std::optional<Matrix6d> covariance(const MinimizerResult& step);
  Verdict check(const Eigen::Isometry3d& previous, Eigen::Isometry3d& T);
  bool refine();
  // The last iteration's pairs (reading ids in loop order) and their weights.
  const std::vector<int>& reading_ids() const { return reading_ids_; }
  const std::vector<int>& reference_ids() const { return reference_ids_; }
  const Eigen::ArrayXf& weights() const { return weights_; }

 private:
  void collect_pairs();
  template <class Keep>
  void collect_pairs_where(Keep keep);
  void compute_errors();
  void share_match_statistics();

  const Pipeline& pipeline_;
  const Needs needs_;
  const Reference& ref_;
  const Matrix3Xf& local_;          // the start's reading, in spatial order
  const Matrix3Xf* const normals_;  // the reference's, if any
  const Eigen::ArrayXf* const max_dist2_;  // KDTreeVarDistMatcher's squared distance per point, else null
  TrackedKnn knn_;
  Result& r_;
  Matrix3Xf moved_;                 // the reading with the current estimate applied
  std::vector<int> reading_ids_, reference_ids_;  // valid pairs
  Eigen::ArrayXf p2p_, p2plane_, weights_;         // per valid pair
  std::vector<OutlierState> outlier_states_;
  Matrix3Xf local_normals_, moved_normals_;                     // the reading's, loop order, if a filter reads them
  std::map<std::string, Eigen::MatrixXf> reading_descriptors_;  // loop order, those the filters read
  MatchView view_;
  std::vector<CheckerState> checker_states_;
};

}  // namespace robicp
