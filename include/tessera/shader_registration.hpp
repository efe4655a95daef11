// TESSERA_REGISTER_SHADER(NS, S): the line that compiles shader NS::S for
// every enabled SIMD target and defines `tessera::Program NS::S_program()`.
// Read on every pass of foreach_target.h, through tessera/shader.hpp; the
// macro expands to nothing except on the last pass (HWY_ONCE), where it
// gathers every target's kernel table (detail/kernel_table-inl.hpp).

#include <hwy/highway.h>

#include "tessera/detail/kernel_table-inl.hpp"
#include "tessera/program.hpp"

#ifndef TESSERA_SHADER_HPP_TARGET_LIST_
#define TESSERA_SHADER_HPP_TARGET_LIST_
#if HWY_TARGETS & HWY_AVX3
#define TESSERA_DETAIL_T_AVX3(X, NS, S) X(N_AVX3, HWY_AVX3, NS, S)
#else
#define TESSERA_DETAIL_T_AVX3(X, NS, S)
#endif
#if HWY_TARGETS & HWY_AVX2
#define TESSERA_DETAIL_T_AVX2(X, NS, S) X(N_AVX2, HWY_AVX2, NS, S)
#else
#define TESSERA_DETAIL_T_AVX2(X, NS, S)
#endif
#if HWY_TARGETS & HWY_SSE4
#define TESSERA_DETAIL_T_SSE4(X, NS, S) X(N_SSE4, HWY_SSE4, NS, S)
#else
#define TESSERA_DETAIL_T_SSE4(X, NS, S)
#endif
#if HWY_TARGETS & HWY_SSSE3
#define TESSERA_DETAIL_T_SSSE3(X, NS, S) X(N_SSSE3, HWY_SSSE3, NS, S)
#else
#define TESSERA_DETAIL_T_SSSE3(X, NS, S)
#endif
#if HWY_TARGETS & HWY_NEON
#define TESSERA_DETAIL_T_NEON(X, NS, S) X(N_NEON, HWY_NEON, NS, S)
#else
#define TESSERA_DETAIL_T_NEON(X, NS, S)
#endif
#if HWY_TARGETS & HWY_EMU128
#define TESSERA_DETAIL_T_EMU128(X, NS, S) X(N_EMU128, HWY_EMU128, NS, S)
#else
#define TESSERA_DETAIL_T_EMU128(X, NS, S)
#endif
#define TESSERA_DETAIL_FOR_EACH_TARGET(X, NS, S)                                   \
  TESSERA_DETAIL_T_AVX3(X, NS, S) TESSERA_DETAIL_T_AVX2(X, NS, S)                  \
  TESSERA_DETAIL_T_SSE4(X, NS, S) TESSERA_DETAIL_T_SSSE3(X, NS, S)                 \
  TESSERA_DETAIL_T_NEON(X, NS, S) TESSERA_DETAIL_T_EMU128(X, NS, S)
#define TESSERA_DETAIL_KERNELS_ENTRY(TNS, TBIT, NS, S) \
  ::tessera::detail::TNS::make_kernels<::NS::TNS::S>(TBIT),
#endif  // TESSERA_SHADER_HPP_TARGET_LIST_

#undef TESSERA_REGISTER_SHADER
#if HWY_ONCE
#define TESSERA_REGISTER_SHADER(NS, S)                                              \
  namespace NS {                                                                    \
  ::tessera::Program S##_program() {                                                \
    static const ::tessera::detail::ShaderInfo info =                               \
        ::tessera::detail::HWY_NAMESPACE::make_info<::NS::HWY_NAMESPACE::S>(#S);    \
    static const ::tessera::detail::TargetKernels kernels[] = {                     \
        TESSERA_DETAIL_FOR_EACH_TARGET(TESSERA_DETAIL_KERNELS_ENTRY, NS, S)};       \
    return ::tessera::Program(&info, kernels);                                      \
  }                                                                                 \
  }
#else
#define TESSERA_REGISTER_SHADER(NS, S)
#endif
