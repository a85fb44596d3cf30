cmake_minimum_required(VERSION 3.16)
project(pmorph VERSION 0.1.0 DESCRIPTION "Point Morphology and TLDI collision for CGAL point sets" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PMORPH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PMORPH_BUILD_EXAMPLES "Build the examples (run as tests)" ON)
option(PMORPH_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(PMORPH_WERROR "Treat warnings in project code as errors" OFF)
option(PMORPH_FUZZ "Build the libFuzzer targets (readers, CLI parameters; clang, ASan+UBSan; scripts/fuzz)" OFF)
set(PMORPH_SANITIZE "" CACHE STRING "Sanitizers for project code, comma-separated: address,undefined or thread")
if(PMORPH_FUZZ AND NOT PMORPH_SANITIZE MATCHES "address")
  message(FATAL_ERROR "PMORPH_FUZZ needs -DPMORPH_SANITIZE=address,undefined (the fuzzers link the library)")
endif()

# CGAL templates compile slowly: reuse objects across clean builds when ccache is there (unless another
# launcher is given, e.g. a timing wrapper through the CMAKE_CXX_COMPILER_LAUNCHER environment variable).
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  # The test suites use a precompiled header (test/CMakeLists.txt): ccache caches the header and the units
  # that include it only with sloppiness pch_defines,time_macros, added here to what ccache's own
  # configuration already has.
  execute_process(COMMAND ${CCACHE_PROGRAM} --get-config sloppiness OUTPUT_VARIABLE PMORPH_CCACHE_SLOPPINESS
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  string(REPLACE "," ";" PMORPH_CCACHE_SLOPPINESS "${PMORPH_CCACHE_SLOPPINESS}")
  list(APPEND PMORPH_CCACHE_SLOPPINESS pch_defines time_macros)
  list(REMOVE_DUPLICATES PMORPH_CCACHE_SLOPPINESS)
  list(JOIN PMORPH_CCACHE_SLOPPINESS "," PMORPH_CCACHE_SLOPPINESS)
  # env(1) rather than `cmake -E env`: 8 ms of CPU a compile instead of 50 ms.
  find_program(PMORPH_ENV_PROGRAM env)
  if(NOT PMORPH_ENV_PROGRAM)
    set(PMORPH_ENV_PROGRAM ${CMAKE_COMMAND} -E env)
  endif()
  set(CMAKE_CXX_COMPILER_LAUNCHER ${PMORPH_ENV_PROGRAM} CCACHE_SLOPPINESS=${PMORPH_CCACHE_SLOPPINESS} ${CCACHE_PROGRAM})
endif()
# lld links the ~60 executables of a CI run (tests, examples, fuzzers; -g objects in the sanitizer trees)
# in a fraction of GNU ld's CPU time; GNU ld stays the fallback when lld is not installed.
option(PMORPH_USE_LLD "Link with lld (ld.lld) when it is installed" ON)
if(PMORPH_USE_LLD)
  find_program(PMORPH_LLD_PROGRAM ld.lld)
  if(PMORPH_LLD_PROGRAM)
    add_link_options(-fuse-ld=lld)
  endif()
endif()

find_package(CGAL REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
include(CGAL_Eigen3_support)
find_package(TBB REQUIRED)
include(CGAL_TBB_support)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PNG REQUIRED)

include(cmake/pmorph_warnings.cmake)
# Before any target uses CMAKE_INSTALL_INCLUDEDIR: on a first configure it is only defined from here on.
include(GNUInstallDirs)

# The library: public headers plus a compiled part (I/O, PNG, the double-precision engines),
# so that users and our own tests do not re-instantiate the heavy CGAL code in every unit.
file(GLOB_RECURSE PMORPH_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/lib/*.cpp)
add_library(pmorph STATIC ${PMORPH_LIB_SOURCES})
add_library(pmorph::pmorph ALIAS pmorph)
# CGAL 5.5's jet_estimate_normals binds its callback (or the default std::function) to a reference to a
# temporary (jet_estimate_normals.h:209) and uses it at line 236: ASan's use-after-scope check stops there,
# in CGAL's code. That check is turned off for the one file that calls it; everything else keeps it.
if(PMORPH_SANITIZE MATCHES "address")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/lib/io/normal_estimation.cpp PROPERTIES
                              COMPILE_OPTIONS -fno-sanitize-address-use-after-scope)
endif()
# At the sanitizer trees' -O1 clang leaves Eigen's small expression kernels (EIGEN_STRONG_INLINE, plain
# `inline`) as calls, each an instrumented frame: the PSS fits (APSS's 4-vector sums over every
# neighbour) ran 100x slower than Release. Forcing them inline in the PSS units keeps every check (ASan and
# UBSan instrument the code after inlining) and takes DegenerateClouds.DilationGivesAResultOrAnInputError
# from 57.0 to 11.1 s of CPU under ASan (apss.cpp compiles in 5.4 s instead of 4.7 s).
if(PMORPH_SANITIZE)
  file(GLOB PMORPH_PSS_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/lib/pss/*.cpp)
  set_source_files_properties(${PMORPH_PSS_SOURCES} PROPERTIES
                              COMPILE_DEFINITIONS "EIGEN_STRONG_INLINE=inline __attribute__((always_inline))")
endif()
target_include_directories(pmorph PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(pmorph PUBLIC CGAL::CGAL CGAL::Eigen3_support CGAL::TBB_support
                             PRIVATE PNG::PNG nlohmann_json::nlohmann_json)
target_compile_definitions(pmorph PUBLIC PMORPH_VERSION_STRING="${PROJECT_VERSION}")
set_target_properties(pmorph PROPERTIES POSITION_INDEPENDENT_CODE ON)
pmorph_project_warnings(pmorph)

add_subdirectory(src/cli)

# CGAL's configuration turns BUILD_TESTING off, so our own options decide.
enable_testing()
if(PMORPH_BUILD_TESTS)
  add_subdirectory(test)
endif()
if(PMORPH_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(PMORPH_BUILD_BENCHMARKS)
  add_subdirectory(benchmark)
endif()
if(PMORPH_FUZZ)
  add_subdirectory(test/fuzz)
endif()

include(cmake/pmorph_install.cmake)
