# libFuzzer targets for the file readers (configure with clang and -DPMORPH_FUZZ=ON; scripts/fuzz does it).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PMORPH_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
# Only the parsers, instrumented once for every target, with AddressSanitizer and UBSan.
set(PMORPH_FUZZ_FLAGS -g -O1 -fsanitize=address,undefined -fno-sanitize-recover=undefined)
add_library(pmorph_fuzz_readers STATIC
  ${PROJECT_SOURCE_DIR}/src/lib/io/io_util.cpp ${PROJECT_SOURCE_DIR}/src/lib/io/ply_reader.cpp
  ${PROJECT_SOURCE_DIR}/src/lib/io/xyz_reader.cpp ${PROJECT_SOURCE_DIR}/src/lib/io/mesh_readers.cpp)
target_include_directories(pmorph_fuzz_readers PUBLIC ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src/lib)
target_link_libraries(pmorph_fuzz_readers PUBLIC CGAL::CGAL Eigen3::Eigen)
target_compile_options(pmorph_fuzz_readers PRIVATE ${PMORPH_FUZZ_FLAGS} -fsanitize=fuzzer-no-link)
foreach(format ply xyz off obj stl)
  add_executable(fuzz_${format} fuzz_readers.cpp)
  target_compile_definitions(fuzz_${format} PRIVATE PMORPH_FUZZ_FORMAT=".${format}")
  target_link_libraries(fuzz_${format} PRIVATE pmorph_fuzz_readers)
  target_compile_options(fuzz_${format} PRIVATE ${PMORPH_FUZZ_FLAGS} -fsanitize=fuzzer)
  target_link_options(fuzz_${format} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
