# The pmorph command: a thin door, every command one call into a public header.
file(GLOB PMORPH_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
                                              ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp)
add_executable(pmorph_cli ${PMORPH_CLI_SOURCES})
set_target_properties(pmorph_cli PROPERTIES OUTPUT_NAME pmorph RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_include_directories(pmorph_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pmorph_cli PRIVATE pmorph::pmorph CLI11::CLI11 nlohmann_json::nlohmann_json)
pmorph_project_warnings(pmorph_cli)
