// Value types of the public API: formats, pipeline state enums, handles and
// the descriptor structs that create resources, pipelines, passes and draws.
// Every descriptor field has a default, so callers fill only what they need
// with designated initializers.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>

namespace tessera {

inline constexpr uint32_t kMaxRenderTargetSize = 16384;
inline constexpr uint32_t kMaxColorTargets = 8;
inline constexpr uint32_t kMaxVertexBindings = 8;
inline constexpr uint32_t kMaxVertexAttributes = 16;
inline constexpr uint32_t kMaxUserClipPlanes = 8;
inline constexpr uint32_t kMaxVaryingComponents = 32;
inline constexpr uint32_t kMaxTextureSize = 16384;
inline constexpr uint32_t kMaxMipLevels = 15;  // 16384 down to 1
inline constexpr uint32_t kMaxTextureLayers = 2048;
inline constexpr uint32_t kMaxTextureBindings = 16;  // textures, and samplers, a draw binds

// Render target formats. The colour attachments of one pass must share a
// tile layout, in any mix of its formats: R8 alone; RGBA8, BGRA8,
// RGBA8_SRGB, RGB565 and RG8; RGBA32F and RGBA16F. Each format's bytes as
// Device::read_texture gives them are listed beside it (little-endian).
enum class Format : uint8_t {
  kUndefined,
  kR8_UNORM,
  kRGBA8_UNORM,
  kRGBA32_FLOAT,  // for exact read-back and later HDR passes
  kD32_FLOAT,
  kD24_UNORM_S8_UINT,  // read back as uint32: depth << 8 | stencil
  kBGRA8_UNORM,   // bytes B, G, R, A
  kRGBA8_SRGB,    // bytes R, G, B sRGB-encoded, A linear; blending is in linear
  kRGB565_UNORM,  // uint16: R in bits 11-15, G 5-10, B 0-4; alpha reads as 1
  kRG8_UNORM,     // bytes R, G; blue reads as 0, alpha as 1
  kRGBA16_FLOAT,  // four IEEE half floats (binary16)
  kD16_UNORM,     // uint16
  kD32_FLOAT_S8_UINT,  // read back as 8 bytes: float depth, then uint32 stencil (low 8 bits)
};
const char* to_string(Format f);
uint32_t bytes_per_pixel(Format f);  // as read back by Device::read_texture
constexpr bool is_depth_format(Format f) {
  return f == Format::kD32_FLOAT || f == Format::kD24_UNORM_S8_UINT || f == Format::kD16_UNORM ||
         f == Format::kD32_FLOAT_S8_UINT;
}
constexpr bool has_stencil(Format f) { return f == Format::kD24_UNORM_S8_UINT || f == Format::kD32_FLOAT_S8_UINT; }
constexpr bool is_color_format(Format f) {
  return f == Format::kR8_UNORM || f == Format::kRGBA8_UNORM || f == Format::kRGBA32_FLOAT ||
         f == Format::kBGRA8_UNORM || f == Format::kRGBA8_SRGB || f == Format::kRGB565_UNORM ||
         f == Format::kRG8_UNORM || f == Format::kRGBA16_FLOAT;
}
constexpr bool is_float_format(Format f) { return f == Format::kRGBA32_FLOAT || f == Format::kRGBA16_FLOAT; }

enum class VertexFormat : uint8_t {
  kFloat32x1,
  kFloat32x2,
  kFloat32x3,
  kFloat32x4,
  kUnorm8x4,  // four bytes mapped to [0, 1]
};
constexpr uint32_t components_of(VertexFormat f) {
  switch (f) {
    case VertexFormat::kFloat32x1: return 1;
    case VertexFormat::kFloat32x2: return 2;
    case VertexFormat::kFloat32x3: return 3;
    case VertexFormat::kFloat32x4: return 4;
    case VertexFormat::kUnorm8x4: return 4;
  }
  return 0;
}
constexpr uint32_t bytes_of(VertexFormat f) {
  return f == VertexFormat::kUnorm8x4 ? 4 : 4 * components_of(f);
}

enum class Topology : uint8_t {
  kPointList,
  kLineList,
  kLineStrip,
  kTriangleList,
  kTriangleStrip,
  kTriangleFan,
};

enum class PolygonMode : uint8_t { kFill, kLine, kPoint };
enum class Cull : uint8_t { kNone, kFront, kBack };
enum class FrontFace : uint8_t { kCounterClockwise, kClockwise };
enum class IndexType : uint8_t { kNone, kUint16, kUint32 };

// Depth comparisons: a fragment passes when `fragment OP stored` holds.
enum class Compare : uint8_t {
  kNever,
  kLess,
  kEqual,
  kLessEqual,
  kGreater,
  kNotEqual,
  kGreaterEqual,
  kAlways,
};

// Which SIMD instruction set the device runs its kernels with. kBest picks
// the widest one that this CPU supports and this build compiled.
enum class SimdTarget : uint8_t { kBest, kAVX512, kAVX2, kSSE4, kNEON };
const char* to_string(SimdTarget t);

// Typed handles: an index into the device's table, a generation that
// catches use after destruction, and the creating device's tag, which
// catches a handle passed to another device.
template <class Tag>
struct Handle {
  uint32_t index = 0;
  uint32_t generation = 0;  // 0 is never valid
  uint32_t device = 0;
  bool valid() const { return generation != 0; }
  friend bool operator==(Handle, Handle) = default;
};
struct BufferTag;
struct TextureTag;
struct SamplerTag;
struct PipelineTag;
using Buffer = Handle<BufferTag>;
using Texture = Handle<TextureTag>;
using Sampler = Handle<SamplerTag>;
using Pipeline = Handle<PipelineTag>;

struct DeviceDesc {
  uint32_t threads = 0;       // threads doing rendering work, the caller included; 0: all cores
  uint32_t tile_size = 0;     // 0: chosen per pass from bytes per pixel; else 16..128, multiple of 16
  SimdTarget simd = SimdTarget::kBest;
  // Front-end output (set-up triangles and bins) held before the back end
  // must run; at least 64 KiB. Each flush reloads and stores the tiles it
  // touches, and with several threads the records cross between CPUs'
  // caches, so fewer flushes are faster: 64 MiB takes a 1080p frame of a
  // million two-pixel triangles in three.
  size_t bin_memory = 64u << 20;
};

struct BufferDesc {
  std::span<const std::byte> data;  // copied; size of the buffer
};

// k2D with layers > 1 is a 2D array (sampled with a layer coordinate); a
// cube has six square layers, the faces +X, -X, +Y, -Y, +Z, -Z in that
// order, sampled by direction.
enum class TextureType : uint8_t { k2D, kCube };

struct TextureDesc {
  uint32_t width = 0;
  uint32_t height = 0;
  Format format = Format::kRGBA8_UNORM;
  // Samples per pixel: 1, or 2, 4 or 8 for a multisampled render target
  // (Vulkan's standard sample locations). All attachments of a pass share
  // it; Device::resolve averages a multisampled texture into a plain one.
  // A multisampled texture has one level and one layer.
  uint32_t samples = 1;
  TextureType type = TextureType::k2D;
  // Mip levels: level l is max(1, floor(width / 2^l)) x max(1, floor(height
  // / 2^l)), as in GL and Vulkan; 0 asks for the full chain down to 1 x 1.
  uint32_t mip_levels = 1;
  uint32_t layers = 1;  // kCube: 6
};

// The levels of a full chain for a width x height level 0.
constexpr uint32_t full_mip_count(uint32_t width, uint32_t height) {
  uint32_t n = 1;
  for (uint32_t s = width > height ? width : height; s > 1; s >>= 1) ++n;
  return n;
}
constexpr uint32_t mip_extent(uint32_t size, uint32_t level) {
  return level >= 32 || (size >> level) == 0 ? 1u : size >> level;
}

// A rectangle of one level of one layer, for uploads and read-back; width
// or height 0 means the rest of the level from x or y.
struct TextureRegion {
  uint32_t level = 0;
  uint32_t layer = 0;
  uint32_t x = 0, y = 0;
  uint32_t width = 0, height = 0;
};

// Sampler state, as Vulkan's (texel filtering chapter of its
// specification). A texel coordinate is (u * width, v * height) of the
// level sampled; the level of detail lambda is log2 of the larger of the
// footprint's two axes in level-0 texels (from the quad's derivatives, or
// given), plus lod_bias and the shader's bias, clamped to [min_lod,
// max_lod]. lambda <= 0 magnifies (mag_filter, level 0); above it
// min_filter applies at the level mipmap_mode picks: kNone level 0,
// kNearest the nearest level, kLinear a blend of the two around lambda.
enum class Filter : uint8_t { kNearest, kLinear };
enum class MipmapMode : uint8_t { kNone, kNearest, kLinear };
// Per axis, what a texel index outside the level reads (cubes ignore it:
// filtering crosses into the neighbouring face).
enum class AddressMode : uint8_t {
  kRepeat,
  kMirroredRepeat,
  kClampToEdge,
  kClampToBorder,  // border_color
  kMirrorClampToEdge,
};

struct SamplerDesc {
  Filter mag_filter = Filter::kLinear;
  Filter min_filter = Filter::kLinear;
  MipmapMode mipmap_mode = MipmapMode::kLinear;
  AddressMode address_u = AddressMode::kRepeat;
  AddressMode address_v = AddressMode::kRepeat;
  std::array<float, 4> border_color{0, 0, 0, 0};  // RGBA as sampled (linear); depth in [0]
  float lod_bias = 0.0f;  // -16 .. 16
  float min_lod = 0.0f;
  float max_lod = 1000.0f;
  // 1: isotropic. Above 1: anisotropic as the specification's example:
  // eta = min(rho_max / rho_min, max_anisotropy), lambda from rho_max / eta,
  // and ceil(eta) probes of the min and mip filters spaced along the
  // footprint's longer screen axis, averaged. Up to 16. Cubes filter
  // isotropically (their probes would cross faces).
  float max_anisotropy = 1.0f;
  // Depth textures: sample_compare returns, filtered, 1 where `reference
  // OP texel depth` holds and 0 elsewhere (linear filtering: 2 x 2
  // percentage-closer filtering).
  bool compare_enable = false;
  Compare compare = Compare::kLessEqual;
  // Source colour keying, as DirectDraw's and Direct3D's texture colour
  // key: on RGBA8, BGRA8 and RGBA8_SRGB textures a texel whose stored R, G
  // and B bytes equal color_key reads as transparent black (0, 0, 0, 0)
  // before filtering, so bilinear edges fade out; with an alpha test (or
  // blending) the keyed texels vanish. Other formats ignore it.
  bool color_key_enable = false;
  std::array<uint8_t, 3> color_key{0, 0, 0};
};

struct VertexBinding {
  uint32_t stride = 0;
  bool per_instance = false;  // advance once per instance instead of per vertex
};

struct VertexAttribute {
  uint32_t binding = 0;
  VertexFormat format = VertexFormat::kFloat32x4;
  uint32_t offset = 0;
};

struct Viewport {
  float x = 0, y = 0, width = 0, height = 0;  // width 0: the whole target
  float min_depth = 0, max_depth = 1;
};

struct Scissor {
  int32_t x = 0, y = 0;
  uint32_t width = 0, height = 0;  // 0: no scissor
};

// Polygon offset, as Vulkan defines it: each triangle's window depth moves
// by o = slope * m + constant * r, m = max(|dz/dx|, |dz/dy|) over the
// triangle's plane, r the depth format's resolution (2^-24 for D24, 2^-16
// for D16; for D32F 2^(e - 23), e the exponent of the triangle's largest
// depth), then
// o = min(o, clamp) for clamp > 0 or max(o, clamp) for clamp < 0. For
// shadow maps (push receivers back) and overlays (pull lines forward).
struct DepthBias {
  bool enable = false;
  float constant = 0.0f;
  float slope = 0.0f;
  float clamp = 0.0f;  // 0: no clamp
};

// The stencil test (Vulkan's): passes when (reference & compare_mask) OP
// (stored & compare_mask); then the stored value becomes op(value) under
// write_mask, with fail_op where the stencil test failed, depth_fail_op
// where it passed and the depth test failed, pass_op where both passed.
// Triangles take the state of their facing; needs a depth buffer with
// stencil (D24_UNORM_S8_UINT or D32_FLOAT_S8_UINT).
enum class StencilOp : uint8_t {
  kKeep,
  kZero,
  kReplace,         // the reference
  kIncrementClamp,  // up to 255
  kDecrementClamp,  // down to 0
  kInvert,
  kIncrementWrap,
  kDecrementWrap,
};
inline constexpr uint32_t kStencilOpCount = 8;

struct StencilFace {
  StencilOp fail_op = StencilOp::kKeep;
  StencilOp pass_op = StencilOp::kKeep;
  StencilOp depth_fail_op = StencilOp::kKeep;
  Compare compare = Compare::kAlways;
  uint8_t compare_mask = 0xFF;
  uint8_t write_mask = 0xFF;
  uint8_t reference = 0;
};

struct StencilState {
  bool enable = false;
  StencilFace front{};
  StencilFace back{};
};

struct DepthState {
  bool test = false;
  bool write = true;  // only with test on, as in Vulkan
  Compare compare = Compare::kLess;
  DepthBias bias{};
  // Depth clamp (Vulkan's depthClampEnable): primitives are not clipped at
  // the near and far planes; their depth is clamped to the viewport's depth
  // range instead (w > 0 and the other planes still clip).
  bool clamp = false;
};

// Blending (OpenGL's and Vulkan's): per colour channel,
//   result = op(src * src_factor, dst * dst_factor)
// with src the shader's colour and dst the target's, each in [0, 1] on
// UNORM targets (src and the constant are clamped first) and unclamped on
// float ones; kMin and kMax ignore the factors. Colour and alpha have their
// own factors and op. The Src1 factors read the shader's second output
// (dual-source blending: the pass may then have one colour target only).
// Every write, blended or not, stores what the format can hold: sRGB
// targets blend in linear (dst decoded, the result encoded, alpha linear),
// RGB565 rounds to 5/6/5 bits (dst reads as v / 31, v / 63; alpha as 1),
// RG8 stores blue 0 and alpha 1 (so dst alpha reads as 1), RGBA16F rounds
// to the nearest half float (ties to even, overflow to infinity).
enum class BlendFactor : uint8_t {
  kZero,
  kOne,
  kSrcColor,
  kOneMinusSrcColor,
  kDstColor,
  kOneMinusDstColor,
  kSrcAlpha,
  kOneMinusSrcAlpha,
  kDstAlpha,
  kOneMinusDstAlpha,
  kConstantColor,
  kOneMinusConstantColor,
  kConstantAlpha,
  kOneMinusConstantAlpha,
  kSrcAlphaSaturate,  // min(src alpha, 1 - dst alpha) on colour, 1 on alpha
  kSrc1Color,
  kOneMinusSrc1Color,
  kSrc1Alpha,
  kOneMinusSrc1Alpha,
};
inline constexpr uint32_t kBlendFactorCount = 19;
enum class BlendOp : uint8_t { kAdd, kSubtract, kReverseSubtract, kMin, kMax };
inline constexpr uint32_t kBlendOpCount = 5;
const char* to_string(BlendFactor f);
const char* to_string(BlendOp op);

// Colour write mask bits; a channel whose bit is clear keeps its value.
inline constexpr uint8_t kWriteR = 1, kWriteG = 2, kWriteB = 4, kWriteA = 8, kWriteAll = 15;

struct BlendState {
  bool enable = false;
  BlendFactor src_color = BlendFactor::kOne;
  BlendFactor dst_color = BlendFactor::kZero;
  BlendOp color_op = BlendOp::kAdd;
  BlendFactor src_alpha = BlendFactor::kOne;
  BlendFactor dst_alpha = BlendFactor::kZero;
  BlendOp alpha_op = BlendOp::kAdd;
  uint8_t write_mask = kWriteAll;
};

// src * alpha + dst * (1 - alpha) on all four channels, the usual
// transparency.
inline constexpr BlendState kBlendAlpha{true,
                                        BlendFactor::kSrcAlpha,
                                        BlendFactor::kOneMinusSrcAlpha,
                                        BlendOp::kAdd,
                                        BlendFactor::kSrcAlpha,
                                        BlendFactor::kOneMinusSrcAlpha,
                                        BlendOp::kAdd,
                                        kWriteAll};

// Logic ops on UNORM targets (Vulkan's order), bitwise on the stored bits:
// s is the shader's colour as it would be stored, d the target's. They
// replace blending on UNORM targets (RGB565 included: on its 5/6/5 bits;
// RG8 on red and green). Float targets ignore them and blend as their
// state says. sRGB targets, as Vulkan has it, take no logic op and no
// blending while logic ops are on: the shader's colour is stored encoded.
enum class LogicOp : uint8_t {
  kClear,         // 0
  kAnd,           // s & d
  kAndReverse,    // s & ~d
  kCopy,          // s
  kAndInverted,   // ~s & d
  kNoOp,          // d
  kXor,           // s ^ d
  kOr,            // s | d
  kNor,           // ~(s | d)
  kEquivalent,    // ~(s ^ d)
  kInvert,        // ~d
  kOrReverse,     // s | ~d
  kCopyInverted,  // ~s
  kOrInverted,    // ~s | d
  kNand,          // ~(s & d)
  kSet,           // all ones
};
inline constexpr uint32_t kLogicOpCount = 16;

// Tests on the shader's colour 0 after shading, before stencil and depth
// (the API order: scissor, alpha, chroma key, stencil, depth). A fragment
// that fails one is dropped: no colour, depth or stencil write.
struct AlphaTest {
  bool enable = false;
  Compare compare = Compare::kAlways;  // passes when `alpha OP reference`; NaN alpha fails all but kAlways
  float reference = 0.0f;
};
// As on the 3dfx Voodoo: the colour's R, G and B, rounded to 8 bits as an
// RGBA8 store would round them, equal to the key's means the fragment is
// dropped (alpha is not compared).
struct ChromaKey {
  bool enable = false;
  std::array<uint8_t, 3> key{0, 0, 0};
};

// Fog, mixed into every colour output after the shader (and after the alpha
// test and chroma key, before blending): rgb = f * rgb + (1 - f) * color,
// alpha kept, with the fog factor f clamped to [0, 1] from the fragment's
// distance c = w_clip (the eye-space depth under a perspective projection,
// perspective-correct per pixel):
//   kLinear: f = (end - c) / (end - start)
//   kExp:    f = exp(-density * c)
//   kExp2:   f = exp(-(density * c)^2)
//   kTable:  as the 3dfx Voodoo: 64 factors indexed by window depth z,
//            f = table[i] + (table[i + 1] - table[i]) * t, z * 63 = i + t
// per_vertex: f is computed (and clamped) at each vertex of the primitive
// as set up, from its own c or z, and interpolated perspective-correctly
// across it, as fixed-function OpenGL's per-vertex fog; cheaper to
// evaluate, and close to per-pixel fog where f is nearly linear.
enum class FogMode : uint8_t { kOff, kLinear, kExp, kExp2, kTable };

struct Fog {
  FogMode mode = FogMode::kOff;
  std::array<float, 3> color{0, 0, 0};
  float start = 0.0f, end = 1.0f;  // kLinear; start != end
  float density = 1.0f;            // kExp, kExp2
  std::array<float, 64> table{};   // kTable: the factor at z = i / 63
  bool per_vertex = false;
};

struct PipelineDesc {
  Topology topology = Topology::kTriangleList;
  PolygonMode polygon_mode = PolygonMode::kFill;
  Cull cull = Cull::kNone;
  FrontFace front_face = FrontFace::kCounterClockwise;
  bool primitive_restart = false;  // index 0xFFFF / 0xFFFFFFFF starts a new strip or fan
  float point_size = 1.0f;         // pixels
  DepthState depth;
  std::array<VertexBinding, kMaxVertexBindings> bindings{};
  // Attribute i feeds field i of the shader's Attributes struct.
  std::array<VertexAttribute, kMaxVertexAttributes> attributes{};
  uint32_t attribute_count = 0;    // 0: one per field of the shader's Attributes
  // User clip planes in clip space: a point is kept where dot(plane, posClip) >= 0.
  std::array<std::array<float, 4>, kMaxUserClipPlanes> clip_planes{};
  uint32_t clip_plane_count = 0;
  // Per colour target.
  std::array<BlendState, kMaxColorTargets> blend{};
  std::array<float, 4> blend_constant{0, 0, 0, 0};
  // All colour targets; write masks still apply, blending does not (float
  // and sRGB targets take the shader's colour unmodified, as in Vulkan).
  bool logic_op_enable = false;
  LogicOp logic_op = LogicOp::kCopy;
  // RGB565 targets: a 4 x 4 ordered (Bayer) dither before each channel is
  // rounded to 5 or 6 bits, indexed by window pixel (x & 3, y & 3), so the
  // pattern is fixed to the screen. Other formats ignore it.
  bool dither = false;
  AlphaTest alpha_test{};
  ChromaKey chroma_key{};
  StencilState stencil{};
  Fog fog{};
  // Multisampling. By default a pass with several samples shades once per
  // pixel, at its centre (Centroid<> varyings: at a covered sample when the
  // centre is not), and tests depth and stencil and writes colour per
  // sample. sample_shading shades every covered sample at its own position.
  bool sample_shading = false;
  // Affine interpolation, as the PlayStation and the first software
  // texture mappers had it: every smooth varying (texture coordinates
  // included) is interpolated linearly in screen space, so textures swim
  // and bend on surfaces seen at an angle; 1 / w, and with it
  // frag_coord.w and per-pixel fog distance, reads as 1. To show what
  // perspective-correct interpolation fixes.
  bool affine = false;
  // Colour 0's alpha a (clamped to [0, 1]) keeps the first
  // floor(a * samples + 0.5) samples of each fragment, in sample order
  // (with one sample: a >= 0.5); the fragment's depth write becomes late.
  bool alpha_to_coverage = false;
};

// The output transform: the curve from scene-referred linear colour (any
// value >= 0) to display-referred linear colour in [0, 1]; the target's
// format (or the pass, on RGBA8_UNORM) then encodes it to sRGB.
enum class ToneMap : uint8_t {
  // Stephen Hill's fit of the ACES reference rendering and sRGB output
  // transforms (RRT + ODT): the colour in an ACES-like working space, a
  // rational curve per channel there, back to linear sRGB primaries, clamped
  // to [0, 1]. A filmic toe and shoulder, and very bright colours desaturate
  // towards white.
  kAces,
  kReinhard,  // x / (1 + x) per channel: no toe, a long shoulder that rounds to 1 only past 2^24
  kNone,      // clamp to [0, 1]
};

// The output transform of an HDR frame (post::ToneMapper, and a colour
// attachment's output).
struct ToneMapDesc {
  // A linear multiplier applied before the curve (callers turn EV stops into
  // 2^EV); must be finite and > 0.
  float exposure = 1.0f;
  ToneMap curve = ToneMap::kAces;
  // Compositing over a background colour in display space, as a browser
  // lays a canvas over its page: when set, the source holds colour
  // premultiplied by its alpha (a frame cleared to transparent, then
  // resolved), each pixel's colour is divided by its alpha before the
  // exposure and the curve, and the result is laid over `background`, the
  // colour the output shows where the source is empty (display-referred
  // linear RGBA, straight alpha, each in [0, 1]):
  //   a' = bg.a + a (1 - bg.a),  rgb' = (curve(rgb / a) a + bg.rgb bg.a (1 - a)) / a'
  // (rgb' = 0 where a' = 0; with an opaque background a' = 1 exactly and an
  // empty pixel is bg.rgb exactly). Without it, the colour is taken as it
  // is and alpha copied.
  bool composite = false;
  std::array<float, 4> background{0, 0, 0, 0};
};

// An attachment renders into one level of one layer (a cube face) of its
// texture.
//
// store = false makes it transient (Vulkan's STORE_OP_DONT_CARE): the pass
// tests and writes it in its tiles as usual but need not write it back, so
// afterwards the texture's contents within the render area are undefined
// (the old values, the pass's, or a mix; the same for any thread count).
// For a depth buffer only the pass itself reads, that saves writing the
// whole buffer to memory once per pass.
//
// A colour attachment may also name an output: a single-sample RGBA8_SRGB
// or RGBA8_UNORM texture the size of the attachment (not an attachment
// itself, not sampled by the pass). The attachment must then be
// RGBA16_FLOAT or RGBA32_FLOAT. As each tile is stored for the last time,
// its samples are averaged and taken through the output transform (the
// exposure, the curve and the compositing of `output_transform`), and the
// sRGB bytes are written to the output: a tiling GPU's resolve and tone map
// on store, so the HDR frame need not go through memory (with store =
// false it does not). The bytes are exactly those of storing the
// attachment, Device::resolve when it is multisampled, then
// post::ToneMapper::apply with the same description.
struct ColorAttachment {
  Texture texture;
  uint32_t level = 0;
  uint32_t layer = 0;
  bool clear = true;
  std::array<float, 4> clear_color{0, 0, 0, 1};
  bool store = true;
  Texture output{};
  ToneMapDesc output_transform{};
};

struct DepthAttachment {
  Texture texture;
  uint32_t level = 0;
  uint32_t layer = 0;
  bool clear = true;
  float clear_depth = 1.0f;
  uint8_t clear_stencil = 0;
  bool store = true;  // depth and stencil alike
};

struct PassDesc {
  std::array<ColorAttachment, kMaxColorTargets> color{};
  uint32_t color_count = 1;
  DepthAttachment depth{};  // texture not valid: no depth buffer
  Viewport viewport{};
  Scissor scissor{};
  // The rectangle the attachments' clears apply to (width 0: all of them);
  // outside it the targets keep what they held.
  Scissor clear_rect{};
};

struct VertexBufferView {
  Buffer buffer;
  size_t offset = 0;
};

struct DrawDesc {
  std::array<VertexBufferView, kMaxVertexBindings> vertex_buffers{};
  Buffer index_buffer{};
  size_t index_offset = 0;
  IndexType index_type = IndexType::kNone;
  uint32_t first = 0;     // first index (indexed) or first vertex
  uint32_t count = 0;     // indices or vertices
  int32_t base_vertex = 0;
  uint32_t instance_count = 1;
  uint32_t first_instance = 0;
  std::span<const std::byte> uniforms;  // must be sizeof(Shader::Uniforms); copied
  // What the fragment shader samples: FragmentIn::textures[i] and
  // ::samplers[i]. An empty slot samples as zero. A texture may not be an
  // attachment of the pass that samples it.
  std::array<Texture, kMaxTextureBindings> textures{};
  std::array<Sampler, kMaxTextureBindings> samplers{};
};

// Reinterprets a uniforms struct for DrawDesc::uniforms.
template <class T>
std::span<const std::byte> as_bytes(const T& value) {
  return std::as_bytes(std::span<const T, 1>(&value, 1));
}

// OpenGL's accumulation buffer operations (Device::accumulate), on an
// RGBA32F accumulation texture A and a colour texture C of the same size,
// per pixel and channel, with C read as the shader would see it (UNORM
// bytes / 255; R8 as (r, 0, 0, 1)):
//   kAccumulate: A += value * C       kLoad:     A = value * C
//   kAdd:        A += value           kMultiply: A *= value
//   kReturn:     C = value * A, stored as a draw stores it (clamped and
//                rounded on UNORM targets)
// Multi-pass effects are built on it as early games built them: render N
// jittered frames, accumulate each with value 1 / N, return.
enum class AccumOp : uint8_t { kAccumulate, kLoad, kAdd, kMultiply, kReturn };

// Per-frame pipeline statistics, summed over the workers. With several
// samples per pixel, fragments_shaded and the alpha-test and chroma-key
// counts count shader invocations (pixels, or samples with sample
// shading); fragments_tested, the depth and stencil counts, blended and
// written count samples.
struct FrameStats {
  uint64_t primitives_in = 0;
  uint64_t primitives_culled = 0;   // by facing, zero area or outside the view
  uint64_t primitives_clipped = 0;  // needed real clipping (near, far, w, user planes, guard band)
  uint64_t vertices_shaded = 0;
  uint64_t fragments_shaded = 0;    // covered pixels that ran the fragment shader
  uint64_t fragments_depth_rejected = 0;  // rejected before shading (per pixel or per block)
  uint64_t fragments_alpha_rejected = 0;  // by the alpha test
  uint64_t fragments_chroma_rejected = 0; // by the chroma key
  uint64_t fragments_stencil_rejected = 0;  // by the stencil test
  uint64_t fragments_tested = 0;   // covered samples that reached the per-fragment tests
  uint64_t fragments_blended = 0;  // written through blending (colour target 0's state)
  uint64_t pixels_written = 0;
  uint64_t texels_fetched = 0;
  double front_end_ms = 0;
  double back_end_ms = 0;
  uint32_t flushes = 0;             // back-end runs; more than one when bin memory filled
};

}  // namespace tessera
