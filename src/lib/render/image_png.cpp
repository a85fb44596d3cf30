#include <pmorph/error.h>
#include <pmorph/render/image.h>

#include <png.h>

#include <cstddef>
#include <cstdio>
#include <memory>
#include <string>
#include <unistd.h>

namespace pmorph {

namespace {
struct File_closer {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, File_closer>;

[[noreturn]] void png_fail(png_structp png, png_const_charp message) {
  // libpng requires this handler not to return: unwind through its longjmp buffer.
  auto* text = static_cast<std::string*>(png_get_error_ptr(png));
  if (text) *text = message;
  png_longjmp(png, 1);
}
}  // namespace

void write_png(const std::string& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 || image.pixels.size() != std::size_t(image.width) * image.height)
    throw Input_error("write_png " + path + ": the image is empty or inconsistent");
  const std::string temporary = path + ".tmp" + std::to_string(::getpid());
  std::string error;
  {
    File file(std::fopen(temporary.c_str(), "wb"));
    if (!file) throw Input_error("write_png " + path + ": cannot open " + temporary + " for writing");
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, png_fail, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info) {
      png_destroy_write_struct(&png, &info);
      std::remove(temporary.c_str());
      throw Input_error("write_png " + path + ": libpng initialisation failed");
    }
    std::vector<png_bytep> rows(image.height);
    for (int y = 0; y < image.height; ++y)
      rows[y] = reinterpret_cast<png_bytep>(const_cast<Rgb*>(&image.pixels[std::size_t(y) * image.width]));
    if (setjmp(png_jmpbuf(png))) {
      png_destroy_write_struct(&png, &info);
      file.reset();
      std::remove(temporary.c_str());
      throw Input_error("write_png " + path + ": " + (error.empty() ? "libpng error" : error));
    }
    png_init_io(png, file.get());
    png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    png_write_image(png, rows.data());
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    if (std::fflush(file.get()) != 0) {
      file.reset();
      std::remove(temporary.c_str());
      throw Input_error("write_png " + path + ": write failed (disk full?)");
    }
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw Input_error("write_png " + path + ": cannot rename the temporary file into place");
  }
}

Image read_png(const std::string& path) {
  File file(std::fopen(path.c_str(), "rb"));
  if (!file) throw Input_error("read_png " + path + ": cannot open");
  std::string error;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &error, png_fail, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw Input_error("read_png " + path + ": libpng initialisation failed");
  }
  Image image;
  std::vector<png_byte> buffer;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw Input_error("read_png " + path + ": " + (error.empty() ? "not a PNG file" : error));
  }
  png_init_io(png, file.get());
  png_read_info(png, info);
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_strip_alpha(png);
  png_set_gray_to_rgb(png);
  png_read_update_info(png, info);
  const int w = int(png_get_image_width(png, info)), h = int(png_get_image_height(png, info));
  const std::size_t stride = png_get_rowbytes(png, info);
  buffer.resize(stride * h);
  std::vector<png_bytep> rows(h);
  for (int y = 0; y < h; ++y) rows[y] = buffer.data() + stride * y;
  png_read_image(png, rows.data());
  png_destroy_read_struct(&png, &info, nullptr);
  image = Image(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const png_bytep pixel = rows[y] + 3 * std::ptrdiff_t(x);
      image.at(x, y) = Rgb{pixel[0], pixel[1], pixel[2]};
    }
  return image;
}

}  // namespace pmorph
