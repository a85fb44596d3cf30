# Each example is one small program per use of a public header; each runs as a test.
include(${PROJECT_SOURCE_DIR}/cmake/pmorph_test_data.cmake)
file(GLOB PMORPH_EXAMPLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source ${PMORPH_EXAMPLE_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(example_${name} ${source})
  target_link_libraries(example_${name} PRIVATE pmorph::pmorph)
  pmorph_project_warnings(example_${name})
  add_test(NAME example_${name} COMMAND example_${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(example_${name} PROPERTIES ENVIRONMENT "CGAL_DATA_DIR=${PMORPH_CGAL_DATA_DIR}"
                       LABELS example)
endforeach()
