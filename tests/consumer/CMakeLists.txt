# A program outside Tessera's tree, built against the installed package the
# way a user would: find_package(tessera), its own shader, one render; and
# the README's example on the same shader.
cmake_minimum_required(VERSION 3.22)
project(tessera_consumer LANGUAGES CXX)
find_package(tessera 0.1 REQUIRED)
add_library(gradient_shader STATIC gradient_shader.cpp)
target_include_directories(gradient_shader PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gradient_shader PUBLIC tessera::tessera)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE gradient_shader tessera::present)
add_executable(example example.cpp)
target_link_libraries(example PRIVATE gradient_shader tessera::present)
