# A tiny project using an installed pmorph, as a user would.
cmake_minimum_required(VERSION 3.16)
project(pmorph_consumer LANGUAGES CXX)
find_package(pmorph CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE pmorph::pmorph)
