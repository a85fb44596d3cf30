// The one place tests find their data: CGAL's data set extracted into the build tree.
#ifndef PMORPH_TEST_TEST_DATA_H
#define PMORPH_TEST_TEST_DATA_H

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>

namespace pmorph_test {

/// Path of a file of CGAL's data set, e.g. cgal_data("meshes/fandisk.off"); empty when it is absent.
inline std::string cgal_data(const std::string& relative) {
  const char* env = std::getenv("CGAL_DATA_DIR");
  std::string path = std::string(env && *env ? env : PMORPH_CGAL_DATA_DIR) + "/" + relative;
  return std::ifstream(path).good() ? path : std::string();
}

}  // namespace pmorph_test

/// Skips the current test (with a reason) when a CGAL data file is missing.
#define PMORPH_REQUIRE_CGAL_DATA(var, relative)                                                  \
  const std::string var = pmorph_test::cgal_data(relative);                                      \
  if (var.empty()) GTEST_SKIP() << "CGAL data file " << (relative) << " not found (libcgal-demo)"

#endif  // PMORPH_TEST_TEST_DATA_H
