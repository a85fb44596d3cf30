# libFuzzer targets (configure with clang, -DPMORPH_FUZZ=ON -DPMORPH_SANITIZE=address,undefined; scripts/fuzz).
# They link the library of this build tree, instrumented with ASan + UBSan and libFuzzer's coverage
# (cmake/pmorph_warnings.cmake), the same one the unit tests of the tree run on.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PMORPH_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
# The file readers, one target per format (the parsers of src/lib/io, below the public read functions).
foreach(format ply xyz off obj stl)
  add_executable(fuzz_${format} fuzz_readers.cpp)
  target_compile_definitions(fuzz_${format} PRIVATE PMORPH_FUZZ_FORMAT=".${format}")
  target_include_directories(fuzz_${format} PRIVATE ${PROJECT_SOURCE_DIR}/src/lib)
  target_link_libraries(fuzz_${format} PRIVATE pmorph::pmorph)
  pmorph_project_warnings(fuzz_${format})
  target_link_options(fuzz_${format} PRIVATE -fsanitize=fuzzer)
endforeach()
# The CLI's parameter parsers (sizes, elements, camera, transforms, chain steps), with the CLI's objects
# that hold them (src/cli/CMakeLists.txt).
add_executable(fuzz_cli_params fuzz_cli_params.cpp)
target_link_libraries(fuzz_cli_params PRIVATE pmorph_cli_options)
pmorph_project_warnings(fuzz_cli_params)
target_link_options(fuzz_cli_params PRIVATE -fsanitize=fuzzer)
