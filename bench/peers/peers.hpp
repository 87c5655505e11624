#pragma once
// Side-by-side benchmark of robicp and its peers: the shared types of the program and its peer adapters.
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "robicp/cloud.hpp"

namespace peers {

// robicp's two rows per family: the paper's pipeline, and the pipeline matched to the peers.
enum class Variant { Peer, Paper, Matched };

// One registration method: a library with one outlier treatment, grouped by the paper's filter family.
struct Method {
  std::string family;    // "L2", "Cauchy", "Trim", ...: rows of one family are compared with each other
  std::string library;   // "robicp", "open3d", "pcl", "small_gicp"
  std::string settings;  // what it is exactly, e.g. "CauchyLoss k=0.20, max corr 1.5 m"
  Variant variant = Variant::Peer;
};
const char* label(const Method& m);  // "robicp paper", "robicp matched", "open3d", "pcl"

struct Outcome {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();  // reading -> reference
  double seconds = 0;                                           // the registration call only
  int iterations = -1;                                          // -1: the library does not say
};

// Settings every peer shares (chosen once, documented in docs/peers.md).
struct PeerSettings {
  int normals_knn = 20;                 // the paper's SurfaceNormal knn
  int max_iterations = 40;              // the paper's Counter
  double max_correspondence = 1.5;      // m; robicp's KDTreeMatcher has none (infinite)
  // The paper's Differential (1 mm, 1 mrad): robicp matched's and PCL's stopping steps (Open3D has none).
  double min_diff_translation = 1e-3;   // m
  double min_diff_rotation = 1e-3;      // rad
  // How robicp matched stops: like the family's peer (Open3D's criteria, ErrorChangeTransformationChecker
  // 1e-6 / 1e-6, where robicp runs Open3D's algorithm: L2, L1, Cauchy, Max. Dist.; the steps otherwise),
  // on the steps in every family, or on Open3D's criteria in every family.
  enum class Stop { Peers, Steps, Open3d } matched_stop = Stop::Peers;
  // Threads of one registration where a library has them: robicp (Icp::set_threads), Open3D (OpenMP),
  // small_gicp (its OpenMP reduction); PCL's ICP has one.
  int threads = 1;
};

// A peer library: its methods, a reference prepared once per pair (normals, kd-tree; not timed), and one
// timed registration of a filtered reading from an initial guess.
class Peer {
 public:
  virtual ~Peer() = default;
  virtual const std::vector<Method>& methods() const = 0;
  // `normals`: robicp's reference normals to use as they are; null: the peer estimates its own (knn normals_knn).
  virtual void set_reference(const robicp::Matrix3Xf& reference, const robicp::Matrix3Xf* normals) = 0;
  virtual Outcome align(size_t method, const robicp::Matrix3Xf& reading, const Eigen::Isometry3d& initial) = 0;
  // What differs from robicp's pipeline, one line each (printed and written to the tables).
  virtual std::vector<std::string> unmatched() const = 0;
};

std::unique_ptr<Peer> make_open3d_peer(const PeerSettings& settings);
std::vector<std::string> open3d_families();  // the families Open3D has a row in
std::unique_ptr<Peer> make_pcl_peer(const PeerSettings& settings);
std::unique_ptr<Peer> make_small_gicp_peer(const PeerSettings& settings);  // built with ROBICP_SMALL_GICP_DIR

// robicp, two methods per family, paper then matched:
//  - paper: the paper's pipeline (default_pipeline: knn 3, no distance gate) with the Table III filter;
//  - matched: the same filters, minimizer and checkers with the peers' choices where robicp offers them:
//    1 neighbour, the peers' max correspondence distance (KDTreeMatcher maxDist), and M-estimators
//    weighing point-to-plane residuals (distanceType point2plane) as Open3D's kernels do, their MAD scale
//    coarse to fine (scaleDistance coarseToFine), and reference normals estimated on the points the peers get
//    (SurfaceNormal again after MaxDensity, knn 20), as the peers estimate theirs.
// The matched row is the like-for-like one: the speed and accuracy targets compare peers with it.
class RobicpRunner {
 public:
  explicit RobicpRunner(const PeerSettings& settings);
  ~RobicpRunner();
  const std::vector<Method>& methods() const { return methods_; }
  // Runs the reference filters once; returns the filtered reference points (reference frame) for the peers.
  robicp::Matrix3Xf set_reference(const robicp::PointCloud& reference, std::uint64_t seed);
  const robicp::Matrix3Xf& reference_normals() const;  // of the points set_reference returned
  // The reading filters (SurfaceNormal + MaxDensity + RandomSampling 0.75); `seconds` gets their time.
  robicp::PointCloud filter_reading(const robicp::PointCloud& reading, std::uint64_t seed, double* seconds) const;
  Outcome align(size_t method, const robicp::PointCloud& filtered_reading, const Eigen::Isometry3d& initial) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<Method> methods_;
};

// A registration pair with ground truth, in a pair type ("derived", "sim-structured", ...).
struct Pair {
  std::string type, name;
  robicp::PointCloud reference, reading;                    // raw, each in its own frame
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();  // reading -> reference
  double overlap = 0;
};

// Derived pairs from the libpointmatcher sample scans, and pairs from the three simulated environments.
std::vector<Pair> make_pairs(const std::string& data_dir, int pairs_per_type, std::uint64_t seed);

}  // namespace peers
