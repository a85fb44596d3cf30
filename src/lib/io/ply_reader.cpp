// pmorph's PLY parser. CGAL's reader only says "false" on a bad file and trusts the header's counts; this one
// names the line or element that is wrong and never reserves more than the file's size can hold.
#include "io_util.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace pmorph::io_internal {

namespace {

enum class Scalar { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

bool scalar_from_name(std::string_view name, Scalar& type) {
  struct Entry {
    const char* name;
    Scalar type;
  };
  static const Entry table[] = {{"char", Scalar::int8},     {"int8", Scalar::int8},       {"uchar", Scalar::uint8},
                                {"uint8", Scalar::uint8},   {"short", Scalar::int16},     {"int16", Scalar::int16},
                                {"ushort", Scalar::uint16}, {"uint16", Scalar::uint16},   {"int", Scalar::int32},
                                {"int32", Scalar::int32},   {"uint", Scalar::uint32},     {"uint32", Scalar::uint32},
                                {"float", Scalar::float32}, {"float32", Scalar::float32}, {"double", Scalar::float64},
                                {"float64", Scalar::float64}};
  for (const Entry& e : table)
    if (name == e.name) {
      type = e.type;
      return true;
    }
  return false;
}

std::size_t scalar_size(Scalar type) {
  switch (type) {
    case Scalar::int8:
    case Scalar::uint8: return 1;
    case Scalar::int16:
    case Scalar::uint16: return 2;
    case Scalar::int32:
    case Scalar::uint32:
    case Scalar::float32: return 4;
    case Scalar::float64: return 8;
  }
  return 0;
}

bool is_integer(Scalar type) { return type != Scalar::float32 && type != Scalar::float64; }

struct Property {
  std::string name;
  bool is_list = false;
  Scalar count_type = Scalar::uint8;
  Scalar type = Scalar::float32;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
  std::size_t header_line = 0;
};

enum class Format { ascii, binary_little_endian, binary_big_endian };

bool host_is_little_endian() {
  const std::uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

/// Reads binary scalars with bounds checks; `where()` describes the current element for messages.
class Binary_cursor {
 public:
  Binary_cursor(const std::string& bytes, std::size_t offset, bool swap) : bytes_(bytes), pos_(offset), swap_(swap) {}
  bool read(Scalar type, double& value) {
    std::size_t n = scalar_size(type);
    if (bytes_.size() - pos_ < n) return false;
    unsigned char raw[8];
    std::memcpy(raw, bytes_.data() + pos_, n);
    pos_ += n;
    if (swap_) std::reverse(raw, raw + n);
    switch (type) {
      case Scalar::int8: value = static_cast<std::int8_t>(raw[0]); break;
      case Scalar::uint8: value = raw[0]; break;
      case Scalar::int16: value = load<std::int16_t>(raw); break;
      case Scalar::uint16: value = load<std::uint16_t>(raw); break;
      case Scalar::int32: value = load<std::int32_t>(raw); break;
      case Scalar::uint32: value = load<std::uint32_t>(raw); break;
      case Scalar::float32: value = load<float>(raw); break;
      case Scalar::float64: value = load<double>(raw); break;
    }
    return true;
  }
  std::size_t position() const { return pos_; }
  std::size_t remaining() const { return bytes_.size() - pos_; }

 private:
  template <typename T>
  static double load(const unsigned char* raw) {
    T v;
    std::memcpy(&v, raw, sizeof v);
    return static_cast<double>(v);
  }
  const std::string& bytes_;
  std::size_t pos_;
  bool swap_;
};

}  // namespace

Ply_data parse_ply(const std::string& path, const std::string& bytes, bool want_faces,
                   const Progress_callback& callback) {
  if (bytes.empty()) fail(path, "empty file");
  // --- header: lines up to "end_header", each ended by \n (or \r\n).
  std::size_t pos = 0, line_number = 0;
  auto next_header_line = [&](std::string_view& line) {
    if (pos >= bytes.size()) return false;
    std::size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) end = bytes.size();
    line = std::string_view(bytes).substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = std::min(bytes.size(), end + 1);
    ++line_number;
    return true;
  };
  std::string_view line;
  if (!next_header_line(line) || line != "ply")
    fail(path, "line 1: not a PLY file (the first line must be 'ply')");
  Format format = Format::ascii;
  bool have_format = false, have_end = false;
  std::vector<Element> elements;
  constexpr std::size_t max_header_lines = 100000;
  while (!have_end && next_header_line(line)) {
    if (line_number > max_header_lines) fail(path, "no end_header in the first 100000 lines");
    Tokenizer words(line, 0, line_number, false);
    std::string_view keyword;
    if (!words.next(keyword)) continue;
    const std::string at = "line " + std::to_string(line_number) + ": ";
    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "end_header") {
      have_end = true;
    } else if (keyword == "format") {
      std::string_view name, version;
      if (!words.next(name) || !words.next(version)) fail(path, at + "format line needs a format and a version");
      if (name == "ascii") format = Format::ascii;
      else if (name == "binary_little_endian") format = Format::binary_little_endian;
      else if (name == "binary_big_endian") format = Format::binary_big_endian;
      else fail(path, at + "unknown PLY format " + quoted(name));
      if (version != "1.0") fail(path, at + "unsupported PLY version " + quoted(version));
      have_format = true;
    } else if (keyword == "element") {
      std::string_view name, count;
      long long n = 0;
      if (!words.next(name) || !words.next(count) || !parse_index(count, n) || n < 0)
        fail(path, at + "element line needs a name and a non-negative count");
      elements.push_back({std::string(name), static_cast<std::uint64_t>(n), {}, line_number});
    } else if (keyword == "property") {
      if (elements.empty()) fail(path, at + "property before any element");
      Property p;
      std::string_view type, name;
      if (!words.next(type)) fail(path, at + "property line needs a type");
      if (type == "list") {
        std::string_view count_type, item_type;
        p.is_list = true;
        if (!words.next(count_type) || !words.next(item_type) || !scalar_from_name(count_type, p.count_type) ||
            !scalar_from_name(item_type, p.type) || !is_integer(p.count_type))
          fail(path, at + "list property needs an integer count type and an item type");
      } else if (!scalar_from_name(type, p.type)) {
        fail(path, at + "unknown property type " + quoted(type));
      }
      if (!words.next(name)) fail(path, at + "property line needs a name");
      p.name = std::string(name);
      elements.back().properties.push_back(p);
    } else {
      fail(path, at + "unknown header keyword " + quoted(keyword));
    }
  }
  if (!have_end) fail(path, "header has no end_header line (truncated file?)");
  if (!have_format) fail(path, "header has no format line");

  Ply_data data;
  data.format = format == Format::ascii                  ? "ascii"
                : format == Format::binary_little_endian ? "binary_little_endian"
                                                         : "binary_big_endian";
  const Element* vertex = nullptr;
  for (const Element& e : elements)
    if (e.name == "vertex") vertex = &e;
  if (!vertex) fail(path, "no 'vertex' element in the header");

  // Which properties carry what.
  auto find = [](const Element& e, std::initializer_list<const char*> names) -> int {
    for (std::size_t i = 0; i < e.properties.size(); ++i)
      for (const char* n : names)
        if (e.properties[i].name == n && !e.properties[i].is_list) return static_cast<int>(i);
    return -1;
  };
  const int ix = find(*vertex, {"x"}), iy = find(*vertex, {"y"}), iz = find(*vertex, {"z"});
  const int inx = find(*vertex, {"nx"}), iny = find(*vertex, {"ny"}), inz = find(*vertex, {"nz"});
  if (ix < 0 || iy < 0 || iz < 0)
    fail(path, "line " + std::to_string(vertex->header_line) + ": element vertex lacks scalar x, y or z");
  const int normal_count = (inx >= 0) + (iny >= 0) + (inz >= 0);
  if (normal_count != 0 && normal_count != 3)
    fail(path, "line " + std::to_string(vertex->header_line) + ": element vertex has some of nx, ny, nz but not all");
  data.has_normals = normal_count == 3;
  if (vertex->count == 0) fail(path, "the header announces 0 vertices: no points");

  const bool binary = format != Format::ascii;
  const std::size_t data_begin = pos;
  const std::size_t data_bytes = bytes.size() - data_begin;
  // Never trust a count for allocation: an element needs at least this many bytes in the file.
  auto affordable = [&](const Element& e) -> std::size_t {
    std::size_t min_bytes = 0;
    for (const Property& p : e.properties)
      min_bytes += binary ? scalar_size(p.is_list ? p.count_type : p.type) : 2;
    min_bytes = std::max<std::size_t>(min_bytes, 1);
    return static_cast<std::size_t>(std::min<std::uint64_t>(e.count, data_bytes / min_bytes));
  };

  std::vector<double> values;  // scalar properties of the current element
  Binary_cursor cursor(bytes, data_begin, binary && ((format == Format::binary_little_endian) != host_is_little_endian()));
  Tokenizer tokens(bytes, data_begin, line_number + 1, false);

  for (const Element& e : elements) {
    const bool is_vertex = &e == vertex;
    const bool is_face = want_faces && e.name == "face";
    int face_list = -1;
    if (is_face)
      for (std::size_t i = 0; i < e.properties.size(); ++i)
        if (e.properties[i].is_list && (e.properties[i].name == "vertex_indices" || e.properties[i].name == "vertex_index"))
          face_list = static_cast<int>(i);
    if (is_vertex) data.cloud.reserve(affordable(e));
    if (is_face && face_list >= 0) data.faces.reserve(affordable(e));
    values.assign(e.properties.size(), 0.0);
    for (std::uint64_t k = 0; k < e.count; ++k) {
      if (k % items_between_polls == 0)
        report_progress(callback, double(binary ? cursor.position() : tokens.position()) / double(bytes.size()), path);
      bool first_value = true;
      auto where = [&]() {
        std::string s = e.name + " " + std::to_string(k) + " of " + std::to_string(e.count);
        return binary ? s + " (byte " + std::to_string(cursor.position()) + ")" : "line " + std::to_string(tokens.line()) + ": " + s;
      };
      auto read_value = [&](Scalar type, const std::string& what, double& v) {
        if (binary) {
          if (!cursor.read(type, v))
            fail(path, where() + ": data ends inside " + what + " (truncated file, or the header's counts are wrong)");
          return;
        }
        // One element a line, as every PLY writer does: a short line is reported where it is.
        std::string_view token;
        const bool first = first_value;
        first_value = false;
        if (first ? !tokens.next(token) : !tokens.next_on_line(token)) {
          const std::string place = where();
          if (first || tokens.at_end())
            fail(path, place + ": data ends before " + what + " (truncated file, or the header's counts are wrong)");
          fail(path, place + ": line ends before " + what);
        }
        if (!parse_double(token, v)) fail(path, where() + ": " + what + " is not a number: " + quoted(token));
        if (is_integer(type) && (v != std::floor(v) || !std::isfinite(v)))
          fail(path, where() + ": " + what + " should be an integer, got " + quoted(token));
      };
      std::vector<std::size_t>* face = nullptr;
      for (std::size_t i = 0; i < e.properties.size(); ++i) {
        const Property& p = e.properties[i];
        if (!p.is_list) {
          read_value(p.type, "property '" + p.name + "'", values[i]);
          continue;
        }
        double count = 0;
        read_value(p.count_type, "the length of list '" + p.name + "'", count);
        if (count < 0) fail(path, where() + ": negative length of list '" + p.name + "'");
        // A float-typed length may hold anything: only whole counts a 32-bit index can reach are lengths.
        if (!(count <= 4294967295.0) || count != std::floor(count))
          fail(path, where() + ": invalid length of list '" + p.name + "' (" + std::to_string(count) + ")");
        const bool keep = is_face && static_cast<int>(i) == face_list;
        if (keep) {
          data.faces.emplace_back();
          face = &data.faces.back();
        }
        for (std::uint64_t j = 0; j < static_cast<std::uint64_t>(count); ++j) {
          double item = 0;
          read_value(p.type, "item " + std::to_string(j) + " of list '" + p.name + "'", item);
          if (keep) {
            if (item < 0 || item >= double(vertex->count))
              fail(path, where() + ": vertex index " + std::to_string(static_cast<long long>(item)) +
                             " out of range (" + std::to_string(vertex->count) + " vertices)");
            face->push_back(static_cast<std::size_t>(item));
          }
        }
      }
      std::string_view extra;
      if (!binary && tokens.next_on_line(extra))
        fail(path, where() + ": more values than the header declares for element '" + e.name + "': " + quoted(extra));
      if (is_vertex) {
        Vector3 p(values[ix], values[iy], values[iz]);
        if (!is_finite(p)) fail(path, where() + ": non-finite coordinate");
        Vector3 n = Vector3::Zero();
        if (data.has_normals) n = checked_normal(path, where(), Vector3(values[inx], values[iny], values[inz]));
        data.cloud.points.push_back(p);
        if (data.has_normals) data.cloud.normals.push_back(n);
      }
    }
  }
  if (binary) {
    if (cursor.remaining() != 0)
      fail(path, std::to_string(cursor.remaining()) +
                     " bytes after the last element: the header's counts do not match the data");
  } else {
    if (!tokens.at_end())
      fail(path, "line " + std::to_string(tokens.line()) +
                     ": data after the last element: the header's counts do not match the data");
  }
  return data;
}

}  // namespace pmorph::io_internal
