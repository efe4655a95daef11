// The SIMD sampling kernels (src/texture) against the double-precision
// reference sampler (tests/support/reference_sampler.cpp), written from the
// Vulkan specification: seeded random textures, sampler states,
// coordinates and derivatives for every format, filter and address mode,
// on every SIMD target this CPU runs, which must also agree bit for bit.
//
// Tolerances: UNORM formats (and sRGB, decoded to linear) within one 8-bit
// step, 1/255; RGBA16F and RGBA32F (texels in [0, 1] here) within 1e-4,
// which covers float texel coordinates against double ones (|u * size| *
// 2^-24 of a texel) and the float filter sums; depth comparisons within
// 1e-4 as well. Queries the reference flags as within its eps of a
// decision boundary (a nearest texel edge, a mip rounding point, a cube
// face tie...) are not compared: float and double may rightly choose
// differently there.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "core/simd_targets.hpp"
#include "support/reference_sampler.hpp"
#include "support/rng.hpp"
#include "support/sampler_properties.hpp"
#include "tessera/types.hpp"
#include "texture/sampler.hpp"

namespace tessera::test {
namespace {

constexpr Format kColorFormats[] = {Format::kR8_UNORM,    Format::kRGBA8_UNORM,  Format::kRGBA32_FLOAT,
                                    Format::kBGRA8_UNORM, Format::kRGBA8_SRGB,   Format::kRGB565_UNORM,
                                    Format::kRG8_UNORM,   Format::kRGBA16_FLOAT};
constexpr Format kDepthFormats[] = {Format::kD32_FLOAT, Format::kD24_UNORM_S8_UINT, Format::kD16_UNORM,
                                    Format::kD32_FLOAT_S8_UINT};

// A RefTexture in the layout the kernels read (TextureResource's planes):
// layer after layer, each its levels from 0; D24S8's depth plane holds the
// 24-bit depth in a uint32, D32F_S8's the float alone; padding after.
struct KernelTexture {
  std::vector<uint8_t> plane;
  detail::TextureBinding binding;
};

KernelTexture to_kernel(const RefTexture& r, int64_t target) {
  const uint32_t in_bpp = ref_texel_bytes(r.format);
  const uint32_t bpp = r.format == Format::kD24_UNORM_S8_UINT || r.format == Format::kD32_FLOAT_S8_UINT ? 4 : in_bpp;
  size_t layer_pixels = 0;
  std::vector<size_t> level_offset;
  for (uint32_t l = 0; l < r.levels; ++l) {
    level_offset.push_back(layer_pixels);
    layer_pixels += size_t(mip_extent(r.width, l)) * mip_extent(r.height, l);
  }
  KernelTexture k;
  k.plane.assign(layer_pixels * r.layers * bpp + detail::kTexelPadding, 0);
  for (uint32_t l = 0; l < r.levels; ++l) {
    const size_t px = size_t(mip_extent(r.width, l)) * mip_extent(r.height, l);
    for (uint32_t layer = 0; layer < r.layers; ++layer) {
      for (size_t i = 0; i < px; ++i) {
        const uint8_t* src = r.level_bytes[l].data() + (layer * px + i) * in_bpp;
        uint8_t* dst = k.plane.data() + (layer * layer_pixels + level_offset[l] + i) * bpp;
        if (r.format == Format::kD24_UNORM_S8_UINT) {
          uint32_t v;
          std::memcpy(&v, src, 4);
          v >>= 8;
          std::memcpy(dst, &v, 4);
        } else {
          std::memcpy(dst, src, bpp);
        }
      }
    }
  }
  detail::TextureBinding& b = k.binding;
  b.sample = detail::sample_fn_for(target, r.format);
  b.format = r.format;
  b.type = r.type;
  b.levels = r.levels;
  b.layers = r.layers;
  for (uint32_t l = 0; l < r.levels; ++l)
    b.level[l] = {k.plane.data() + level_offset[l] * bpp, mip_extent(r.width, l), mip_extent(r.height, l),
                  size_t(mip_extent(r.width, l)) * bpp, layer_pixels * bpp};
  detail::fill_level_tables(b);
  return k;
}

// How a query reaches the kernel: kImplicit puts the coordinates of a
// whole quad in its four lanes (x + ddx, y + ddy), so the kernel's own
// differences give the derivatives; the reference is then told the float
// differences the kernel sees.
enum class Mode { kAsIs, kQuad };

struct KernelResult {
  std::array<double, 4> value{};
  RefQuery query;  // as the kernel saw it, in float
};

// direct: the binding as draw() makes it (SamplerBinding::direct set, so
// simple states take the kernel's direct path); otherwise the general path.
KernelResult kernel_sample(const KernelTexture& k, const SamplerDesc& s, RefQuery q, Mode mode, uint32_t lanes,
                           bool direct = false) {
  if (q.op == RefOp::kBias) mode = Mode::kQuad;  // a bias always takes the quad's derivatives
  float c[3][16], lod[16], grad[6][16], ref[16];
  int32_t ic[3][16];
  const int nc = 3;
  for (uint32_t i = 0; i < lanes; ++i) {
    for (int j = 0; j < nc; ++j) c[j][i] = float(q.coord[j]);
    for (int j = 0; j < 3; ++j) grad[j][i] = float(q.ddx[j]), grad[3 + j][i] = float(q.ddy[j]);
    lod[i] = float(q.lod);
    ref[i] = float(q.reference);
    for (int j = 0; j < 3; ++j) ic[j][i] = q.icoord[j];
  }
  detail::SampleArgs a;
  a.lanes = lanes;
  a.compare = q.compare;
  for (int j = 0; j < 3; ++j) a.coord[j] = c[j], a.icoord[j] = ic[j];
  for (int j = 0; j < 6; ++j) a.grad[j] = grad[j];
  a.lod = lod;
  a.reference = ref;
  a.level = q.level;
  a.component = uint8_t(q.component);
  switch (q.op) {
    case RefOp::kGrad: a.op = mode == Mode::kQuad ? detail::SampleOp::kImplicit : detail::SampleOp::kGrad; break;
    case RefOp::kLod: a.op = detail::SampleOp::kLod; break;
    case RefOp::kBias: a.op = detail::SampleOp::kBias; break;
    case RefOp::kGather: a.op = detail::SampleOp::kGather; break;
    case RefOp::kFetch: a.op = detail::SampleOp::kFetch; break;
  }
  KernelResult out;
  out.query = q;
  for (int j = 0; j < 3; ++j) out.query.coord[j] = c[j][0], out.query.ddx[j] = grad[j][0], out.query.ddy[j] = grad[3 + j][0];
  out.query.lod = lod[0];
  out.query.reference = ref[0];
  if (mode == Mode::kQuad && (q.op == RefOp::kGrad || q.op == RefOp::kBias)) {
    // Lanes 0 1 / 2 3 of each quad: x, x + ddx / x + ddy, x + ddx + ddy.
    for (uint32_t i = 0; i < lanes; ++i) {
      const int lane = int(i & 3);
      for (int j = 0; j < nc; ++j)
        c[j][i] = float(q.coord[j] + ((lane & 1) ? q.ddx[j] : 0.0) + ((lane & 2) ? q.ddy[j] : 0.0));
    }
    for (int j = 0; j < nc; ++j) {
      out.query.coord[j] = c[j][0];
      out.query.ddx[j] = double(c[j][1] - c[j][0]);
      out.query.ddy[j] = double(c[j][2] - c[j][0]);
    }
  }
  float result[64];
  detail::SamplerBinding sb{s, true};
  if (direct) sb.direct = detail::direct_modes(s);
  k.binding.sample(k.binding, sb, a, result);
  for (int ch = 0; ch < 4; ++ch) out.value[size_t(ch)] = result[size_t(ch) * lanes];
  return out;
}

double tolerance_for(Format f, bool compare) {
  if (compare) return 1e-4;
  if (f == Format::kRGBA32_FLOAT || f == Format::kRGBA16_FLOAT || f == Format::kD32_FLOAT ||
      f == Format::kD32_FLOAT_S8_UINT)
    return 1e-4;
  return 1.0 / 255.0 + 1e-6;
}

RefTexture random_texture(Rng& rng, TextureType type, Format f) {
  static constexpr uint32_t kSizes[] = {1, 2, 3, 4, 5, 8, 13, 16, 31, 64};
  uint32_t w = kSizes[rng.range(0, 9)], h = kSizes[rng.range(0, 9)];
  uint32_t layers = rng.range(0, 3) == 0 ? 3 : 1;
  if (type == TextureType::kCube) w = h = kSizes[rng.range(0, 7)], layers = 6;
  const uint32_t levels = rng.coin() ? 0 : 1;
  RefTexture t = ref_make_texture(type, f, w, h, layers, levels);
  for (uint32_t l = 0; l < t.levels; ++l)
    for (uint32_t layer = 0; layer < t.layers; ++layer)
      for (uint32_t y = 0; y < mip_extent(h, l); ++y)
        for (uint32_t x = 0; x < mip_extent(w, l); ++x)
          ref_store_texel(t, l, layer, int32_t(x), int32_t(y),
                          {rng.uniform(0, 1), rng.uniform(0, 1), rng.uniform(0, 1), rng.uniform(0, 1)});
  return t;
}

SamplerDesc random_sampler(Rng& rng, bool depth) {
  SamplerDesc s;
  s.mag_filter = rng.coin() ? Filter::kLinear : Filter::kNearest;
  s.min_filter = rng.coin() ? Filter::kLinear : Filter::kNearest;
  s.mipmap_mode = MipmapMode(rng.range(0, 2));
  s.address_u = AddressMode(rng.range(0, 4));
  s.address_v = AddressMode(rng.range(0, 4));
  s.border_color = {float(rng.uniform(0, 1)), float(rng.uniform(0, 1)), float(rng.uniform(0, 1)), 1.0f};
  if (rng.range(0, 3) == 0) s.lod_bias = float(rng.uniform(-2, 2));
  if (rng.range(0, 3) == 0) s.min_lod = float(rng.uniform(0, 2)), s.max_lod = s.min_lod + float(rng.uniform(0, 4));
  static constexpr float kAniso[] = {1, 1, 2, 4, 8, 16, 3.5f};
  s.max_anisotropy = kAniso[rng.range(0, 6)];
  if (depth && rng.coin()) {
    s.compare_enable = true;
    s.compare = Compare(rng.range(0, 7));
  }
  return s;
}

RefQuery random_query(Rng& rng, const RefTexture& t) {
  RefQuery q;
  const int op = rng.range(0, 9);
  q.op = op < 5 ? RefOp::kGrad : op < 7 ? RefOp::kLod : op < 8 ? RefOp::kBias : op < 9 ? RefOp::kGather : RefOp::kFetch;
  if (t.type == TextureType::kCube) {
    for (double& c : q.coord) c = rng.uniform(-1, 1);
  } else {
    q.coord[0] = rng.uniform(-2.5, 3.5), q.coord[1] = rng.uniform(-2.5, 3.5);
    q.coord[2] = rng.uniform(-0.7, double(t.layers) + 0.3);
  }
  // Footprints from a tenth of a texel to 64 texels, any shape and angle.
  const double scale = std::exp2(rng.uniform(-3.3, 6)) / double(std::max(t.width, t.height));
  const double aspect = std::exp2(rng.uniform(0, 4)), angle = rng.uniform(0, 6.283185307179586);
  const double major[2] = {std::cos(angle) * scale * aspect, std::sin(angle) * scale * aspect};
  const double minor[2] = {-std::sin(angle) * scale, std::cos(angle) * scale};
  const bool swap = rng.coin();
  for (int j = 0; j < 2; ++j) q.ddx[j] = swap ? minor[j] : major[j], q.ddy[j] = swap ? major[j] : minor[j];
  if (t.type == TextureType::kCube) q.ddx[2] = rng.uniform(-1, 1) * scale, q.ddy[2] = rng.uniform(-1, 1) * scale;
  q.lod = q.op == RefOp::kLod ? rng.uniform(-1.5, 7) : rng.uniform(-1.5, 1.5);
  q.reference = rng.uniform(-0.1, 1.1);
  q.compare = true;
  q.component = rng.range(0, 3);
  q.level = rng.range(0, int(t.levels));  // one past the last: zero
  q.icoord[0] = rng.range(-1, int(t.width)), q.icoord[1] = rng.range(-1, int(t.height));
  q.icoord[2] = rng.range(0, int(t.layers) - 1);
  return q;
}

std::string describe(const RefTexture& t, const SamplerDesc& s, const RefQuery& q) {
  std::string r = std::string(to_string(t.format)) + (t.type == TextureType::kCube ? " cube " : " 2D ") +
                  std::to_string(t.width) + "x" + std::to_string(t.height) + " layers " +
                  std::to_string(t.layers) + " levels " + std::to_string(t.levels) + "; sampler mag " +
                  std::to_string(int(s.mag_filter)) + " min " + std::to_string(int(s.min_filter)) + " mip " +
                  std::to_string(int(s.mipmap_mode)) + " addr " + std::to_string(int(s.address_u)) + "/" +
                  std::to_string(int(s.address_v)) + " aniso " + std::to_string(s.max_anisotropy) + " bias " +
                  std::to_string(s.lod_bias) + " lod [" + std::to_string(s.min_lod) + ", " +
                  std::to_string(s.max_lod) + "] compare " + std::to_string(s.compare_enable) + "; op " +
                  std::to_string(int(q.op)) + " coord " + std::to_string(q.coord[0]) + " " +
                  std::to_string(q.coord[1]) + " " + std::to_string(q.coord[2]) + " ddx " +
                  std::to_string(q.ddx[0]) + " " + std::to_string(q.ddx[1]) + " ddy " + std::to_string(q.ddy[0]) +
                  " " + std::to_string(q.ddy[1]) + " lod " + std::to_string(q.lod);
  return r;
}

void run_random(TextureType type, const Format* formats, size_t count, bool depth, uint64_t seed, int textures,
                int queries) {
  const std::vector<int64_t> targets = detail::runnable_targets();
  ASSERT_FALSE(targets.empty());
  Rng rng(seed);
  int compared = 0, skipped = 0, failures = 0;
  for (size_t fi = 0; fi < count; ++fi) {
    const Format f = formats[fi];
    for (int ti = 0; ti < textures; ++ti) {
      const RefTexture tex = random_texture(rng, type, f);
      std::vector<KernelTexture> kernels;
      for (int64_t target : targets) kernels.push_back(to_kernel(tex, target));
      for (int qi = 0; qi < queries; ++qi) {
        const SamplerDesc s = random_sampler(rng, depth);
        RefQuery q = random_query(rng, tex);
        if (q.op == RefOp::kFetch) q.compare = false;
        const Mode mode = rng.coin() ? Mode::kQuad : Mode::kAsIs;
        std::array<double, 4> first{};
        RefQuery seen;
        for (size_t k = 0; k < targets.size(); ++k) {
          const KernelResult r = kernel_sample(kernels[k], s, q, mode, detail::sample_lanes_for(targets[k]));
          const KernelResult rd =
              kernel_sample(kernels[k], s, q, mode, detail::sample_lanes_for(targets[k]), /*direct=*/true);
          for (int c = 0; c < 4; ++c)
            ASSERT_EQ(std::memcmp(&r.value[size_t(c)], &rd.value[size_t(c)], sizeof(double)), 0)
                << "the direct path differs from the general one: " << describe(tex, s, q);
          if (k == 0) {
            first = r.value, seen = r.query;
          } else {
            for (int c = 0; c < 4; ++c)
              ASSERT_EQ(std::memcmp(&first[size_t(c)], &r.value[size_t(c)], sizeof(double)), 0)
                  << "targets disagree: " << describe(tex, s, q);
          }
        }
        const RefResult ref = ref_sample(tex, s, seen);
        if (ref.near_boundary) {
          ++skipped;
          continue;
        }
        ++compared;
        const double tol = tolerance_for(f, q.compare && s.compare_enable);
        for (int c = 0; c < 4; ++c) {
          const double want = ref.value[size_t(c)], got = first[size_t(c)];
          if (!(std::fabs(want - got) <= tol * std::max(1.0, std::fabs(want)))) {
            if (++failures <= 8)
              ADD_FAILURE() << "channel " << c << ": kernel " << got << ", reference " << want << "; "
                            << describe(tex, s, seen);
            break;
          }
        }
      }
    }
  }
  EXPECT_EQ(failures, 0) << failures << " of " << compared << " queries differ";
  // The boundary skips must stay rare, or the test compares little.
  EXPECT_LT(skipped, compared / 5 + 10) << skipped << " skipped, " << compared << " compared";
}

TEST(Sampler, ColourFormatsMatchTheReference2D) {
  run_random(TextureType::k2D, kColorFormats, std::size(kColorFormats), false, 0x5A3D1E, 12, 150);
}
TEST(Sampler, DepthFormatsAndComparisonMatchTheReference) {
  run_random(TextureType::k2D, kDepthFormats, std::size(kDepthFormats), true, 0xD3E7, 10, 150);
}
TEST(Sampler, CubesMatchTheReference) {
  run_random(TextureType::kCube, kColorFormats, std::size(kColorFormats), false, 0xC0BE, 6, 120);
  run_random(TextureType::kCube, kDepthFormats, std::size(kDepthFormats), true, 0xC0BF, 4, 120);
}

// The properties of sampler_properties.hpp, run on the kernels of every
// target.
SampleFunc kernel_func(int64_t target) {
  return [target](const RefTexture& t, const SamplerDesc& s, const RefQuery& q) {
    const KernelTexture k = to_kernel(t, target);
    return kernel_sample(k, s, q, Mode::kAsIs, detail::sample_lanes_for(target)).value;
  };
}
constexpr double kPropertyTolerance = 2e-6;

TEST(SamplerProperties, TexelCentresReturnTheTexel) {
  for (int64_t target : detail::runnable_targets())
    EXPECT_TRUE(texel_centres_return_texels(kernel_func(target), kPropertyTolerance, 11)) << target;
}
TEST(SamplerProperties, AddressModesAreExactAtAndBeyondEdges) {
  for (int64_t target : detail::runnable_targets())
    EXPECT_TRUE(address_modes_exact_at_edges(kernel_func(target), kPropertyTolerance)) << target;
}
TEST(SamplerProperties, LodNeverDecreasesAsTheScaleGrows) {
  for (int64_t target : detail::runnable_targets())
    EXPECT_TRUE(lod_monotone_in_scale(kernel_func(target), kPropertyTolerance, 12)) << target;
}
TEST(SamplerProperties, OddLevelSizes) {
  for (int64_t target : detail::runnable_targets())
    EXPECT_TRUE(odd_mip_levels_exact(kernel_func(target), kPropertyTolerance)) << target;
}
TEST(SamplerProperties, CubeEdgesAndCornersBlendExactly) {
  for (int64_t target : detail::runnable_targets())
    EXPECT_TRUE(cube_edges_and_corners_blend(kernel_func(target), kPropertyTolerance)) << target;
}
TEST(SamplerProperties, CompareGivesTheFractionPassing) {
  for (int64_t target : detail::runnable_targets())
    EXPECT_TRUE(compare_gives_fraction_passing(kernel_func(target), kPropertyTolerance, 13)) << target;
}

// Coordinates no float sampler can place (NaN, infinities, 1e30) read
// inside the texture, never outside it.
TEST(Sampler, NonFiniteAndHugeCoordinatesStayInside) {
  for (int64_t target : detail::runnable_targets()) {
    RefTexture t = ref_make_texture(TextureType::k2D, Format::kRGBA8_UNORM, 5, 3, 2, 0);
    for (uint32_t l = 0; l < t.levels; ++l)
      for (uint32_t layer = 0; layer < 2; ++layer)
        for (uint32_t y = 0; y < mip_extent(3, l); ++y)
          for (uint32_t x = 0; x < mip_extent(5, l); ++x) ref_store_texel(t, l, layer, int32_t(x), int32_t(y), {0.5, 0.5, 0.5, 1});
    const KernelTexture k = to_kernel(t, target);
    const double bad[] = {NAN, INFINITY, -INFINITY, 1e30, -1e30, 3e9};
    for (AddressMode m : {AddressMode::kRepeat, AddressMode::kMirroredRepeat, AddressMode::kClampToEdge,
                          AddressMode::kClampToBorder, AddressMode::kMirrorClampToEdge}) {
      SamplerDesc s{.address_u = m, .address_v = m, .border_color = {0.5f, 0.5f, 0.5f, 1.0f}, .max_anisotropy = 16};
      for (double v : bad) {
        for (RefOp op : {RefOp::kGrad, RefOp::kLod, RefOp::kGather}) {
          RefQuery q;
          q.op = op;
          q.coord[0] = v, q.coord[1] = 0.5, q.coord[2] = v;
          q.ddx[0] = v, q.ddy[1] = 0.01, q.lod = v;
          const auto r = kernel_sample(k, s, q, Mode::kAsIs, detail::sample_lanes_for(target)).value;
          for (double c : r) EXPECT_TRUE(std::isnan(c) || (c >= 0.0 && c <= 1.0)) << c;
          EXPECT_NEAR(r[0], 0.5 * 128.0 / 127.5, 0.01) << "mode " << int(m) << " value " << v;
        }
      }
    }
  }
}

}  // namespace
}  // namespace tessera::test
