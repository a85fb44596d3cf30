// Triangle-soup readers for OFF, OBJ, STL and PLY faces, with messages naming the line or element.
#include <pmorph/io/read_triangle_mesh.h>

#include "io_util.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <functional>

namespace pmorph {

namespace {
using io_internal::fail;
using io_internal::quoted;

/// Fan triangulation of a polygon given as indices (already validated).
void add_polygon(Triangle_soup& soup, const std::vector<std::size_t>& polygon) {
  for (std::size_t i = 1; i + 1 < polygon.size(); ++i) soup.triangles.push_back({polygon[0], polygon[i], polygon[i + 1]});
}

/// Polls `callback` every items_between_polls records (vertices, faces, triangles) with the fraction done.
class Record_poll {
 public:
  Record_poll(const std::string& path, const Progress_callback& callback) : path_(path), callback_(callback) {}
  void operator()(double fraction) {
    if (callback_ && count_++ % io_internal::items_between_polls == 0)
      io_internal::report_progress(callback_, fraction, path_);
  }
  /// The fraction of `size` bytes at `position`.
  static double at(std::size_t position, std::size_t size) {
    return double(position) / double(std::max<std::size_t>(1, size));
  }

 private:
  const std::string& path_;
  const Progress_callback& callback_;
  std::size_t count_ = 0;
};

std::string line_at(std::size_t line) { return "line " + std::to_string(line) + ": "; }

Vector3 read_point(const std::string& path, io_internal::Tokenizer& tokens, const std::string& what) {
  Vector3 p;
  for (int c = 0; c < 3; ++c) {
    std::string_view token;
    if (!tokens.next_on_line(token)) fail(path, line_at(tokens.line()) + what + ": expected 3 coordinates");
    if (!io_internal::parse_double(token, p[c]))
      fail(path, line_at(tokens.line()) + what + ": coordinate is not a number: " + quoted(token));
  }
  if (!io_internal::is_finite(p)) fail(path, line_at(tokens.line()) + what + ": non-finite coordinate");
  return p;
}

Triangle_soup read_off(const std::string& path, const std::string& text, const Progress_callback& callback) {
  io_internal::Tokenizer tokens(text, 0, 1, true);
  Record_poll poll(path, callback);
  std::string_view token;
  if (!tokens.skip_blank_lines() || !tokens.next_on_line(token)) fail(path, "empty file");
  // OFF, COFF, NOFF, CNOFF, NCOFF, STOFF...: the prefixes only add per-vertex values, which are skipped.
  if (token.size() < 3 || token.substr(token.size() - 3) != "OFF" || token.find('4') != std::string_view::npos ||
      token.find('n') != std::string_view::npos)
    fail(path, "line 1: not an OFF file (expected 'OFF', 'COFF', 'NOFF'..., got " + quoted(token) + ")");
  long long counts[3] = {0, 0, 0};
  int got = 0;
  while (got < 3) {
    if (!tokens.next_on_line(token)) {
      if (!tokens.next_line() || !tokens.skip_blank_lines()) fail(path, "missing vertex and face counts");
      continue;
    }
    if (token == "BINARY") fail(path, line_at(tokens.line()) + "binary OFF is not supported");
    if (!io_internal::parse_index(token, counts[got]) || counts[got] < 0)
      fail(path, line_at(tokens.line()) + "expected a non-negative count, got " + quoted(token));
    ++got;
  }
  const auto nv = static_cast<std::uint64_t>(counts[0]), nf = static_cast<std::uint64_t>(counts[1]);
  if (nv == 0 || nf == 0) fail(path, "the header announces no vertex or no face");
  Triangle_soup soup;
  // A vertex line needs at least 6 bytes ("0 0 0\n"), a face line 8: reserve no more than that allows.
  soup.vertices.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(nv, text.size() / 6)));
  soup.triangles.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(nf, text.size() / 8)));
  for (std::uint64_t i = 0; i < nv; ++i) {
    poll(Record_poll::at(tokens.position(), text.size()));
    tokens.next_line();
    if (!tokens.skip_blank_lines())
      fail(path, "data ends at vertex " + std::to_string(i) + " of " + std::to_string(nv) + " (truncated file?)");
    soup.vertices.push_back(read_point(path, tokens, "vertex " + std::to_string(i)));
  }
  std::vector<std::size_t> polygon;
  for (std::uint64_t f = 0; f < nf; ++f) {
    poll(Record_poll::at(tokens.position(), text.size()));
    tokens.next_line();
    if (!tokens.skip_blank_lines())
      fail(path, "data ends at face " + std::to_string(f) + " of " + std::to_string(nf) + " (truncated file?)");
    const std::string what = line_at(tokens.line()) + "face " + std::to_string(f);
    long long n = 0;
    if (!tokens.next_on_line(token) || !io_internal::parse_index(token, n) || n < 3)
      fail(path, what + ": expected a vertex count of at least 3, got " + quoted(token));
    polygon.clear();
    for (long long j = 0; j < n; ++j) {
      long long index = -1;
      if (!tokens.next_on_line(token)) fail(path, what + ": expected " + std::to_string(n) + " vertex indices");
      if (!io_internal::parse_index(token, index) || index < 0 || static_cast<std::uint64_t>(index) >= nv)
        fail(path, what + ": vertex index " + quoted(token) + " out of range (" + std::to_string(nv) + " vertices)");
      polygon.push_back(static_cast<std::size_t>(index));
    }
    add_polygon(soup, polygon);  // trailing colour values on the line are allowed and skipped
  }
  tokens.next_line();
  if (!tokens.at_end())
    fail(path, line_at(tokens.line()) + "data after the last face: the header's counts do not match the data");
  return soup;
}

Triangle_soup read_obj(const std::string& path, const std::string& text, const Progress_callback& callback) {
  io_internal::Tokenizer tokens(text, 0, 1, true);
  Record_poll poll(path, callback);
  Triangle_soup soup;
  std::vector<std::size_t> polygon;
  std::vector<long long> raw;
  std::vector<std::pair<std::vector<long long>, std::size_t>> faces;
  // Progress: the lines 0-80 % (by bytes), the faces' indices 80-100 %.
  do {
    poll(0.8 * Record_poll::at(tokens.position(), text.size()));
    if (!tokens.skip_blank_lines()) break;
    std::string_view keyword, token;
    tokens.next_on_line(keyword);
    if (keyword == "v") {
      soup.vertices.push_back(read_point(path, tokens, "vertex " + std::to_string(soup.vertices.size())));
    } else if (keyword == "f") {
      raw.clear();
      while (tokens.next_on_line(token)) {
        long long index = 0;
        std::string_view number = token.substr(0, token.find('/'));  // v, v/vt, v//vn, v/vt/vn
        if (!io_internal::parse_index(number, index) || index == 0)
          fail(path, line_at(tokens.line()) + "bad vertex reference " + quoted(token));
        // Negative indices count back from the last vertex defined so far.
        if (index < 0) index += static_cast<long long>(soup.vertices.size()) + 1;
        if (index <= 0) fail(path, line_at(tokens.line()) + "vertex reference " + quoted(token) + " before any vertex");
        raw.push_back(index - 1);
      }
      if (raw.size() < 3) fail(path, line_at(tokens.line()) + "a face needs at least 3 vertices");
      faces.emplace_back(raw, tokens.line());
    }  // vt, vn, g, o, s, usemtl, mtllib, l, p...: not geometry we sample
  } while (tokens.next_line());
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const auto& [indices, line] = faces[f];
    poll(0.8 + 0.2 * double(f) / double(faces.size()));
    polygon.clear();
    for (long long index : indices) {
      if (static_cast<std::size_t>(index) >= soup.vertices.size())
        fail(path, line_at(line) + "vertex index " + std::to_string(index + 1) + " out of range (" +
                       std::to_string(soup.vertices.size()) + " vertices)");
      polygon.push_back(static_cast<std::size_t>(index));
    }
    add_polygon(soup, polygon);
  }
  if (soup.vertices.empty()) fail(path, "no vertex ('v' line) in the file");
  if (soup.triangles.empty()) fail(path, "no face ('f' line) in the file");
  return soup;
}

Triangle_soup read_stl(const std::string& path, const std::string& bytes, const Progress_callback& callback) {
  if (bytes.empty()) fail(path, "empty file");
  Record_poll poll(path, callback);
  Triangle_soup soup;
  // Binary STL: 80-byte header, uint32 count, 50 bytes a triangle. Many binary files also start with
  // "solid", so the size decides.
  if (bytes.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);  // little-endian by definition; pmorph targets little-endian hosts
    if (bytes.size() == 84 + 50 * std::uint64_t(n)) {
      if (n == 0) fail(path, "binary STL with no triangle");
      soup.vertices.reserve(3 * std::size_t(n));
      soup.triangles.reserve(n);
      for (std::uint32_t t = 0; t < n; ++t) {
        poll(Record_poll::at(84 + 50 * std::size_t(t), bytes.size()));
        const char* record = bytes.data() + 84 + 50 * std::size_t(t) + 12;  // skip the stored normal
        for (int v = 0; v < 3; ++v) {
          float xyz[3];
          std::memcpy(xyz, record + 12 * std::size_t(v), 12);
          Vector3 p(xyz[0], xyz[1], xyz[2]);
          if (!io_internal::is_finite(p)) fail(path, "triangle " + std::to_string(t) + ": non-finite coordinate");
          soup.vertices.push_back(p);
        }
        soup.triangles.push_back({3 * std::size_t(t), 3 * std::size_t(t) + 1, 3 * std::size_t(t) + 2});
      }
      return soup;
    }
  }
  if (bytes.compare(0, 5, "solid") != 0) {
    if (bytes.size() >= 84)
      fail(path, "binary STL whose size (" + std::to_string(bytes.size()) + " bytes) does not match its triangle count");
    fail(path, "not an STL file (too short for binary, and no 'solid' keyword)");
  }
  io_internal::Tokenizer tokens(bytes, 0, 1, false);
  std::string_view token;
  auto expect = [&](std::string_view word) {
    if (!tokens.next(token)) fail(path, line_at(tokens.line()) + "file ends where '" + std::string(word) + "' was expected (truncated?)");
    if (token != word) fail(path, line_at(tokens.line()) + "expected '" + std::string(word) + "', got " + quoted(token));
  };
  while (tokens.next(token)) {
    if (token == "solid") {
      tokens.next_line();  // the solid's name
      continue;
    }
    if (token == "endsolid") {
      tokens.next_line();
      continue;
    }
    poll(Record_poll::at(tokens.position(), bytes.size()));
    if (token != "facet") fail(path, line_at(tokens.line()) + "expected 'facet', got " + quoted(token));
    tokens.next_line();  // "normal nx ny nz": orientation comes from the vertex order
    expect("outer");
    expect("loop");
    for (int v = 0; v < 3; ++v) {
      expect("vertex");
      soup.vertices.push_back(read_point(path, tokens, "triangle " + std::to_string(soup.triangles.size())));
    }
    expect("endloop");
    expect("endfacet");
    std::size_t b = soup.vertices.size() - 3;
    soup.triangles.push_back({b, b + 1, b + 2});
  }
  if (soup.triangles.empty()) fail(path, "no facet in the file");
  return soup;
}

}  // namespace

Triangle_soup read_triangle_soup(const std::string& path, const std::function<bool(double)>& callback) {
  const std::string ext = io_internal::extension(path);
  if (ext != ".off" && ext != ".obj" && ext != ".stl" && ext != ".ply")
    fail(path, "unknown mesh extension '" + ext + "' (expected .off, .obj, .stl or .ply)");
  // Progress: loading 0-30 %, parsing 30-100 %.
  Progress_callback loading, parsing;
  if (callback) {
    loading = [&callback](double f) { return callback(0.3 * f); };
    parsing = [&callback](double f) { return callback(0.3 + 0.7 * f); };
  }
  return io_internal::parse_triangle_soup(path, ext, io_internal::read_file(path, loading), parsing);
}

Triangle_soup io_internal::parse_triangle_soup(const std::string& path, const std::string& ext, const std::string& bytes,
                                               const Progress_callback& callback) {
  if (bytes.empty()) fail(path, "empty file");
  if (ext == ".off") return read_off(path, bytes, callback);
  if (ext == ".obj") return read_obj(path, bytes, callback);
  if (ext == ".stl") return read_stl(path, bytes, callback);
  io_internal::Ply_data ply = io_internal::parse_ply(path, bytes, true, callback);
  Triangle_soup soup;
  soup.vertices = std::move(ply.cloud.points);
  Record_poll poll(path, callback);
  for (std::size_t f = 0; f < ply.faces.size(); ++f) {
    poll(1.0);
    if (ply.faces[f].size() < 3) fail(path, "face " + std::to_string(f) + ": fewer than 3 vertices");
    add_polygon(soup, ply.faces[f]);
  }
  if (soup.triangles.empty()) fail(path, "no face in the file (a point cloud, not a mesh)");
  return soup;
}

}  // namespace pmorph
