// Scalar blending reference (blend.hpp).
#include "output/blend.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace tessera::detail {

float clamp_unit(float x) {
  if (std::isnan(x)) return 0.0f;
  return x < 0.0f ? 0.0f : x > 1.0f ? 1.0f : x;
}

float unorm8_to_float(uint8_t b) { return float(b) * kInv255; }

uint8_t float_to_unorm8(float x) { return uint8_t(int32_t(clamp_unit(x) * 255.0f + 0.5f)); }

namespace {

float factor(BlendFactor f, int c, const float s[4], const float s1[4], const float d[4], const float k[4]) {
  switch (f) {
    case BlendFactor::kZero: return 0.0f;
    case BlendFactor::kOne: return 1.0f;
    case BlendFactor::kSrcColor: return s[c];
    case BlendFactor::kOneMinusSrcColor: return 1.0f - s[c];
    case BlendFactor::kDstColor: return d[c];
    case BlendFactor::kOneMinusDstColor: return 1.0f - d[c];
    case BlendFactor::kSrcAlpha: return s[3];
    case BlendFactor::kOneMinusSrcAlpha: return 1.0f - s[3];
    case BlendFactor::kDstAlpha: return d[3];
    case BlendFactor::kOneMinusDstAlpha: return 1.0f - d[3];
    case BlendFactor::kConstantColor: return k[c];
    case BlendFactor::kOneMinusConstantColor: return 1.0f - k[c];
    case BlendFactor::kConstantAlpha: return k[3];
    case BlendFactor::kOneMinusConstantAlpha: return 1.0f - k[3];
    case BlendFactor::kSrcAlphaSaturate: {
      if (c == 3) return 1.0f;
      const float a = s[3], b = 1.0f - d[3];
      return a < b ? a : b;
    }
    case BlendFactor::kSrc1Color: return s1[c];
    case BlendFactor::kOneMinusSrc1Color: return 1.0f - s1[c];
    case BlendFactor::kSrc1Alpha: return s1[3];
    case BlendFactor::kOneMinusSrc1Alpha: return 1.0f - s1[3];
  }
  return 0.0f;
}

}  // namespace

void blend_reference(const BlendState& b, bool unorm, const float src[4], const float src1[4], const float dst[4],
                     const float constant[4], float out[4]) {
  float s[4], s1[4], k[4];
  for (int c = 0; c < 4; ++c) {
    s[c] = unorm ? clamp_unit(src[c]) : src[c];
    s1[c] = unorm ? clamp_unit(src1[c]) : src1[c];
    k[c] = unorm ? clamp_unit(constant[c]) : constant[c];
  }
  for (int c = 0; c < 4; ++c) {
    if (!b.enable) {
      out[c] = s[c];
      continue;
    }
    const BlendOp op = c == 3 ? b.alpha_op : b.color_op;
    if (op == BlendOp::kMin) {
      out[c] = s[c] < dst[c] ? s[c] : dst[c];
      continue;
    }
    if (op == BlendOp::kMax) {
      out[c] = s[c] > dst[c] ? s[c] : dst[c];
      continue;
    }
    const float x = s[c] * factor(c == 3 ? b.src_alpha : b.src_color, c, s, s1, dst, k);
    const float y = dst[c] * factor(c == 3 ? b.dst_alpha : b.dst_color, c, s, s1, dst, k);
    out[c] = op == BlendOp::kAdd ? x + y : op == BlendOp::kSubtract ? x - y : y - x;
  }
}

uint32_t logic_op_reference(LogicOp op, uint32_t s, uint32_t d) {
  switch (op) {
    case LogicOp::kClear: return 0;
    case LogicOp::kAnd: return s & d;
    case LogicOp::kAndReverse: return s & ~d;
    case LogicOp::kCopy: return s;
    case LogicOp::kAndInverted: return ~s & d;
    case LogicOp::kNoOp: return d;
    case LogicOp::kXor: return s ^ d;
    case LogicOp::kOr: return s | d;
    case LogicOp::kNor: return ~(s | d);
    case LogicOp::kEquivalent: return ~(s ^ d);
    case LogicOp::kInvert: return ~d;
    case LogicOp::kOrReverse: return s | ~d;
    case LogicOp::kCopyInverted: return ~s;
    case LogicOp::kOrInverted: return ~s | d;
    case LogicOp::kNand: return ~(s & d);
    case LogicOp::kSet: return ~0u;
  }
  return s;
}

float srgb8_to_linear(uint8_t b) { return kSrgbDecode[b]; }

// The count of the first 255 thresholds at or below v: v's bucket's count,
// plus one where v reaches the next threshold (srgb_tables.hpp), as the
// SIMD encoder finds it. Mip generation of sRGB textures calls this for
// every texel.
uint8_t linear_to_srgb8(float x) {
  const float v = clamp_unit(x);
  uint32_t bits;
  std::memcpy(&bits, &v, 4);
  const int32_t k = std::max(int32_t(bits >> 15) - kSrgbBucketBase, 0);  // below 2^-14: bucket 0, count 0
  const int32_t n = kSrgbBucket[size_t(k)];
  return uint8_t(n + (v >= kSrgbThreshold[n] ? 1 : 0));
}

float round_to_half(float x) {
  uint32_t bits;
  std::memcpy(&bits, &x, 4);
  const uint32_t sign = bits & 0x80000000u, a = bits & 0x7FFFFFFFu;
  uint32_t r;
  if (a > 0x7F7FFFFFu) {
    r = a;  // infinity or NaN
  } else if (a < 0x38800000u) {
    float f;
    std::memcpy(&f, &a, 4);
    f = (f + 0.5f) - 0.5f;  // the float step at 0.5 is 2^-24, the half's below 2^-14
    std::memcpy(&r, &f, 4);
  } else {
    r = (a + 0xFFFu + ((a >> 13) & 1u)) & ~0x1FFFu;
    if (r > 0x477FE000u) r = 0x7F800000u;
  }
  r |= sign;
  float out;
  std::memcpy(&out, &r, 4);
  return out;
}

uint8_t quantize_unorm_bits(float x, int bits, float threshold) {
  const float steps = bits == 6 ? 63.0f : 31.0f;
  const uint32_t v = uint32_t(int32_t(clamp_unit(x) * steps + threshold));
  return uint8_t(bits == 6 ? (v << 2) | (v >> 4) : (v << 3) | (v >> 2));
}

float unorm_bits_to_float(uint8_t replicated, int bits) {
  return bits == 6 ? float(replicated >> 2) / 63.0f : float(replicated >> 3) / 31.0f;
}

uint32_t write_rgba8_reference(const BlendState& b, TargetEncoding e, bool logic, LogicOp op, const float src[4],
                               const float src1[4], const float constant[4], uint32_t old, uint32_t lane) {
  const bool srgb = e == TargetEncoding::kSRGB;
  const bool rgb565 = e == TargetEncoding::kRGB565 || e == TargetEncoding::kRGB565Dither;
  uint8_t byte[4];
  float dst[4];
  for (int c = 0; c < 4; ++c) {
    byte[c] = uint8_t(old >> (8 * c));
    dst[c] = unorm8_to_float(byte[c]);
  }
  if (srgb)
    for (int c = 0; c < 3; ++c) dst[c] = srgb8_to_linear(byte[c]);
  if (rgb565)
    for (int c = 0; c < 3; ++c) dst[c] = unorm_bits_to_float(byte[c], c == 1 ? 6 : 5);
  BlendState bs = b;
  if (logic) bs.enable = false;  // a logic op replaces blending (and sRGB takes neither)
  float r[4];
  blend_reference(bs, true, src, src1, dst, constant, r);
  uint32_t q[4];
  for (int c = 0; c < 4; ++c) q[c] = float_to_unorm8(r[c]);
  if (srgb)
    for (int c = 0; c < 3; ++c) q[c] = linear_to_srgb8(r[c]);
  if (rgb565) {
    const float t = e == TargetEncoding::kRGB565Dither ? kDitherThreshold[lane & 15] : 0.5f;
    for (int c = 0; c < 3; ++c) q[c] = quantize_unorm_bits(r[c], c == 1 ? 6 : 5, t);
  }
  uint32_t packed = q[0] | (q[1] << 8) | (q[2] << 16) | (q[3] << 24);
  if (logic && !srgb) packed = logic_op_reference(op, packed, old);
  uint32_t keep = 0;
  for (int c = 0; c < 4; ++c)
    if (b.write_mask & (1u << c)) keep |= 0xFFu << (8 * c);
  packed = (packed & keep) | (old & ~keep);
  if (rgb565) packed |= 0xFF000000u;
  if (e == TargetEncoding::kRG8) packed = (packed & 0xFFFFu) | 0xFF000000u;
  return packed;
}

void write_float_reference(const BlendState& b, TargetEncoding e, const float src[4], const float src1[4],
                           const float constant[4], float pixel[4]) {
  float r[4];
  blend_reference(b, false, src, src1, pixel, constant, r);
  for (int c = 0; c < 4; ++c)
    if (b.write_mask & (1u << c)) pixel[c] = e == TargetEncoding::kRGBA16F ? round_to_half(r[c]) : r[c];
}

bool uses_dual_source(const BlendState& b) {
  if (!b.enable) return false;
  auto dual = [](BlendFactor f) { return f >= BlendFactor::kSrc1Color && f <= BlendFactor::kOneMinusSrc1Alpha; };
  const bool color = b.color_op != BlendOp::kMin && b.color_op != BlendOp::kMax;
  const bool alpha = b.alpha_op != BlendOp::kMin && b.alpha_op != BlendOp::kMax;
  return (color && (dual(b.src_color) || dual(b.dst_color))) || (alpha && (dual(b.src_alpha) || dual(b.dst_alpha)));
}

uint8_t blend_fast_form(const BlendState& b, bool rgba8_plain) {
  if (!rgba8_plain || !b.enable || b.write_mask != kWriteAll || b.color_op != BlendOp::kAdd ||
      b.alpha_op != BlendOp::kAdd)
    return 0;
  auto src = [](BlendFactor f) { return f == BlendFactor::kOne || f == BlendFactor::kSrcAlpha; };
  auto dst = [](BlendFactor f) { return f == BlendFactor::kOne || f == BlendFactor::kOneMinusSrcAlpha; };
  if (!src(b.src_color) || !dst(b.dst_color) || !src(b.src_alpha) || !dst(b.dst_alpha)) return 0;
  uint8_t form = kBlendFast;
  if (b.src_color == BlendFactor::kOne) form |= kBlendFastColorSrcOne;
  if (b.dst_color == BlendFactor::kOne) form |= kBlendFastColorDstOne;
  if (b.src_alpha == BlendFactor::kOne) form |= kBlendFastAlphaSrcOne;
  if (b.dst_alpha == BlendFactor::kOne) form |= kBlendFastAlphaDstOne;
  return form;
}

}  // namespace tessera::detail
