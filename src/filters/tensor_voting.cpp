#include "tensor_voting.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <memory>

#include "robicp/matching/kdtree.hpp"

namespace robicp::tv {

namespace {
constexpr int kTreeLeaf = 32;

// Guy & Medioni's radial decay as sparsetv writes it, zero from z = 3 on.
float radial_decay(float z) {
  const float t = (z - 3) * (z - 3);
  return z < 3 ? z * z * t * t / 16 : 0;
}

// Visits the neighbours j of point i that vote (valid, not i, at a distance in (0, 3 sigma)) as f(j, r, d):
// r = x_i - x_j, d = |r|.
template <class F>
void for_voters(const Matrix3Xf& pts, const Neighbours& nb, Index i, float sigma, F&& f) {
  const int* ids = nb.of(i);
  for (int j = 0; j < nb.k; ++j) {
    const int id = ids[j];
    if (id < 0 || id == i) continue;
    const Eigen::Vector3f r = pts.col(i) - pts.col(id);
    const float d = r.norm();
    if (d > 0 && d < 3 * sigma) f(id, r, d);
  }
}

Eigen::Index first_max(const Eigen::Vector3d& v) {
  Eigen::Index i = 0;
  for (Eigen::Index j = 1; j < 3; ++j)
    if (v[j] > v[i]) i = j;
  return i;
}
Eigen::Index first_min(const Eigen::Vector3d& v) {
  Eigen::Index i = 0;
  for (Eigen::Index j = 1; j < 3; ++j)
    if (v[j] < v[i]) i = j;
  return i;
}
}  // namespace

Neighbours neighbours_of(const Matrix3Xf& pts, int k) {
  Neighbours nb;
  const Index n = pts.cols();
  nb.k = static_cast<int>(std::max<Index>(0, std::min<Index>(k, n - 1)));
  if (nb.k == 0) return nb;
  const size_t size = static_cast<size_t>(nb.k) * static_cast<size_t>(n);
  nb.ids.reset(new int[size]);  // uninitialised: knn_all writes every entry
  const std::unique_ptr<float[]> d2(new float[size]);
  const KdTree tree(pts, kTreeLeaf);
  tree.knn_all(nb.k, nb.ids.get(), d2.get());
  return nb;
}

Tensors identities(Index n) { return Tensors(static_cast<size_t>(n), Tensor::Identity()); }

Tensors ball_vote(const Matrix3Xf& pts, const Neighbours& nb, float sigma) {
  Tensors out = identities(pts.cols());
  if (nb.k == 0) return out;
  // Voter i casts its vote at the neighbours it lists (the lists are not symmetric).
  for (Index i = 0; i < pts.cols(); ++i)
    for_voters(pts, nb, i, sigma, [&](int votee, const Eigen::Vector3f& r, float d) {
      const Eigen::Vector3f u = r / d;
      out[static_cast<size_t>(votee)] += radial_decay(d / sigma) * (Tensor::Identity() - u * u.transpose());
    });
  return out;
}

Tensors closed_form_vote(const Matrix3Xf& pts, const Neighbours& nb, float sigma, const Tensors& tokens) {
  Tensors out(static_cast<size_t>(pts.cols()), Tensor::Zero());
  if (nb.k == 0) return out;
  for (Index i = 0; i < pts.cols(); ++i) {
    Tensor acc = Tensor::Zero();
    for_voters(pts, nb, i, sigma, [&](int voter, const Eigen::Vector3f& r, float d) {
      // R K R' with R = I - 2 u u^T and R' = (I - u u^T / 2) R = I - 3/2 u u^T, expanded with Ku = K u:
      // K - 3/2 Ku u^T - 2 u Ku^T + 3 (u^T K u) u u^T (K symmetric).
      const Tensor& K = tokens[static_cast<size_t>(voter)];
      const Eigen::Vector3f u = r / d, Ku = K * u;
      const float c = std::exp(-d * d / sigma);
      acc += c * K;
      acc.noalias() += (c * (3 * u.dot(Ku) * u - 1.5f * Ku)) * u.transpose();
      acc.noalias() -= (2 * c * u) * Ku.transpose();
    });
    out[static_cast<size_t>(i)] = acc;
  }
  return out;
}

Tensors sticks_and_plates(const Saliencies& s, int k) {
  Tensors out(static_cast<size_t>(s.size()));
  const float kf = static_cast<float>(std::max(1, k));
  for (Index i = 0; i < s.size(); ++i) {
    const Tensor normal = s.e1.col(i) * s.e1.col(i).transpose();
    out[static_cast<size_t>(i)] =
        (s.stick[i] / kf) * normal + (s.plate[i] / kf) * (normal + s.e2.col(i) * s.e2.col(i).transpose());
  }
  return out;
}

Saliencies decompose(const Tensors& tensors) {
  const Index n = static_cast<Index>(tensors.size());
  Saliencies s;
  s.stick.resize(n), s.plate.resize(n), s.ball.resize(n);
  s.e1.resize(3, n), s.e2.resize(3, n), s.e3.resize(3, n);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  for (Index i = 0; i < n; ++i) {
    const Tensor& t = tensors[static_cast<size_t>(i)];
    Eigen::Index i1 = 0, i2 = 3, i3 = 0;
    Eigen::Vector3d l = Eigen::Vector3d::Zero();
    if (t.allFinite()) {
      solver.computeDirect(t.cast<double>());
      l = solver.eigenvalues().cwiseAbs();
      i1 = first_max(l), i3 = first_min(l), i2 = 3 - i1 - i3;
    }
    if (i2 < 0 || i2 > 2) {  // all equal: no largest and smallest apart (sparsetv's fallback)
      s.stick[i] = s.plate[i] = s.ball[i] = 1e-4f;
      s.e1.col(i).setZero(), s.e2.col(i).setZero(), s.e3.col(i).setZero();
      continue;
    }
    const Eigen::Matrix3f v = solver.eigenvectors().cast<float>();
    s.stick[i] = static_cast<float>(l[i1] - l[i2]);
    s.plate[i] = static_cast<float>(l[i2] - l[i3]);
    s.ball[i] = static_cast<float>(l[i3]);
    s.e1.col(i) = v.col(i1), s.e2.col(i) = v.col(i2), s.e3.col(i) = v.col(i3);
  }
  return s;
}

float label_of(float a, float b, float c) { return b > a ? (c > b ? 3.f : 2.f) : (c > a ? 3.f : 1.f); }

void write_saliencies(PointCloud& cloud, const Saliencies& s, int k, bool normals, bool tensors) {
  const float kf = static_cast<float>(std::max(1, k));
  cloud.set_descriptor("surfaceness", s.stick / kf);
  cloud.set_descriptor("curveness", s.plate / kf);
  cloud.set_descriptor("pointness", s.ball / kf);
  if (normals) {
    cloud.normals = s.e1;
    cloud.set_descriptor("tangents", s.e3);
  }
  if (!tensors) return;
  Eigen::MatrixXf sticks(4, s.size()), plates(7, s.size());
  sticks << s.stick, s.e1;
  plates << s.plate, s.e1, s.e2;
  cloud.set_descriptor("sticks", std::move(sticks));
  cloud.set_descriptor("plates", std::move(plates));
  cloud.set_descriptor("balls", s.ball);
}

}  // namespace robicp::tv
