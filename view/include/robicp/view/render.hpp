#pragma once
// Orthographic renderings of a registration: the reference in grey, the reading coloured by its weights.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "robicp/view/image.hpp"

namespace robicp::view {

// Matplotlib's viridis (perceptually uniform), t clamped to [0, 1].
Rgb viridis(float t);
inline constexpr Rgb kReferenceGrey{165, 165, 165};
inline constexpr Rgb kRejectedRed{228, 26, 28};
inline constexpr Rgb kBackground{255, 255, 255};
// A weight at or below this (or no pair, -1) counts as rejected: drawn as a red cross, not a splat.
inline constexpr float kRejectedWeight = 0.01f;

enum class ViewAxis { Top, Side };  // top: x right, y up; side: x right, z up

// Maps metres to the pixels of a panel: both axes at one scale, the bounds centred, a margin around them.
struct Projection {
  ViewAxis axis = ViewAxis::Top;
  int width = 0, height = 0;
  Eigen::Vector2f centre = Eigen::Vector2f::Zero();
  float pixels_per_metre = 1;
  Eigen::Vector2i pixel(const Eigen::Vector3f& p) const;
};
// The projection that fits every point of `clouds` into a width x height panel with `margin` pixels around.
Projection fit(const std::vector<const Eigen::Matrix3Xf*>& clouds, ViewAxis axis, int width, int height,
               int margin);

// One registration to draw, all in the reference frame.
struct Scene {
  Eigen::Matrix3Xf reference, before, after;  // before: the reading at the initial transform; after: at the final
  Eigen::ArrayXf weights;                     // per reading point: final weight in [0, 1], -1 without a pair
};

// One panel: the reference as 1-pixel grey dots, the reading as 2x2 splats of viridis(weight) with the
// rejected points as red crosses drawn last.
void draw_panel(Image& image, const Projection& projection, const Eigen::Matrix3Xf& reference,
                const Eigen::Matrix3Xf& reading, const Eigen::ArrayXf& weights);

// One column per scene (in order), rows: top view before, top view after, side view after (half height); a colour bar of
// the weights (ticks at 0, 0.25, ..., 1) and a red swatch for the rejected below. All panels of a row share
// one projection, so columns compare at one scale.
Image render(const std::vector<Scene>& scenes, int panel_size = 360);

}  // namespace robicp::view
