// pmorph (compiled part): line plots for the benchmark figures, drawn with the package's own PNG writer.
#ifndef PMORPH_SRC_COLLISION_BENCHMARK_PLOT_H
#define PMORPH_SRC_COLLISION_BENCHMARK_PLOT_H

#include <pmorph/render/image.h>

#include <string>
#include <vector>

namespace pmorph::internal {

struct Plot_series {
  std::vector<double> x, y;
  Rgb colour;
  bool dashed = false;
};

/// A W x H line plot of the series on axes spanning their range (y from 0), with grid lines and numeric
/// tick labels (a 3 x 5 pixel digit font: the legend and axis names go in the caption of the document).
Image plot_lines(const std::vector<Plot_series>& series, int width = 640, int height = 400);

}  // namespace pmorph::internal

#endif  // PMORPH_SRC_COLLISION_BENCHMARK_PLOT_H
