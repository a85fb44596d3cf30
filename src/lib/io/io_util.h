// Shared pieces of pmorph's readers: whole-file loading, locale-free number parsing, a line-aware tokenizer
// and error messages that name the file and the place.
#ifndef PMORPH_SRC_LIB_IO_IO_UTIL_H
#define PMORPH_SRC_LIB_IO_IO_UTIL_H

#include <pmorph/error.h>
#include <pmorph/internal/parallel.h>
#include <pmorph/point_cloud.h>
#include <pmorph/triangle_soup.h>

#include <charconv>
#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>

namespace pmorph::io_internal {

/// Reports `fraction` to `callback` (when there is one); Operation_cancelled naming `path` when it asks to
/// stop.
inline void report_progress(const Progress_callback& callback, double fraction, const std::string& path) {
  if (callback && !callback(fraction)) throw Operation_cancelled(path + ": reading cancelled");
}

/// The readers poll their callback every this many lines or elements: about 10 ms of parsing for the
/// slowest records (a text line of 6 numbers takes ~1.5 us; 65536 of them, the interval before, ~100 ms).
constexpr std::size_t items_between_polls = std::size_t(1) << 13;

/// The whole file. Input_error when it is missing, a directory or unreadable. Read in chunks of a few MB,
/// with `callback` told the fraction read before each (Operation_cancelled when it stops).
std::string read_file(const std::string& path, const Progress_callback& callback = {});

/// Lower-case extension with its dot (".ply"), empty when there is none.
std::string extension(const std::string& path);

[[noreturn]] inline void fail(const std::string& path, const std::string& message) {
  throw Input_error(path + ": " + message);
}

/// Parses the whole token as a double (decimal or scientific, "nan"/"inf" accepted so that they can be
/// reported as non-finite rather than as garbage). No locale, no allocation.
inline bool parse_double(std::string_view token, double& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && end == token.data() + token.size() && !token.empty();
}

inline bool parse_index(std::string_view token, long long& value) {
  auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && end == token.data() + token.size() && !token.empty();
}

/// Whitespace-separated tokens of a text, tracking line numbers; '#' starts a comment to the end of the
/// line when `comments` is set.
class Tokenizer {
 public:
  Tokenizer(std::string_view text, std::size_t offset, std::size_t first_line, bool comments)
      : text_(text), pos_(offset), line_(first_line), comments_(comments) {}

  /// Next token anywhere after the current position (crossing lines); false at the end of the text.
  bool next(std::string_view& token) {
    skip(true);
    return take(token);
  }
  /// Next token on the current line only; false at the end of the line.
  bool next_on_line(std::string_view& token) {
    skip(false);
    return take(token);
  }
  /// Moves to the start of the next line (skipping what remains of this one).
  bool next_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    if (pos_ >= text_.size()) return false;
    ++pos_;
    ++line_;
    return true;
  }
  /// Skips blank and comment lines; false at the end of the text.
  bool skip_blank_lines() {
    for (;;) {
      skip(false);
      if (pos_ >= text_.size()) return false;
      if (text_[pos_] != '\n') return true;
      next_line();
    }
  }
  bool at_end() {
    skip(true);
    return pos_ >= text_.size();
  }
  std::size_t line() const { return line_; }
  /// Offset of the next character in the text.
  std::size_t position() const { return pos_; }

 private:
  void skip(bool cross_lines) {
    while (pos_ < text_.size()) {
      char c = text_[pos_];
      if (c == '\n') {
        if (!cross_lines) return;
        ++line_;
        ++pos_;
      } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
        ++pos_;
      } else if (comments_ && c == '#') {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
      } else {
        return;
      }
    }
  }
  bool take(std::string_view& token) {
    std::size_t begin = pos_;
    while (pos_ < text_.size()) {
      char c = text_[pos_];
      if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v' || (comments_ && c == '#'))
        break;
      ++pos_;
    }
    token = text_.substr(begin, pos_ - begin);
    return pos_ > begin;
  }

  std::string_view text_;
  std::size_t pos_;
  std::size_t line_;
  bool comments_;
};

inline std::string quoted(std::string_view token) {
  constexpr std::size_t max = 40;
  std::string s(token.substr(0, max));
  if (token.size() > max) s += "...";
  return "'" + s + "'";
}

inline bool is_finite(const Vector3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

/// Checks a normal read from a file and returns it normalised; `where` names the element for the message.
inline Vector3 checked_normal(const std::string& path, const std::string& where, const Vector3& n) {
  if (!is_finite(n)) fail(path, where + ": non-finite normal");
  double length = n.norm();
  if (!(length > 0) || !std::isfinite(length)) fail(path, where + ": zero normal");
  // Already unit (as pmorph writes them): keep the exact bits so that files round-trip.
  return std::abs(length - 1) <= 4e-16 ? n : Vector3(n / length);
}

/// Result of pmorph's own PLY parser: vertex positions, normals when present, faces when present.
struct Ply_data {
  std::string format;  // "ascii", "binary_little_endian", "binary_big_endian"
  Oriented_point_cloud cloud;
  bool has_normals = false;
  std::vector<std::vector<std::size_t>> faces;
};
/// Parses a PLY file held in `bytes`. `want_faces` keeps the face lists (for meshes). `callback` gets the
/// fraction of the bytes parsed every items_between_polls elements (Operation_cancelled when it stops).
Ply_data parse_ply(const std::string& path, const std::string& bytes, bool want_faces,
                   const Progress_callback& callback = {});

/// Parses XYZ/PWN text (`x y z` or `x y z nx ny nz` lines); `has_normals` tells which. `callback` as for
/// parse_ply, every items_between_polls lines.
Oriented_point_cloud parse_xyz(const std::string& path, const std::string& text, bool& has_normals,
                               const Progress_callback& callback = {});

/// Parses a mesh file held in `bytes`; `ext` (".off", ".obj", ".stl", ".ply") chooses the format.
Triangle_soup parse_triangle_soup(const std::string& path, const std::string& ext, const std::string& bytes,
                                  const Progress_callback& callback = {});

}  // namespace pmorph::io_internal

#endif  // PMORPH_SRC_LIB_IO_IO_UTIL_H
