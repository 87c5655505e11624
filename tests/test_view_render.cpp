// The renderer of `register --view`: known points at known pixels with the colour of their weight.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "robicp/pipeline/trace.hpp"
#include "robicp/view/image.hpp"
#include "robicp/view/render.hpp"

using namespace robicp;
using namespace robicp::view;

namespace {
// Reference: the corners of the square [0, 10]^2 at z = 0; reading: its centre and a point at (2.5, 5).
Scene tiny_scene() {
  Scene s;
  s.reference.resize(3, 4);
  s.reference << 0, 10, 0, 10, 0, 0, 10, 10, 0, 0, 0, 0;
  s.after.resize(3, 2);
  s.after << 5, 2.5, 5, 5, 0, 0;
  s.before = s.after;
  s.weights.resize(2);
  s.weights << 0.5f, 0.0f;
  return s;
}
}  // namespace

TEST(ViewRender, ViridisEndsAndMiddle) {
  EXPECT_EQ(viridis(0), (Rgb{68, 1, 84}));
  EXPECT_EQ(viridis(1), (Rgb{253, 231, 37}));
  EXPECT_EQ(viridis(0.5f), (Rgb{33, 145, 140}));
  EXPECT_EQ(viridis(2), viridis(1));  // clamped
}

// A 100 x 100 panel with a 10-pixel margin: 10 m over 80 pixels, 8 px/m, the square's centre at pixel (50, 50).
TEST(ViewRender, ProjectionPutsKnownPointsAtKnownPixels) {
  const Scene s = tiny_scene();
  const Projection pr = fit({&s.reference}, ViewAxis::Top, 100, 100, 10);
  EXPECT_FLOAT_EQ(pr.pixels_per_metre, 8);
  EXPECT_EQ(pr.pixel({5, 5, 0}), Eigen::Vector2i(50, 50));
  EXPECT_EQ(pr.pixel({0, 0, 0}), Eigen::Vector2i(10, 90));   // y up: the origin at the bottom left
  EXPECT_EQ(pr.pixel({10, 10, 0}), Eigen::Vector2i(90, 10));
  EXPECT_EQ(pr.pixel({2.5, 5, 0}), Eigen::Vector2i(30, 50));
}

TEST(ViewRender, PanelColoursPointsByWeightAndReferenceGrey) {
  const Scene s = tiny_scene();
  const Projection pr = fit({&s.reference}, ViewAxis::Top, 100, 100, 10);
  Image image(100, 100, kBackground);
  draw_panel(image, pr, s.reference, s.after, s.weights);
  EXPECT_EQ(image.at(10, 90), kReferenceGrey);
  EXPECT_EQ(image.at(90, 10), kReferenceGrey);
  // The weight-0.5 point: a 2x2 splat of viridis(0.5).
  for (int d = 0; d < 4; ++d) EXPECT_EQ(image.at(50 + d % 2, 50 + d / 2), viridis(0.5f));
  // The rejected point (weight 0): a red cross centred on its pixel, not a splat.
  EXPECT_EQ(image.at(30, 50), kRejectedRed);
  EXPECT_EQ(image.at(29, 49), kRejectedRed);
  EXPECT_EQ(image.at(31, 51), kRejectedRed);
  EXPECT_EQ(image.at(31, 50), kBackground);
  EXPECT_EQ(image.at(20, 20), kBackground);
}

TEST(ViewRender, PngRoundTripKeepsThePixels) {
  Image image(7, 5, kBackground);
  image.set(3, 2, viridis(0.25f));
  image.set(6, 4, kRejectedRed);
  const std::string path = (std::filesystem::temp_directory_path() / "robicp_view_round_trip.png").string();
  write_png(path, image);
  const Image back = read_png(path);
  std::remove(path.c_str());
  ASSERT_EQ(back.width, 7);
  ASSERT_EQ(back.height, 5);
  EXPECT_EQ(back.rgb, image.rgb);
  EXPECT_EQ(back.at(3, 2), viridis(0.25f));
}

// The full render, through a PNG file: the centre point's colour where the top view puts it.
TEST(ViewRender, RenderedPngShowsTheWeightedPoint) {
  const Scene s = tiny_scene();
  const Image image = render({s}, 100);
  const std::string path = (std::filesystem::temp_directory_path() / "robicp_view_render.png").string();
  write_png(path, image);
  const Image back = read_png(path);
  std::remove(path.c_str());
  // Panels start 6 pixels from the left and top (the gap); the 'after' top view is the second row.
  const Projection pr = fit({&s.reference, &s.before, &s.after}, ViewAxis::Top, 100, 100, 8);
  const Eigen::Vector2i p = pr.pixel(s.after.col(0));
  EXPECT_EQ(back.at(6 + p.x(), 6 + p.y()), viridis(0.5f));                 // before
  EXPECT_EQ(back.at(6 + p.x(), 6 + 100 + 6 + p.y()), viridis(0.5f));       // after
  const Eigen::Vector2i q = pr.pixel(s.reference.col(0));
  EXPECT_EQ(back.at(6 + q.x(), 6 + q.y()), kReferenceGrey);
}

TEST(ViewRender, TracePointWeightsAverageEachPointsPairs) {
  RegistrationTrace trace;
  const IterationObserver observer = trace.observer();
  PointCloud reading;
  reading.points = Eigen::Matrix3Xf::Zero(3, 3);
  const std::vector<int> reading_ids{0, 0, 2}, reference_ids{4, 5, 6};
  Eigen::ArrayXf weights(3);
  weights << 1.0f, 0.5f, 0.25f;
  IterationView v;
  v.reading = &reading, v.reading_ids = &reading_ids, v.reference_ids = &reference_ids, v.weights = &weights;
  observer(v);
  ASSERT_EQ(trace.iterations().size(), 1u);
  const Eigen::ArrayXf w = trace.point_weights(0);
  EXPECT_FLOAT_EQ(w[0], 0.75f);
  EXPECT_FLOAT_EQ(w[1], -1);  // no pair
  EXPECT_FLOAT_EQ(w[2], 0.25f);
  EXPECT_EQ(trace.reading().size(), 3);
}
