// The XYZ / PWN reader: one point a line, 3 or 6 numbers, the same on every line.
#include "io_util.h"

#include <algorithm>

namespace pmorph::io_internal {

Oriented_point_cloud parse_xyz(const std::string& path, const std::string& text, bool& has_normals,
                               const Progress_callback& callback) {
  Tokenizer tokens(text, 0, 1, false);
  Oriented_point_cloud cloud;
  // No reservation: nothing in an XYZ file announces a count, and growth is amortised.
  int columns = 0;  // 3 or 6, fixed by the first point line
  double v[7];
  std::size_t lines = 0;
  do {
    if (lines++ % items_between_polls == 0)
      report_progress(callback, double(tokens.position()) / double(std::max<std::size_t>(1, text.size())), path);
    if (!tokens.skip_blank_lines()) break;
    std::string_view token;
    int n = 0;
    while (tokens.next_on_line(token)) {
      if (n == 0 && token.front() == '#') break;
      if (n == 7) break;
      if (!io_internal::parse_double(token, v[n]))
        fail(path, "line " + std::to_string(tokens.line()) + ": not a number: " + quoted(token));
      ++n;
    }
    if (n == 0) continue;  // comment
    const std::string at = "line " + std::to_string(tokens.line()) + ": ";
    if (columns == 0) {
      if (n != 3 && n != 6) fail(path, at + "expected 'x y z' or 'x y z nx ny nz', found " + std::to_string(n) + " values");
      columns = n;
    } else if (n != columns) {
      fail(path, at + "expected " + std::to_string(columns) + " values like the first point line, found " +
                     (n == 7 ? std::string("more") : std::to_string(n)));
    }
    Vector3 p(v[0], v[1], v[2]);
    if (!io_internal::is_finite(p)) fail(path, at + "non-finite coordinate");
    cloud.points.push_back(p);
    if (columns == 6) cloud.normals.push_back(io_internal::checked_normal(path, "line " + std::to_string(tokens.line()), Vector3(v[3], v[4], v[5])));
  } while (tokens.next_line());
  if (cloud.points.empty()) fail(path, text.empty() ? "empty file" : "no point in the file");
  has_normals = columns == 6;
  return cloud;
}

}  // namespace pmorph::io_internal
