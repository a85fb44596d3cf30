#include "benchmark_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace pmorph::internal {

namespace {

// 3 x 5 glyphs, one row per 3-bit number (most significant bit left): digits, '.', '-'.
const char* glyph_chars = "0123456789.-";
const unsigned char glyphs[12][5] = {{7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7},
                                     {5, 5, 7, 1, 1}, {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1},
                                     {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7}, {0, 0, 0, 0, 2}, {0, 0, 7, 0, 0}};
constexpr int scale = 2;  // font pixels per glyph pixel

void put(Image& image, int x, int y, Rgb c) {
  if (x >= 0 && y >= 0 && x < image.width && y < image.height) image.at(x, y) = c;
}

void text(Image& image, int x, int y, const std::string& s, Rgb c) {
  for (char ch : s) {
    const char* g = std::find(glyph_chars, glyph_chars + 12, ch);
    if (g != glyph_chars + 12)
      for (int r = 0; r < 5; ++r)
        for (int b = 0; b < 3; ++b)
          if (glyphs[g - glyph_chars][r] & (4 >> b))
            for (int dy = 0; dy < scale; ++dy)
              for (int dx = 0; dx < scale; ++dx) put(image, x + b * scale + dx, y + r * scale + dy, c);
    x += 4 * scale;
  }
}

void line(Image& image, double x0, double y0, double x1, double y1, Rgb c, bool dashed, int thickness) {
  const int steps = int(std::max(std::abs(x1 - x0), std::abs(y1 - y0))) + 1;
  for (int k = 0; k <= steps; ++k) {
    if (dashed && (k / 6) % 2) continue;
    const double t = double(k) / steps;
    const int x = int(std::lround(x0 + t * (x1 - x0))), y = int(std::lround(y0 + t * (y1 - y0)));
    for (int dy = 0; dy < thickness; ++dy)
      for (int dx = 0; dx < thickness; ++dx) put(image, x + dx, y + dy, c);
  }
}

std::string label(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, std::abs(v) >= 10 || v == std::floor(v) ? "%.0f" : "%.1f", v);
  return buffer;
}

/// A "nice" tick step giving about `count` ticks over [0, range].
double tick_step(double range, int count) {
  const double raw = range / count, power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * power >= raw) return m * power;
  return 10 * power;
}

}  // namespace

Image plot_lines(const std::vector<Plot_series>& series, int width, int height) {
  Image image(width, height, Rgb{255, 255, 255});
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min, y_max = 0;
  for (const Plot_series& s : series)
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      x_min = std::min(x_min, s.x[k]);
      x_max = std::max(x_max, s.x[k]);
      if (std::isfinite(s.y[k])) y_max = std::max(y_max, s.y[k]);
    }
  if (!(x_max > x_min)) x_min = 0, x_max = 1;
  if (!(y_max > 0)) y_max = 1;
  const double y_step = tick_step(y_max, 5), x_step = tick_step(x_max - x_min, 10);
  y_max = std::ceil(y_max / y_step) * y_step;
  const int left = 60, right = width - 20, top = 20, bottom = height - 40;
  auto px = [&](double x) { return left + (x - x_min) / (x_max - x_min) * (right - left); };
  auto py = [&](double y) { return bottom - y / y_max * (bottom - top); };
  const Rgb grid{225, 225, 225}, axis{0, 0, 0};
  for (double y = 0; y <= y_max + 1e-9 * y_max; y += y_step) {
    line(image, left, py(y), right, py(y), grid, false, 1);
    const std::string s = label(y);
    text(image, left - 8 - int(s.size()) * 4 * scale, int(py(y)) - 5, s, axis);
  }
  for (double x = std::ceil(x_min / x_step) * x_step; x <= x_max + 1e-9; x += x_step) {
    line(image, px(x), top, px(x), bottom, grid, false, 1);
    const std::string s = label(x);
    text(image, int(px(x)) - int(s.size()) * 2 * scale, bottom + 8, s, axis);
  }
  line(image, left, bottom, right, bottom, axis, false, 1);
  line(image, left, top, left, bottom, axis, false, 1);
  for (const Plot_series& s : series)
    for (std::size_t k = 0; k + 1 < s.x.size(); ++k)
      if (std::isfinite(s.y[k]) && std::isfinite(s.y[k + 1]))
        line(image, px(s.x[k]), py(s.y[k]), px(s.x[k + 1]), py(s.y[k + 1]), s.colour, s.dashed, 2);
  return image;
}

}  // namespace pmorph::internal
