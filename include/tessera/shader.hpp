// The shading language and the kernels it compiles into, in one include.
// A shader is a C++ type whose vertex and fragment functions are templates
// over the SIMD lane type D, written on GLSL-like values (Float<D>,
// Vec3<D>, dot, mix, ...). This header is included once per SIMD target
// through Highway's foreach_target.h; TESSERA_REGISTER_SHADER then
// instantiates the vertex and fragment kernels of a shader for every
// target and returns them as one tessera::Program. See docs/shaders.md for
// a complete example.
//
//   #undef HWY_TARGET_INCLUDE
//   #define HWY_TARGET_INCLUDE "my_shader.cpp"   // this file, as included
//   #include <hwy/foreach_target.h>
//   #include <tessera/shader.hpp>
//   HWY_BEFORE_NAMESPACE();
//   namespace app::HWY_NAMESPACE {
//   using namespace tessera::HWY_NAMESPACE;
//   struct Tint { ... };                        // the shader
//   }  // namespace app::HWY_NAMESPACE
//   HWY_AFTER_NAMESPACE();
//   TESSERA_REGISTER_SHADER(app, Tint)            // defines app::Tint_program()
//
// The language a shader author reads, a header each:
//   shader_lanes.hpp         Float, Int, Mask, Vec2..Vec4 and their operators
//   shader_builtins.hpp      GLSL's built-in functions, derivatives
//   shader_textures.hpp      sample, sample_lod, gather, texel_fetch, ...
//   shader_interface.hpp     Flat, NoPerspective, Centroid; FragmentIn/Out
//   shader_features.hpp      ShaderFeatures, TESSERA_KERNEL_FLATTEN
//   shader_registration.hpp  TESSERA_REGISTER_SHADER
// and the kernels the shader compiles into, per SIMD target, in detail/:
//   vertex_kernel-inl.hpp    the vertex kernel
//   fragment_kernel-inl.hpp  the fragment kernel's steps, interpolate to merge
//   fragment_tests-inl.hpp   depth, stencil, alpha test, chroma key
//   output_merge-inl.hpp     fog and the colour write: blending, logic ops
//   kernel_table-inl.hpp     the kernels of one target, as the device takes them
// No include guard: each part has its own per-target guard, and the
// registration macro is redefined on every pass.

#include "tessera/shader_features.hpp"
#include "tessera/shader_lanes.hpp"
#include "tessera/shader_builtins.hpp"
#include "tessera/shader_textures.hpp"
#include "tessera/shader_interface.hpp"
#include "tessera/shader_registration.hpp"
