// The contract between the library and the kernels compiled from a user's
// shader: plain structs that the front end and back end fill and the
// per-target vertex and fragment kernels (include/tessera/detail/) read.
// Target-independent; nothing here depends on the SIMD width.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>

#include "tessera/detail/srgb_tables.hpp"
#include "tessera/types.hpp"

namespace tessera::detail {

// kCentroid: perspective-correct like kSmooth, evaluated (with several
// samples) at a covered sample when the pixel centre is not covered.
enum class Interp : uint8_t { kSmooth, kFlat, kNoPerspective, kCentroid };

// The pixel layout of a tile buffer: 4 x 4 blocks, block-major, and inside
// a block four 2 x 2 quads, quad-major. Lane l of a 16-pixel block is pixel
// (kBlockLaneX[l], kBlockLaneY[l]); on SIMD lanes a quad is 4 adjacent lanes,
// so derivatives are lane shuffles inside 128-bit blocks.
inline constexpr int kBlockSize = 4;
inline constexpr int kBlockPixels = 16;
inline constexpr uint8_t kBlockLaneX[16] = {0, 1, 0, 1, 2, 3, 2, 3, 0, 1, 0, 1, 2, 3, 2, 3};
inline constexpr uint8_t kBlockLaneY[16] = {0, 0, 1, 1, 0, 0, 1, 1, 2, 2, 3, 3, 2, 2, 3, 3};

// RGBA32F tiles keep each block's 16 pixels as four planes of 16 floats
// (r, g, b, a), so a step of N lanes stores one vector per channel.
//
// Sample positions within a pixel in 1/256 pixel units, from the pixel's
// top-left corner: Vulkan's standard locations (also Direct3D's). With one
// sample it sits at the pixel centre. A multisampled tile holds one plane
// per sample, each in the block layout above; sample s of a triangle is
// rasterized as the triangle moved by the sample's offset from the centre,
// so the rasterizer itself only ever samples pixel centres.
struct SamplePosition {
  int32_t x, y;
};
inline constexpr uint32_t kMaxSamples = 8;
inline constexpr SamplePosition kSamplePositions1[1] = {{128, 128}};
inline constexpr SamplePosition kSamplePositions2[2] = {{192, 192}, {64, 64}};
inline constexpr SamplePosition kSamplePositions4[4] = {{96, 32}, {224, 96}, {32, 160}, {160, 224}};
inline constexpr SamplePosition kSamplePositions8[8] = {{144, 80}, {112, 176}, {208, 144}, {80, 48},
                                                        {48, 208}, {16, 112},  {176, 240}, {240, 16}};
inline constexpr bool valid_sample_count(uint32_t n) { return n == 1 || n == 2 || n == 4 || n == 8; }
// The table for a valid sample count.
inline constexpr const SamplePosition* sample_positions(uint32_t samples) {
  return samples == 8 ? kSamplePositions8 : samples == 4 ? kSamplePositions4 : samples == 2 ? kSamplePositions2
                                                                                         : kSamplePositions1;
}
// The smallest and largest offset of the table, over both axes.
inline constexpr int32_t sample_offset_min(uint32_t samples) {
  int32_t m = 256;
  for (uint32_t s = 0; s < samples; ++s) m = std::min({m, sample_positions(samples)[s].x, sample_positions(samples)[s].y});
  return m;
}
inline constexpr int32_t sample_offset_max(uint32_t samples) {
  int32_t m = 0;
  for (uint32_t s = 0; s < samples; ++s) m = std::max({m, sample_positions(samples)[s].x, sample_positions(samples)[s].y});
  return m;
}

enum class ColorLayout : uint8_t { kRGBA8, kR8, kRGBA32F, kCount };

// A UNORM8 byte b reads as b * kInv255 (the float nearest 1/255): within an
// ulp of b / 255, exact at 0 and 255, one multiply instead of a division.
inline constexpr float kInv255 = 1.0f / 255.0f;

// How a colour target's format differs from its tile layout's plain
// values, applied by blend_color on every write (output_merge-inl.hpp): sRGB encodes
// linear colour (and blending decodes the stored value first), RGB565
// rounds to 5/6/5 bits (with a 4 x 4 ordered dither), RG8 stores blue 0 and
// alpha 1, RGBA16F rounds to half floats. kNone: stored as the layout is.
enum class TargetEncoding : uint8_t { kNone, kSRGB, kRGB565, kRGB565Dither, kRG8, kRGBA16F };

// The 4 x 4 ordered dither: a channel scaled to its 2^bits - 1 steps is
// truncated after adding (M[y][x] + 0.5) / 16 instead of 0.5, M the Bayer
// matrix below. Blocks sit on multiples of 4 pixels (tiles are multiples
// of 16), so (x & 3, y & 3) of a window pixel is its lane's place in its
// block: the thresholds are stored in block lane order, and the pattern
// does not depend on the tile size.
inline constexpr uint8_t kBayer4[4][4] = {{0, 8, 2, 10}, {12, 4, 14, 6}, {3, 11, 1, 9}, {15, 7, 13, 5}};
alignas(64) inline constexpr std::array<float, 16> kDitherThreshold = [] {
  std::array<float, 16> t{};
  for (int l = 0; l < 16; ++l) t[size_t(l)] = (float(kBayer4[kBlockLaneY[l]][kBlockLaneX[l]]) + 0.5f) / 16.0f;
  return t;
}();
enum class DepthLayout : uint8_t { kNone, kD32F, kD24S8, kCount };

// What a shader declares, reflected from its types at registration.
struct ShaderInfo {
  const char* name = "";
  uint32_t attribute_count = 0;
  uint8_t attribute_components[kMaxVertexAttributes] = {};
  uint32_t varying_count = 0;  // scalar components
  Interp interp[kMaxVaryingComponents] = {};
  uint32_t uniform_size = 0;
  uint32_t color_outputs = 1;
  bool writes_depth = false;
  bool discards = false;
  bool writes_sample_mask = false;
};

// One vertex attribute as the vertex kernel reads it.
struct AttributeSource {
  const std::byte* base = nullptr;  // element 0, component 0
  size_t stride = 0;                // bytes between elements
  VertexFormat format = VertexFormat::kFloat32x4;
  bool per_instance = false;
  uint32_t count = 0;               // elements readable from base
};

// Shade vertices [first, first + count) of one instance. Output is SoA:
// component c (posClip x, y, z, w, then the varyings) of vertex i is at
// out[c * out_stride + out_first + i]. out_stride leaves room for a whole
// vector past the last vertex, so kernels store full vectors.
struct VertexJob {
  const AttributeSource* attributes = nullptr;
  const std::byte* uniforms = nullptr;
  uint32_t first = 0;
  uint32_t count = 0;
  uint32_t instance = 0;
  float* out = nullptr;
  size_t out_stride = 0;
  size_t out_first = 0;
};

// A quantity interpolated over a triangle, given at its vertices: f0 at
// vertex 0 and the differences to vertices 1 and 2. With barycentrics
// (l1, l2) of a sample, its value is f0 + d1 * l1 + d2 * l2.
struct Interpolant {
  float f0 = 0, d1 = 0, d2 = 0;
};

inline constexpr uint32_t kTriangleFrontFacing = 1u << 0;
// Barycentrics come from exact 32-bit edge values (see TriangleSetup).
inline constexpr uint32_t kTriangleExactBarycentrics = 1u << 1;
// Bit kTriangleTopLeftEdge0 << i: edge i is a top or left edge.
inline constexpr uint32_t kTriangleTopLeftEdge0 = 1u << 2;
// The scissor cut the pixel bounds: blocks on them need masking (otherwise
// the edges alone decide coverage inside the bounds).
inline constexpr uint32_t kTriangleScissored = 1u << 5;

// Fixed-point edge functions and interpolants of one triangle, as triangle
// setup (src/setup) leaves them for the rasterizer and the fragment kernel.
// Edge i runs from vertex i to vertex i + 1 and is inside where
// A*x + B*y + C >= 0 at a sample position (x, y) in 1/256 pixel units; the
// top-left rule is folded into C (C is one less on edges that are not top
// or left). Edge 0 is zero at vertices 0 and 1, so its value over 2 * area
// is the barycentric of vertex 2; edge 2 gives vertex 1's.
//
// Samples interpolate with barycentrics from the exact integer edge values
// when, for edges 0 and 2, 2 * area + 768 * (|A| + |B|) < 2^31: then every
// sample of a 4 x 4 block that touches the triangle has its edge value in
// 32 bits, and the barycentrics of covered samples are accurate to a float
// rounding however thin the triangle is. Larger triangles interpolate along
// the plane through the three vertices, from a double-precision value at
// each block's origin; their slopes are small enough for float steps.
struct TriangleSetup {
  int64_t edge_c[3];
  int32_t edge_a[3];
  int32_t edge_b[3];
  int32_t min_x, min_y, max_x, max_y;  // pixel bounds, half-open, inside the scissor
  float x0, y0;                        // vertex 0, pixels
  float dx1, dy1, dx2, dy2;            // vertices 1 and 2 relative to vertex 0 (exact)
  float inv_area2;                     // 1 / (2 * area in (1/256 px)^2)
  Interpolant z;                       // window depth
  Interpolant inv_w;                   // 1 / w_clip
  uint32_t flags = 0;
  uint32_t varying_count = 0;
  // Followed in memory by varying_count Interpolants: value / w for smooth
  // varyings, the value for no-perspective ones, and d1 = d2 = 0 for flat.
  const Interpolant* varyings() const { return reinterpret_cast<const Interpolant*>(this + 1); }
};
static_assert(sizeof(TriangleSetup) % alignof(Interpolant) == 0);

// A 4 x 4 block of a tile and the samples of it a triangle covers (bit l is
// lane l of the block layout above).
struct Block {
  uint8_t bx = 0, by = 0;  // in blocks from the tile's origin
  uint16_t mask = 0;
};

// The worker's buffers for the tile it owns, in the block layout above.
struct TileBuffers {
  int32_t x0 = 0, y0 = 0;        // tile origin in pixels
  uint32_t blocks_x = 0, blocks_y = 0;
  // Samples per pixel; sample s of every buffer below starts s * sample_stride
  // pixels (elements of the plane's type, in the block layout) after sample 0.
  uint32_t samples = 1;
  size_t sample_stride = 0;
  void* color[kMaxColorTargets] = {};  // uint32_t RGBA8, uint8_t R8, or 4 float planes per block
  float* depth32 = nullptr;      // D32F
  uint32_t* depth24 = nullptr;   // D24 or D16: unsigned in a 32-bit lane
  uint8_t* stencil = nullptr;    // D24S8 or D32F_S8
  float* hiz_max = nullptr;      // per block, over its depth samples (single-sample tiles only)
  float* hiz_min = nullptr;
};

// Per-draw state the fragment kernel branches on (not specialised on).
struct FragmentState {
  uint32_t color_count = 0;  // attachments written: min(pass, shader outputs)
  bool depth_test = false;
  bool depth_write = false;
  // Compare as three bits: passes when (fragment < stored and less) or
  // (== and equal) or (> and greater).
  bool depth_less = false, depth_equal = false, depth_greater = false;
  // Per colour target; off with every channel written stores as it is.
  BlendState blend[kMaxColorTargets] = {};
  float blend_constant[4] = {};
  TargetEncoding encoding[kMaxColorTargets] = {};
  // Per target: nonzero when its blending is one of the common forms the
  // kernel runs as straight-line code (blend_fast_rgba8, output_merge-inl.hpp).
  uint8_t blend_fast[kMaxColorTargets] = {};
  bool logic_op_enable = false;
  LogicOp logic_op = LogicOp::kCopy;
  AlphaTest alpha_test{};
  ChromaKey chroma_key{};
  StencilState stencil{};  // enable only with a stencil buffer (D24S8, D32F_S8)
  Fog fog{};
  // Depth clamp: window depth is clamped to [z_min, z_max] (NaN to z_max);
  // otherwise to [0, 1].
  bool depth_clamp = false;
  float z_min = 0.0f, z_max = 1.0f;
  // UNORM depth in the 24-bit layout: 2^bits - 1 (D24 or D16).
  float depth_unorm_max = 16777215.0f;
  // Multisampling (tiles with more than one sample): shade once per sample
  // instead of once per pixel; and turn colour 0's alpha into a mask of the
  // first round(alpha * samples) samples.
  bool sample_shading = false;
  bool alpha_to_coverage = false;
};

// FragmentState::blend_fast: kBlendFast, plus which factors are One
// rather than SrcAlpha (source) or OneMinusSrcAlpha (destination), for the
// colour and the alpha channels. Add on both, every channel written, no
// logic op, an RGBA8 target with no encoding.
inline constexpr uint8_t kBlendFast = 1, kBlendFastColorSrcOne = 2, kBlendFastColorDstOne = 4,
                         kBlendFastAlphaSrcOne = 8, kBlendFastAlphaDstOne = 16;

// One per worker, on its own cache line: workers update theirs constantly.
struct alignas(64) WorkerStats {
  uint64_t primitives_in = 0;
  uint64_t primitives_culled = 0;
  uint64_t primitives_clipped = 0;
  uint64_t vertices_shaded = 0;
  uint64_t fragments_shaded = 0;
  uint64_t fragments_depth_rejected = 0;
  uint64_t fragments_alpha_rejected = 0;
  uint64_t fragments_chroma_rejected = 0;
  uint64_t fragments_stencil_rejected = 0;
  uint64_t fragments_tested = 0;
  uint64_t fragments_blended = 0;
  uint64_t pixels_written = 0;
  uint64_t texels_fetched = 0;
};

// ---- Textures, as the sampling kernels (src/texture) read them -------------
// One level of a texture: layer k's row y starts at data + k * layer_bytes +
// y * row_bytes, texels in the read_texture layout of the format (D24S8's
// depth plane: 24-bit depth in a uint32; D32F_S8's: a float).
struct TextureLevelView {
  const uint8_t* data = nullptr;
  uint32_t width = 0, height = 0;
  size_t row_bytes = 0;
  size_t layer_bytes = 0;
};

// What a texture function asks of a sampling kernel, for `lanes` lanes (a
// multiple of 4: whole 2 x 2 quads, lanes 0 1 / 2 3 of each quad, whose
// differences give the implicit derivatives).
enum class SampleOp : uint8_t {
  kImplicit,  // lambda from the quad's derivatives of coord
  kLod,       // lambda = lod[i]
  kBias,      // from the derivatives, plus lod[i]
  kGrad,      // from grad
  kGather,    // component `component` of the 2 x 2 texels of level 0 (lambda 0)
  kFetch,     // texel icoord at level `level` unfiltered; outside it: zero
};
struct SampleArgs {
  SampleOp op = SampleOp::kImplicit;
  uint8_t component = 0;  // kGather
  bool compare = false;   // reference given: result is the filtered comparison, in out[0]
  uint32_t lanes = 0;
  // u, v, then the layer of a 2D array, or a cube's direction x, y, z.
  const float* coord[3] = {};
  const float* lod = nullptr;       // kLod, kBias
  const float* grad[6] = {};        // kGrad: d/dx of coord[0..2], then d/dy
  const float* reference = nullptr;
  const int32_t* icoord[3] = {};    // kFetch: x, y, layer
  int32_t level = 0;                // kFetch
  uint64_t* texels = nullptr;       // where to count texels read (the worker's stats)
};

struct TextureBinding;
struct SamplerBinding;
// out[c * lanes + i]: channel c of lane i (RGBA; depth formats give (d, 0,
// 0, 1), a comparison its result in channel 0).
using SampleFn = void (*)(const TextureBinding&, const SamplerBinding&, const SampleArgs&, float* out);

struct TextureBinding {
  SampleFn sample = nullptr;  // never null; an empty slot's writes zeros
  Format format = Format::kUndefined;
  TextureType type = TextureType::k2D;
  uint32_t levels = 0;  // 0: empty slot
  uint32_t layers = 0;
  TextureLevelView level[kMaxMipLevels] = {};
  // The levels again as the tables the kernels gather from per lane: sizes,
  // and byte offsets from level[0].data (planes stay below 2 GiB); 16
  // entries, so a gather of any 4-bit index stays inside.
  alignas(64) int32_t level_width[16] = {};
  alignas(64) int32_t level_height[16] = {};
  alignas(64) int32_t level_offset[16] = {};
  int32_t layer_bytes = 0;
  // The inline path of sample() (shader_textures.hpp, detail/texel_ops.hpp) reads
  // this texture: 1 for RGBA8_UNORM, 2 for BGRA8_UNORM, 3 for RGBA8_SRGB,
  // 4 for RGBA32_FLOAT, 5 for RGBA16_FLOAT, of type 2D; else 0
  // (shader_textures.hpp's InlineTexels).
  uint8_t direct = 0;
  bool pow2 = false;  // level 0's width and height are powers of two (so every level's are)
};

// SamplerBinding::direct's bits: the inline path may read with this sampler.
inline constexpr uint8_t kDirectNearest = 1;  // min and mag filter nearest
inline constexpr uint8_t kDirectLinear = 2;   // min and mag filter linear
inline constexpr uint8_t kDirectAnyLevels = 4;  // mipmap mode none: level 0 of any chain
inline constexpr uint8_t kDirectTrilinear = 8;  // the level of detail matters: mipmaps, or two filters

struct SamplerBinding {
  SamplerDesc desc{};
  bool valid = false;  // an empty slot samples zero
  // Where lambda changes nothing (one filter for both, no anisotropy; no
  // mipmaps, or a texture of one level) and nothing needs the general
  // kernel (no border, no colour key): kDirectNearest or kDirectLinear,
  // with kDirectAnyLevels where the mipmap mode is none; and
  // kDirectTrilinear where the level of detail matters (mipmaps, or
  // different min and mag filters, which also leave out the first two):
  // the shader then filters at the implicit level inline too. Else 0.
  uint8_t direct = 0;
};

// Texels read by sampling on this thread since the back end last took the
// count (texture/sampler.hpp's take_texel_count). Initial-exec: in
// position-independent code the default model reaches it through a call to
// __tls_get_addr, which the linker relaxes away but around which the
// compiler has already spilled every vector register and cleared the upper
// halves (vzeroupper), once per sample in the fragment kernels' hot loop.
extern constinit thread_local uint64_t t_texels_sampled [[gnu::tls_model("initial-exec")]];

struct FragmentJob {
  const TriangleSetup* tri = nullptr;
  const Block* blocks = nullptr;
  uint32_t block_count = 0;
  // Multisampled tiles: tile->samples masks per block, sample-major within
  // the block (mask of sample s of block i at [i * samples + s]); each
  // Block's own mask is their union.
  const uint16_t* sample_masks = nullptr;
  TileBuffers* tile = nullptr;
  const std::byte* uniforms = nullptr;
  const FragmentState* state = nullptr;
  WorkerStats* stats = nullptr;
  // kMaxTextureBindings of each, the draw's.
  const TextureBinding* textures = nullptr;
  const SamplerBinding* samplers = nullptr;
  // Whether the blocks' hierarchical depth bounds must follow the depth
  // written: false for a tile's last triangle in a back-end run, after
  // which nothing tests them before the tile is loaded or cleared again
  // (both recompute them).
  bool refresh_hiz = true;
};

using VertexKernel = void (*)(const VertexJob&);
using FragmentKernel = void (*)(const FragmentJob&);

// The kernels of one shader compiled for one SIMD target.
struct TargetKernels {
  int64_t target = 0;  // Highway target bit
  VertexKernel vertex = nullptr;
  FragmentKernel fragment[size_t(ColorLayout::kCount)][size_t(DepthLayout::kCount)] = {};
  // The same with the fixed-function state after shading read (blending,
  // logic ops, write masks, alpha test, chroma key, stencil, fog, depth
  // clamp): for draws that use any of it.
  FragmentKernel fragment_ff[size_t(ColorLayout::kCount)][size_t(DepthLayout::kCount)] = {};
};

}  // namespace tessera::detail
