// pmorph: an 8-bit RGB image and its PNG writer (libpng).
#ifndef PMORPH_RENDER_IMAGE_H
#define PMORPH_RENDER_IMAGE_H

#include <cstdint>
#include <string>
#include <vector>

namespace pmorph {

/// An 8-bit colour.
struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

/// \ingroup PkgPmorphRef
/// A W x H RGB image, rows from top to bottom.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<Rgb> pixels;

  Image() = default;
  Image(int w, int h, Rgb fill = Rgb{255, 255, 255}) : width(w), height(h), pixels(std::size_t(w) * h, fill) {}
  Rgb& at(int x, int y) { return pixels[std::size_t(y) * width + x]; }
  const Rgb& at(int x, int y) const { return pixels[std::size_t(y) * width + x]; }
};

/// Writes `image` as an 8-bit RGB PNG. The file is written under a temporary name in the same directory and
/// renamed, so a reader never sees a half-written picture. Throws Input_error naming the path on failure.
void write_png(const std::string& path, const Image& image);

/// Reads an 8-bit RGB or RGBA PNG (alpha dropped) written by write_png or another program; throws Input_error.
Image read_png(const std::string& path);

}  // namespace pmorph

#endif  // PMORPH_RENDER_IMAGE_H
