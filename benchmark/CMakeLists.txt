# Speed and accuracy are measured here, never in unit tests. Each bench_*.cpp is its own program
# (Google Benchmark or a harness printing a table); the figures are recorded in benchmark/README.md.
find_package(benchmark REQUIRED)
include(${PROJECT_SOURCE_DIR}/cmake/pmorph_test_data.cmake)
file(GLOB PMORPH_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(source ${PMORPH_BENCH_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE PMORPH_CGAL_DATA_DIR="${PMORPH_CGAL_DATA_DIR}")
  target_link_libraries(${name} PRIVATE pmorph::pmorph benchmark::benchmark)
  set_target_properties(${name} PROPERTIES EXCLUDE_FROM_ALL ON)
endforeach()
