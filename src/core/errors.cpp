// Names of error codes, formats and SIMD targets, for messages and --help.
#include "tessera/result.hpp"
#include "tessera/types.hpp"

namespace tessera {

const char* to_string(ErrorCode code) {
  switch (code) {
    case ErrorCode::kInvalidArgument: return "invalid argument";
    case ErrorCode::kInvalidSize: return "invalid size";
    case ErrorCode::kInvalidHandle: return "invalid handle";
    case ErrorCode::kInvalidState: return "invalid state";
    case ErrorCode::kUnsupported: return "unsupported";
    case ErrorCode::kIo: return "I/O error";
    case ErrorCode::kMalformed: return "malformed input";
    case ErrorCode::kOutOfMemory: return "out of memory";
  }
  return "unknown error";
}

const char* to_string(Format f) {
  switch (f) {
    case Format::kUndefined: return "UNDEFINED";
    case Format::kR8_UNORM: return "R8_UNORM";
    case Format::kRGBA8_UNORM: return "RGBA8_UNORM";
    case Format::kRGBA32_FLOAT: return "RGBA32_FLOAT";
    case Format::kD32_FLOAT: return "D32_FLOAT";
    case Format::kD24_UNORM_S8_UINT: return "D24_UNORM_S8_UINT";
    case Format::kBGRA8_UNORM: return "BGRA8_UNORM";
    case Format::kRGBA8_SRGB: return "RGBA8_SRGB";
    case Format::kRGB565_UNORM: return "RGB565_UNORM";
    case Format::kRG8_UNORM: return "RG8_UNORM";
    case Format::kRGBA16_FLOAT: return "RGBA16_FLOAT";
    case Format::kD16_UNORM: return "D16_UNORM";
    case Format::kD32_FLOAT_S8_UINT: return "D32_FLOAT_S8_UINT";
  }
  return "?";
}

uint32_t bytes_per_pixel(Format f) {
  switch (f) {
    case Format::kUndefined: return 0;
    case Format::kR8_UNORM: return 1;
    case Format::kRGBA8_UNORM: return 4;
    case Format::kRGBA32_FLOAT: return 16;
    case Format::kD32_FLOAT: return 4;
    case Format::kD24_UNORM_S8_UINT: return 4;
    case Format::kBGRA8_UNORM: return 4;
    case Format::kRGBA8_SRGB: return 4;
    case Format::kRGB565_UNORM: return 2;
    case Format::kRG8_UNORM: return 2;
    case Format::kRGBA16_FLOAT: return 8;
    case Format::kD16_UNORM: return 2;
    case Format::kD32_FLOAT_S8_UINT: return 8;
  }
  return 0;
}

const char* to_string(BlendFactor f) {
  static constexpr const char* kNames[kBlendFactorCount] = {
      "ZERO", "ONE", "SRC_COLOR", "ONE_MINUS_SRC_COLOR", "DST_COLOR", "ONE_MINUS_DST_COLOR", "SRC_ALPHA",
      "ONE_MINUS_SRC_ALPHA", "DST_ALPHA", "ONE_MINUS_DST_ALPHA", "CONSTANT_COLOR", "ONE_MINUS_CONSTANT_COLOR",
      "CONSTANT_ALPHA", "ONE_MINUS_CONSTANT_ALPHA", "SRC_ALPHA_SATURATE", "SRC1_COLOR", "ONE_MINUS_SRC1_COLOR",
      "SRC1_ALPHA", "ONE_MINUS_SRC1_ALPHA"};
  return uint32_t(f) < kBlendFactorCount ? kNames[uint32_t(f)] : "?";
}

const char* to_string(BlendOp op) {
  static constexpr const char* kNames[kBlendOpCount] = {"ADD", "SUBTRACT", "REVERSE_SUBTRACT", "MIN", "MAX"};
  return uint32_t(op) < kBlendOpCount ? kNames[uint32_t(op)] : "?";
}

const char* to_string(SimdTarget t) {
  switch (t) {
    case SimdTarget::kBest: return "best";
    case SimdTarget::kAVX512: return "avx512";
    case SimdTarget::kAVX2: return "avx2";
    case SimdTarget::kSSE4: return "sse4";
    case SimdTarget::kNEON: return "neon";
  }
  return "?";
}

}  // namespace tessera
