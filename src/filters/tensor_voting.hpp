#pragma once
// Sparse tensor voting over each point's k nearest neighbours (the point itself counted in k, as
// libpointmatcher's sparsetv counts it): ball votes (Guy & Medioni 1997), closed-form votes (Wu et al. 2016,
// eq. 11) and the stick / plate / ball decomposition, shared by the Saliency and SpectralDecomposition filters.
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "robicp/cloud.hpp"

namespace robicp::tv {

using Tensor = Eigen::Matrix3f;
using Tensors = std::vector<Tensor, Eigen::aligned_allocator<Tensor>>;

// k ids per point (-1 where fewer were found), from robicp's kd-tree; k is at most N - 1 as in sparsetv.
struct Neighbours {
  int k = 0;
  std::unique_ptr<int[]> ids;
  const int* of(Index i) const { return ids.get() + i * k; }
};
Neighbours neighbours_of(const Matrix3Xf& pts, int k);

// Each tensor's eigen-analysis, eigenvalues |l1| >= |l2| >= |l3|: stick l1 - l2 along e1 (the normal), plate
// l2 - l3 in the plane (e1, e2) with e3 its tangent, ball l3.
struct Saliencies {
  Eigen::RowVectorXf stick, plate, ball;
  Matrix3Xf e1, e2, e3;
  Index size() const { return stick.size(); }
};

// Unit ball tokens voting with the radial decay z^2 (z - 3)^4 / 16, z = distance / sigma < 3, at the
// neighbours each voter lists (sparsetv's refine: identity tokens plus the votes received).
Tensors ball_vote(const Matrix3Xf& pts, const Neighbours& nb, float sigma);
// Each point receives c_ij R_ij K_j R'_ij from its neighbours j (Wu et al. 2016, eq. 11, with sparsetv's
// decay c_ij = exp(-|r_ij|^2 / sigma)).
Tensors closed_form_vote(const Matrix3Xf& pts, const Neighbours& nb, float sigma, const Tensors& tokens);
// Unit balls (the tokens of a first closed-form vote).
Tensors identities(Index n);
// Tokens without their ball part: (stick / k) e1 e1^T + (plate / k) (e1 e1^T + e2 e2^T).
Tensors sticks_and_plates(const Saliencies& s, int k);
// A tensor whose three |eigenvalues| are equal (or not finite) has no structure: saliencies 1e-4, directions 0.
Saliencies decompose(const Tensors& tensors);

// 1, 2 or 3: which of the three is the largest (the first of equal ones), as the filters' labels count.
float label_of(float a, float b, float c);

// What the two filters write: "surfaceness", "curveness", "pointness" (saliencies / k), optionally normals
// (e1) and "tangents" (e3), and "sticks" (4: stick, e1), "plates" (7: plate, e1, e2), "balls" (1).
void write_saliencies(PointCloud& cloud, const Saliencies& s, int k, bool normals, bool tensors);

}  // namespace robicp::tv
