#include "robicp/view/image.hpp"

#include <png.h>

#include "robicp/error.hpp"

namespace robicp::view {

Image::Image(int w, int h, Rgb fill) : width(w), height(h), rgb(static_cast<size_t>(w) * h * 3) {
  for (size_t i = 0; i < rgb.size(); i += 3) std::copy(fill.begin(), fill.end(), rgb.begin() + i);
}

Rgb Image::at(int x, int y) const {
  const size_t i = (static_cast<size_t>(y) * width + x) * 3;
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

void Image::set(int x, int y, Rgb c) {
  if (!inside(x, y)) return;
  const size_t i = (static_cast<size_t>(y) * width + x) * 3;
  rgb[i] = c[0], rgb[i + 1] = c[1], rgb[i + 2] = c[2];
}

void Image::fill_rect(int x, int y, int w, int h, Rgb c) {
  for (int v = y; v < y + h; ++v)
    for (int u = x; u < x + w; ++u) set(u, v, c);
}

void Image::paste(const Image& other, int x, int y) {
  for (int v = 0; v < other.height; ++v)
    for (int u = 0; u < other.width; ++u) set(x + u, y + v, other.at(u, v));
}

// libpng's simplified API (png_image, libpng >= 1.6).
void write_png(const std::string& path, const Image& image) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  if (!png_image_write_to_file(&png, path.c_str(), 0, image.rgb.data(), 0, nullptr))
    throw Error("cannot write PNG " + path + ": " + png.message);
}

Image read_png(const std::string& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) throw Error("cannot read PNG " + path + ": " + png.message);
  png.format = PNG_FORMAT_RGB;
  Image image(static_cast<int>(png.width), static_cast<int>(png.height), {0, 0, 0});
  if (!png_image_finish_read(&png, nullptr, image.rgb.data(), 0, nullptr))
    throw Error("cannot read PNG " + path + ": " + png.message);
  return image;
}

}  // namespace robicp::view
