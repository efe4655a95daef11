# Compiler flags shared by the library, the apps, the tests and by users who
# compile shaders against the installed package (see tesseraConfig.cmake).
#
# tessera_image_flags: the options every translation unit that computes image
# values needs. The x86 baseline is SSE4.2 (+PCLMUL/AES, which Highway's SSE4
# target requires), so the narrowest SIMD target is 4 lanes wide and the
# scalar fallback is never compiled; AVX2 and AVX-512 are compiled beside it
# and chosen at run time.
add_library(tessera_image_flags INTERFACE)
target_compile_options(tessera_image_flags INTERFACE -ffp-contract=off -fno-fast-math)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  target_compile_options(tessera_image_flags INTERFACE -msse4.2 -mpclmul -maes)
endif()
# AVX3_DL adds compile time for no gain in this code base.
target_compile_definitions(tessera_image_flags INTERFACE "HWY_DISABLED_TARGETS=HWY_AVX3_DL")
if(TESSERA_REDUCED_TARGETS)
  target_compile_definitions(tessera_image_flags INTERFACE HWY_COMPILE_ONLY_STATIC=1)
endif()

add_library(tessera_warnings INTERFACE)
target_compile_options(tessera_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wno-psabi -Wno-missing-field-initializers)

if(TESSERA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Instrumented, each shader's fixed-function fragment kernels are large
  # enough that GCC's regional register allocator dominates the build (a
  # one-shader file: 75 s, 26 s with these); the faster allocator costs the
  # sanitizer build some speed, not correctness.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-fira-region=one -fira-algorithm=priority)
  endif()
endif()
