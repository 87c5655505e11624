#pragma once
// An RGB raster and its PNG file (libpng).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace robicp::view {

using Rgb = std::array<std::uint8_t, 3>;

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // row-major, 3 bytes a pixel, row 0 at the top
  Image() = default;
  Image(int w, int h, Rgb fill);
  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  Rgb at(int x, int y) const;
  void set(int x, int y, Rgb c);  // ignores pixels outside
  void fill_rect(int x, int y, int w, int h, Rgb c);
  void paste(const Image& other, int x, int y);
};

// Throws robicp::Error naming the file when libpng cannot write or read it.
void write_png(const std::string& path, const Image& image);
Image read_png(const std::string& path);

}  // namespace robicp::view
