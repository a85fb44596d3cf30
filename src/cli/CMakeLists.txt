# The pmorph command: a thin door, every command one call into a public header.
# The shared files of src/cli (option parsers, Context; all but main.cpp and the commands) are compiled once,
# in an object library that the CLI and the libFuzzer target test/fuzz/fuzz_cli_params both link (in the
# build-asan/ tree, where both are built, that saves four CLI11 units).
file(GLOB PMORPH_CLI_OPTION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM PMORPH_CLI_OPTION_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(pmorph_cli_options OBJECT ${PMORPH_CLI_OPTION_SOURCES})
target_include_directories(pmorph_cli_options PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pmorph_cli_options PUBLIC pmorph::pmorph CLI11::CLI11 nlohmann_json::nlohmann_json)
pmorph_project_warnings(pmorph_cli_options)

file(GLOB PMORPH_CLI_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp)
add_executable(pmorph_cli main.cpp ${PMORPH_CLI_COMMAND_SOURCES})
set_target_properties(pmorph_cli PROPERTIES OUTPUT_NAME pmorph RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(pmorph_cli PRIVATE pmorph_cli_options)
pmorph_project_warnings(pmorph_cli)
