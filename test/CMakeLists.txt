find_package(GTest REQUIRED)
include(GoogleTest)
include(${PROJECT_SOURCE_DIR}/cmake/pmorph_test_data.cmake)

# One executable per test_*.cpp; tests must check geometry against independent references.
add_library(pmorph_test_support INTERFACE)
target_include_directories(pmorph_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(pmorph_test_support INTERFACE PMORPH_CGAL_DATA_DIR="${PMORPH_CGAL_DATA_DIR}"
                           PMORPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PMORPH_CLI_PATH="$<TARGET_FILE:pmorph_cli>")
target_link_libraries(pmorph_test_support INTERFACE pmorph::pmorph GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)

file(GLOB PMORPH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${PMORPH_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE pmorph_test_support)
  pmorph_project_warnings(${name})
  if(name MATCHES "cli")  # the CLI suites run the built pmorph; the others need not wait for it
    add_dependencies(${name} pmorph_cli)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "CGAL_DATA_DIR=${PMORPH_CGAL_DATA_DIR}" LABELS unit)
endforeach()
