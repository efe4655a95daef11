# Install rules and the exported CMake package: after `cmake --install`,
# another project's find_package(tessera) gives tessera::tessera (the
# pipeline, carrying the image compile options its shaders need) and
# tessera::present (PNG and JPEG files). Included last by the top-level
# CMakeLists.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(TESSERA_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/tessera)

# Public headers, the SIMD headers that users' shaders include among them.
# src/ hard-codes $<INSTALL_INTERFACE:include>, so they go to include/.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/tessera DESTINATION include)

# tessera links tessera_image_flags PUBLIC, so the exported tessera::tessera
# hands its options (no FP contraction, no fast-math, the SSE4 baseline, the
# Highway target set) to everything compiled against it, users' shaders
# included. tessera_warnings is in the set only because tessera_present links
# it PRIVATE: a static library exports that as $<LINK_ONLY:...>, which passes
# no compile options on to consumers.
set_target_properties(tessera_present PROPERTIES EXPORT_NAME present)
set_target_properties(tessera_image_flags PROPERTIES EXPORT_NAME image_flags)
set_target_properties(tessera_warnings PROPERTIES EXPORT_NAME warnings)
# The public headers are C++20 (designated initializers, concepts).
target_compile_features(tessera INTERFACE cxx_std_20)

install(TARGETS tessera tessera_present tessera_image_flags tessera_warnings
  EXPORT tesseraTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The `tessera` command: the library already owns the target name tessera,
# so the command is whichever executable apps/tessera defines with that
# output name.
if(TESSERA_BUILD_APPS AND EXISTS ${PROJECT_SOURCE_DIR}/apps/tessera/CMakeLists.txt)
  get_property(_tessera_app_targets DIRECTORY ${PROJECT_SOURCE_DIR}/apps/tessera
    PROPERTY BUILDSYSTEM_TARGETS)
  foreach(_target IN LISTS _tessera_app_targets)
    get_target_property(_type ${_target} TYPE)
    get_target_property(_output_name ${_target} RUNTIME_OUTPUT_NAME)
    if(NOT _output_name)
      get_target_property(_output_name ${_target} OUTPUT_NAME)
    endif()
    if(NOT _output_name)
      set(_output_name ${_target})
    endif()
    if(_type STREQUAL "EXECUTABLE" AND _output_name STREQUAL "tessera")
      install(TARGETS ${_target} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
    endif()
  endforeach()
  unset(_tessera_app_targets)
  unset(_target)
  unset(_type)
  unset(_output_name)
endif()

install(EXPORT tesseraTargets
  NAMESPACE tessera::
  FILE tesseraTargets.cmake
  DESTINATION ${TESSERA_CMAKE_INSTALL_DIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/tesseraConfig.cmake.in
  ${PROJECT_BINARY_DIR}/tesseraConfig.cmake
  INSTALL_DESTINATION ${TESSERA_CMAKE_INSTALL_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/tesseraConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMajorVersion)
install(FILES
  ${PROJECT_BINARY_DIR}/tesseraConfig.cmake
  ${PROJECT_BINARY_DIR}/tesseraConfigVersion.cmake
  DESTINATION ${TESSERA_CMAKE_INSTALL_DIR})
