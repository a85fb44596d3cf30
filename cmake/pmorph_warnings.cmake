# Warnings (and optionally sanitizers) for project targets only: CGAL/Eigen/TBB come in as system headers.
# PMORPH_SANITIZE is a comma-separated -fsanitize= list ("address,undefined" or "thread"; scripts/sanitize).
# Every report is fatal (-fno-sanitize-recover), so a finding fails the test that triggered it.
# PMORPH_FUZZ adds libFuzzer's coverage instrumentation, so that the fuzz targets (test/fuzz) link the
# same sanitized library the unit tests of that build tree use.
function(pmorph_project_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  if(PMORPH_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
    # GCC's flow-based -Wmaybe-uninitialized fires inside CGAL's Nef_polyhedron_3 hash maps inlined into
    # test_morphology_minkowski (CGAL/Hash_map/internal/chained_map.h), where system-header suppression
    # does not reach: kept visible as a warning, not an error.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(${target} PRIVATE -Wno-error=maybe-uninitialized)
    endif()
  endif()
  if(PMORPH_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=${PMORPH_SANITIZE} -fno-sanitize-recover=all
                                             -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=${PMORPH_SANITIZE})
    if(PMORPH_SANITIZE MATCHES "thread")
      # The parallel loops run on std::threads TSan can follow (include/pmorph/internal/parallel.h).
      target_compile_definitions(${target} PRIVATE PMORPH_TSAN_THREADS)
    endif()
  endif()
  if(PMORPH_FUZZ)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endfunction()
