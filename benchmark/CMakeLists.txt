# Speed and accuracy are measured here, never in unit tests. Each bench_*.cpp is its own program
# (Google Benchmark or a harness printing a table); the figures are recorded in benchmark/README.md.
find_package(benchmark REQUIRED)
include(${PROJECT_SOURCE_DIR}/cmake/pmorph_test_data.cmake)
file(GLOB PMORPH_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
# bench_openvdb needs OpenVDB (optional, benchmark only: scripts/install-deps --benchmarks).
list(REMOVE_ITEM PMORPH_BENCH_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_openvdb.cpp)
foreach(source ${PMORPH_BENCH_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE PMORPH_CGAL_DATA_DIR="${PMORPH_CGAL_DATA_DIR}")
  target_link_libraries(${name} PRIVATE pmorph::pmorph benchmark::benchmark)
  set_target_properties(${name} PROPERTIES EXCLUDE_FROM_ALL ON)
endforeach()

# OpenVDB, found by hand: Debian's FindOpenVDB.cmake makes Boost.Iostreams (and more) REQUIRED, which would
# fail the whole configure on a machine with the headers but not those; here a missing piece only drops the target.
find_path(PMORPH_OPENVDB_INCLUDE_DIR openvdb/openvdb.h)
find_library(PMORPH_OPENVDB_LIBRARY openvdb)
find_library(PMORPH_IMATH_LIBRARY NAMES Imath Imath-3_1)
if(PMORPH_OPENVDB_INCLUDE_DIR AND PMORPH_OPENVDB_LIBRARY AND PMORPH_IMATH_LIBRARY)
  message(STATUS "OpenVDB found (${PMORPH_OPENVDB_LIBRARY}): target bench_openvdb")
  add_executable(bench_openvdb bench_openvdb.cpp)
  target_include_directories(bench_openvdb PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PMORPH_OPENVDB_INCLUDE_DIR})
  target_compile_definitions(bench_openvdb PRIVATE PMORPH_CGAL_DATA_DIR="${PMORPH_CGAL_DATA_DIR}")
  target_link_libraries(bench_openvdb PRIVATE pmorph::pmorph ${PMORPH_OPENVDB_LIBRARY} ${PMORPH_IMATH_LIBRARY})
  set_target_properties(bench_openvdb PROPERTIES EXCLUDE_FROM_ALL ON)
else()
  message(STATUS "OpenVDB not found: no bench_openvdb (optional; scripts/install-deps --benchmarks)")
endif()
