// libFuzzer target for pmorph's readers: PMORPH_FUZZ_FORMAT (".ply", ".xyz", ".off", ".obj", ".stl") picks
// the parser. Any outcome other than a result satisfying the readers' guarantees or a pmorph::Input_error
// (a crash, a sanitizer report, another exception, a non-finite point, a bad index) is a bug.
#include "io/io_util.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

namespace {

void check(bool condition) {
  if (!condition) std::abort();
}

void check_cloud(const pmorph::Oriented_point_cloud& cloud, bool has_normals) {
  check(!cloud.points.empty());
  check(cloud.normals.size() == (has_normals ? cloud.points.size() : 0));
  for (const auto& p : cloud.points) check(std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()));
  for (const auto& n : cloud.normals) check(std::abs(n.norm() - 1) < 1e-12);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string format = PMORPH_FUZZ_FORMAT;
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    if (format == ".xyz") {
      bool normals = false;
      check_cloud(pmorph::io_internal::parse_xyz("fuzz.xyz", bytes, normals), normals);
    } else {
      if (format == ".ply") {
        pmorph::io_internal::Ply_data ply = pmorph::io_internal::parse_ply("fuzz.ply", bytes, false);
        check_cloud(ply.cloud, ply.has_normals);
      }
      if (format != ".ply" || bytes.find("face") != std::string::npos) {
        pmorph::Triangle_soup soup = pmorph::io_internal::parse_triangle_soup("fuzz" + format, format, bytes);
        check(!soup.triangles.empty());
        for (const auto& t : soup.triangles)
          for (std::size_t v : t) check(v < soup.vertices.size());
        for (const auto& p : soup.vertices) check(std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()));
      }
    }
  } catch (const pmorph::Input_error&) {
  }
  return 0;
}
