# CGAL's data set (Debian package libcgal-demo) extracted once into the build tree; tests find it through
# test/test_data.h (pmorph_test::cgal_data) and the CGAL_DATA_DIR environment variable set on each test.
set(PMORPH_CGAL_DATA_ARCHIVE "/usr/share/doc/libcgal-dev/data.tar.gz" CACHE FILEPATH "CGAL data set archive")
set(PMORPH_TEST_DATA_DIR "${CMAKE_BINARY_DIR}/cgal-data")
if(EXISTS "${PMORPH_CGAL_DATA_ARCHIVE}" AND NOT EXISTS "${PMORPH_TEST_DATA_DIR}/data/meshes/fandisk.off")
  file(MAKE_DIRECTORY "${PMORPH_TEST_DATA_DIR}")
  execute_process(COMMAND ${CMAKE_COMMAND} -E tar xzf "${PMORPH_CGAL_DATA_ARCHIVE}" data/meshes data/points_3
                  WORKING_DIRECTORY "${PMORPH_TEST_DATA_DIR}" RESULT_VARIABLE untar_status)
  if(NOT untar_status EQUAL 0)
    message(WARNING "Could not extract ${PMORPH_CGAL_DATA_ARCHIVE}: tests needing CGAL models will be skipped")
  endif()
elseif(NOT EXISTS "${PMORPH_CGAL_DATA_ARCHIVE}")
  message(WARNING "${PMORPH_CGAL_DATA_ARCHIVE} not found (apt-get install libcgal-demo): "
                  "tests needing CGAL models will be skipped")
endif()
set(PMORPH_CGAL_DATA_DIR "${PMORPH_TEST_DATA_DIR}/data")
