# The test suite: GoogleTest binaries labelled unit, property, golden and
# badinput, so CI can run subsets (the sanitizer build runs unit and badinput).
find_package(GTest REQUIRED)

add_library(tessera_test_support STATIC
  support/image_compare.cpp support/reference_raster.cpp support/test_shaders.cpp
  support/render_helpers.cpp)
target_include_directories(tessera_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tessera_test_support PUBLIC tessera tessera_present GTest::gtest
  tessera_image_flags PRIVATE tessera_warnings)
target_compile_definitions(tessera_test_support PUBLIC
  TESSERA_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
  TESSERA_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")

function(tessera_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE tessera_test_support GTest::gtest_main tessera_warnings)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "${label}" TIMEOUT 600)
endfunction()

tessera_test(clip_test unit clip_test.cpp)
tessera_test(image_test "unit;badinput" image_test.cpp)
tessera_test(reference_raster_test unit reference_raster_test.cpp)
