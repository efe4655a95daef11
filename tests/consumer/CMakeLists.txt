# A program outside Tessera's tree, built against the installed package the
# way a user would: find_package(tessera), its own shader, one render.
cmake_minimum_required(VERSION 3.22)
project(tessera_consumer LANGUAGES CXX)
find_package(tessera 0.1 REQUIRED)
add_executable(consumer main.cpp gradient_shader.cpp)
target_include_directories(consumer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(consumer PRIVATE tessera::tessera tessera::present)
