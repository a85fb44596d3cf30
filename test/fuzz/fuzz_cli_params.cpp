// libFuzzer target for the pmorph CLI's parameter parsers. The first byte picks the parser, the rest is the
// option's text:
//   0 parse_size (--size, --spacing, ...)      1 the --se element names (make_structuring_element)
//   2 --camera with --fov/--near/--far            3 --transform-a/-b (16 numbers, affine)
//   4 --steps (chain spec, OP:ELEMENT:SIZE,...)
// Bad text must give Usage_error or Parameter_error (exit 2 / 1 in the CLI); anything else (a crash, a
// sanitizer report, another exception, or an accepted value that breaks the parser's promise: a size
// that is not positive and finite once resolved, an element or a camera giving non-finite numbers, a
// transform producing non-finite points) is a bug: abort.
#include "camera_options.h"
#include "cli.h"
#include "morphology_options.h"

#include <pmorph/render/camera.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <variant>

namespace {

using namespace pmorph;
using namespace pmorph::cli;

void check(bool condition) {
  if (!condition) std::abort();
}

const Vector3 directions[] = {Vector3(1, 0, 0), Vector3(0, -1, 0), Vector3(0, 0, 1),
                              Vector3(1, 1, 1).normalized(), Vector3(-0.3, 0.2, -0.93).normalized()};

void check_element(const Any_structuring_element& element, double s) {
  check(std::abs(scale_of(element) - s) <= 1e-12 * s);
  std::visit(
      [&](const auto& e) {
        for (const Vector3& d : directions) {
          const double h = e.extent(d);
          const Vector3 b = e.support_point(d);
          check(std::isfinite(h) && h > 0 && b.allFinite());
          // The support point lies on the boundary and realises the extent.
          check(std::abs(e.value(b)) <= 1e-6 * s);
          check(std::abs(b.dot(d) - h) <= 1e-6 * s);
        }
      },
      element);
}

void fuzz_size(const std::string& text) {
  const Size_value size = parse_size(text, "--size");
  for (double diagonal : {1e-6, 1.0, 1e6}) {
    const double value = size.resolve(diagonal);
    check(value > 0 && std::isfinite(value));
  }
}

void fuzz_element(const std::string& text) {
  if (text.rfind("points:", 0) == 0) return;  // reads a file: the reader fuzzers cover it
  check_element(make_structuring_element(text, 0.25, "--se"), 0.25);
}

void fuzz_camera(const std::string& text) {
  // "camera|fov|near|far": empty fields are options not given.
  Camera_options options;
  std::string fields[4];
  std::size_t k = 0;
  for (char c : text) {
    if (c == '|' && k < 3) ++k;
    else fields[k] += c;
  }
  options.camera = fields[0];
  auto number = [](const std::string& f, std::optional<double>& out) {
    if (f.empty()) return;
    char* end = nullptr;
    const double v = std::strtod(f.c_str(), &end);
    if (end == f.c_str() + f.size()) out = v;
  };
  number(fields[1], options.fov);
  number(fields[2], options.near_plane);
  number(fields[3], options.far_plane);
  const Camera camera = make_camera(options, Vector3(-1, -1, -1), Vector3(1, 1, 1), std::nullopt);
  const Camera_view view(camera);  // validates again; its frame must be finite
  double px = 0, py = 0;
  view.to_pixel(view.to_view(camera.centre), px, py);
  check(std::isfinite(px) && std::isfinite(py));
}

void fuzz_transform(const std::string& text) {
  Oriented_point_cloud cloud;
  cloud.push_back(Vector3(1, 2, 3), Vector3(0, 0, 1));
  cloud.push_back(Vector3(-1e3, 0.5, 1e-3), Vector3(1, 0, 0));
  apply_affine_transform(cloud, text, "--transform-a");
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    check(cloud.points[i].allFinite());
    check(std::abs(cloud.normals[i].norm() - 1) < 1e-9);
  }
}

void fuzz_steps(const std::string& text) {
  const Morphology_sequence sequence = parse_steps(text, 2.0, [](const std::string& spec, double s) {
    if (spec.rfind("points:", 0) == 0) throw Usage_error("points: not fuzzed");
    return make_structuring_element(spec, s, "--steps");
  });
  check(!sequence.empty());
  for (const Morphology_step& step : sequence) check_element(step.element, scale_of(step.element));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    switch (data[0] % 5) {
      case 0: fuzz_size(text); break;
      case 1: fuzz_element(text); break;
      case 2: fuzz_camera(text); break;
      case 3: fuzz_transform(text); break;
      default: fuzz_steps(text); break;
    }
  } catch (const Usage_error&) {
  } catch (const Parameter_error&) {
  }
  return 0;
}
