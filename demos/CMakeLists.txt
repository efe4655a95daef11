# Built-in demonstration scenes, shared by the tessera command, its viewer
# and the tests: the classic scene (tessera render --classic), drawn
# straight through the Device with shaders of its own.
add_library(tessera_demos STATIC classic_scene.cpp classic_shaders.cpp)
target_include_directories(tessera_demos PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tessera_demos PUBLIC tessera PRIVATE tessera_image_flags tessera_warnings)
