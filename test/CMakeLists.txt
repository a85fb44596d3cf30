find_package(GTest REQUIRED)
include(GoogleTest)
include(${PROJECT_SOURCE_DIR}/cmake/pmorph_test_data.cmake)

# One executable per test_*.cpp; tests must check geometry against independent references.
add_library(pmorph_test_support INTERFACE)
target_include_directories(pmorph_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(pmorph_test_support INTERFACE PMORPH_CGAL_DATA_DIR="${PMORPH_CGAL_DATA_DIR}"
                           PMORPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PMORPH_CLI_PATH="$<TARGET_FILE:pmorph_cli>")
target_link_libraries(pmorph_test_support INTERFACE pmorph::pmorph GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)

# One precompiled header of the third-party headers the suites share (gtest, nlohmann/json, the CGAL kernel,
# meshes, point sets, AABB trees, named parameters, Eigen, TBB), built once per tree by an empty object
# library with the suites' flags and reused by every suite. On by default with clang (the sanitizer trees
# of CI), whose precompiled header loads lazily; off with GCC, whose 650 MB header costs every suite about
# 6 s of CPU to load, more than the light suites save (figures: README, "CI time"). pmorph's own headers
# stay out of it, so a change to them rebuilds only the suites that include them. ccache caches these
# units with sloppiness pch_defines,time_macros (set in the top CMakeLists.txt).
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(PMORPH_TEST_PCH_DEFAULT ON)
else()
  set(PMORPH_TEST_PCH_DEFAULT OFF)
endif()
option(PMORPH_TEST_PCH "Compile the test suites with one precompiled header of their third-party headers"
       ${PMORPH_TEST_PCH_DEFAULT})
if(PMORPH_TEST_PCH)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/pmorph_test_pch.cpp "")
  add_library(pmorph_test_pch OBJECT ${CMAKE_CURRENT_BINARY_DIR}/pmorph_test_pch.cpp)
  target_link_libraries(pmorph_test_pch PRIVATE pmorph_test_support)
  pmorph_project_warnings(pmorph_test_pch)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    # Without it clang refuses a header that ccache restored into a tree whose sources have other mtimes.
    target_compile_options(pmorph_test_support INTERFACE "SHELL:-Xclang -fno-pch-timestamp")
  endif()
  target_precompile_headers(pmorph_test_pch PRIVATE
    <algorithm> <cmath> <filesystem> <fstream> <functional> <random> <sstream> <string> <vector>
    <gtest/gtest.h> <nlohmann/json.hpp> <Eigen/Dense> <tbb/parallel_for.h> <tbb/global_control.h>
    <CGAL/Exact_predicates_inexact_constructions_kernel.h> <CGAL/Named_function_parameters.h>
    <CGAL/boost/graph/named_params_helper.h> <CGAL/Surface_mesh.h> <CGAL/Point_set_3.h>
    <CGAL/AABB_tree.h> <CGAL/AABB_traits.h> <CGAL/AABB_face_graph_triangle_primitive.h>)
endif()

file(GLOB PMORPH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${PMORPH_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE pmorph_test_support)
  pmorph_project_warnings(${name})
  if(PMORPH_TEST_PCH)
    target_precompile_headers(${name} REUSE_FROM pmorph_test_pch)
  endif()
  if(name MATCHES "cli")  # the CLI suites run the built pmorph; the others need not wait for it
    add_dependencies(${name} pmorph_cli)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "CGAL_DATA_DIR=${PMORPH_CGAL_DATA_DIR}" LABELS unit)
endforeach()
