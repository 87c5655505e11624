// Open3D 0.16: RegistrationICP, point-to-plane with each robust kernel; normals on the reference only.
#include <open3d/geometry/KDTreeFlann.h>
#include <open3d/geometry/KDTreeSearchParam.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/pipelines/registration/Registration.h>
#include <open3d/pipelines/registration/RobustKernel.h>
#include <open3d/pipelines/registration/TransformationEstimation.h>
#include <open3d/utility/Logging.h>

#include <chrono>
#include <cstdio>

#include "peers.hpp"

namespace peers {

namespace reg = open3d::pipelines::registration;

namespace {
// Open3D's kernels take a fixed scale (no MAD): Cauchy uses the paper's fixed k; the others use the value
// of Open3D's robust-kernel tutorial (k = sigma = 0.1).
constexpr double kCauchy = 0.20, kTutorial = 0.1, kMaxDist = 0.40;

struct Kernel {
  const char* family;
  std::shared_ptr<reg::RobustKernel> kernel;
  std::string settings;
  double max_correspondence;  // < 0: the shared setting
};

std::vector<Kernel> kernels() {
  return {{"L2", std::make_shared<reg::L2Loss>(), "L2Loss", -1},
          {"L1", std::make_shared<reg::L1Loss>(), "L1Loss", -1},
          {"Huber", std::make_shared<reg::HuberLoss>(kTutorial), "HuberLoss k=0.1", -1},
          {"Cauchy", std::make_shared<reg::CauchyLoss>(kCauchy), "CauchyLoss k=0.20", -1},
          {"GM", std::make_shared<reg::GMLoss>(kTutorial), "GMLoss k=0.1", -1},
          {"Tukey", std::make_shared<reg::TukeyLoss>(kTutorial), "TukeyLoss k=0.1", -1},
          {"Max. Dist.", std::make_shared<reg::L2Loss>(), "L2Loss", kMaxDist}};
}

open3d::geometry::PointCloud to_open3d(const robicp::Matrix3Xf& points) {
  open3d::geometry::PointCloud c;
  c.points_.reserve(static_cast<size_t>(points.cols()));
  for (Eigen::Index i = 0; i < points.cols(); ++i) c.points_.push_back(points.col(i).cast<double>());
  return c;
}

class Open3dPeer : public Peer {
 public:
  explicit Open3dPeer(const PeerSettings& s) : s_(s), kernels_(kernels()) {
    // Open3D 0.16's RegistrationResult has no iteration count; its debug log has one line per iteration.
    open3d::utility::Logger::GetInstance().SetPrintFunction([this](const std::string& line) {
      if (line.find("ICP Iteration #") != std::string::npos) ++iterations_;
    });
    for (Kernel& k : kernels_) {
      if (k.max_correspondence < 0) k.max_correspondence = s.max_correspondence;
      char corr[64];
      std::snprintf(corr, sizeof corr, ", max corr %.2f m", k.max_correspondence);
      methods_.push_back({k.family, "open3d", k.settings + corr + ", point-to-plane"});
    }
  }
  ~Open3dPeer() override { open3d::utility::Logger::GetInstance().ResetPrintFunction(); }  // it holds `this`
  const std::vector<Method>& methods() const override { return methods_; }

  void set_reference(const robicp::Matrix3Xf& reference, const robicp::Matrix3Xf* normals) override {
    target_ = to_open3d(reference);
    if (normals)
      for (Eigen::Index i = 0; i < normals->cols(); ++i) target_.normals_.push_back(normals->col(i).cast<double>());
    else
      target_.EstimateNormals(open3d::geometry::KDTreeSearchParamKNN(s_.normals_knn));
    // RegistrationICP builds this tree again on every call: measured here to say how much of a call it is.
    const auto t0 = std::chrono::steady_clock::now();
    open3d::geometry::KDTreeFlann tree(target_);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr, "open3d: reference %zu points, kd-tree build (inside every call) %.2f ms\n",
                 target_.points_.size(), ms);
  }

  Outcome align(size_t method, const robicp::Matrix3Xf& reading, const Eigen::Isometry3d& initial) override {
    const open3d::geometry::PointCloud source = to_open3d(reading);
    const Kernel& k = kernels_.at(method);
    const reg::TransformationEstimationPointToPlane estimation(k.kernel);
    // Open3D's documented defaults for the relative change of fitness and inlier RMSE; 40 iterations.
    const reg::ICPConvergenceCriteria criteria(1e-6, 1e-6, s_.max_iterations);
    iterations_ = 0;
    open3d::utility::SetVerbosityLevel(open3d::utility::VerbosityLevel::Debug);
    const auto t0 = std::chrono::steady_clock::now();
    const reg::RegistrationResult r =
        reg::RegistrationICP(source, target_, k.max_correspondence, initial.matrix(), estimation, criteria);
    const auto t1 = std::chrono::steady_clock::now();
    open3d::utility::SetVerbosityLevel(open3d::utility::VerbosityLevel::Warning);
    Outcome o;
    o.iterations = iterations_;
    o.transform.matrix() = r.transformation_;
    o.seconds = std::chrono::duration<double>(t1 - t0).count();
    return o;
  }

  std::vector<std::string> unmatched() const override {
    return {"open3d: 1 nearest neighbour per point, matches beyond the max corr distance dropped (robicp matched: "
            "the same; paper: 3 neighbours, no gate)",
            "open3d: stops when fitness and inlier RMSE change by < 1e-6 (defaults); robicp matched stops so too "
            "(ErrorChangeTransformationChecker, one iteration later) in L2, L1, Cauchy and Max. Dist., on 1 mm / "
            "1 mrad steps in the MAD rows",
            "open3d: kernels use a fixed scale k (no MAD scale); Huber/GM/Tukey k = 0.1 (tutorial value)",
            "open3d: kernels weigh point-to-plane residuals (robicp matched: the same; paper: point-to-point "
            "distances)",
            "open3d: the reference kd-tree is rebuilt inside every RegistrationICP call (API)"};
  }

 private:
  PeerSettings s_;
  std::vector<Kernel> kernels_;
  std::vector<Method> methods_;
  open3d::geometry::PointCloud target_;
  int iterations_ = 0;  // counted from the debug log of the running call
};
}  // namespace

std::vector<std::string> open3d_families() {
  std::vector<std::string> out;
  for (const Kernel& k : kernels()) out.push_back(k.family);
  return out;
}

std::unique_ptr<Peer> make_open3d_peer(const PeerSettings& settings) {
  return std::make_unique<Open3dPeer>(settings);
}

}  // namespace peers
