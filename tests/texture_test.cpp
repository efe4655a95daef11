// Textures through the public API: the validation of texture, region and
// sampler calls and of draw bindings, region uploads and read-back, mip
// chains from generate_mipmaps against box filters computed here, rendering
// into a level or layer and sampling it later, and textured draws that give
// the same bytes on every thread count and SIMD target. Draws use the bench
// scenes' TexturedColor shader (colour = texture 0 at uv * vertex colour).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <iterator>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "bench_scenes.hpp"
#include "bench_shaders.hpp"
#include "crate.hpp"
#include "support/render_helpers.hpp"
#include "support/rng.hpp"
#include "tessera/device.hpp"
#include "tessera/image.hpp"
#include "tessera/math.hpp"

namespace tessera::test {
namespace {

using Bytes = std::vector<std::byte>;
using Color = std::array<float, 4>;
using Rgba8 = std::array<uint8_t, 4>;

template <class T>
T must(Result<T> r) {
  EXPECT_TRUE(r.ok()) << r.error().message;
  return r.ok() ? std::move(r).value() : T{};
}

// A failed call with this code whose message contains `names` (the value
// or rule at fault), for Status and Result alike.
template <class R>
::testing::AssertionResult fails_with(const R& r, ErrorCode code, const std::string& names) {
  if (r.ok())
    return ::testing::AssertionFailure() << "succeeded; expected " << to_string(code) << " naming '" << names << "'";
  const Error& e = r.error();
  if (e.code != code)
    return ::testing::AssertionFailure() << "gave " << to_string(e.code) << " (" << e.message << "), expected "
                                         << to_string(code);
  if (e.message.find(names) == std::string::npos)
    return ::testing::AssertionFailure() << "message '" << e.message << "' does not name '" << names << "'";
  return ::testing::AssertionSuccess();
}

template <class T>
Bytes bytes_of(const std::vector<T>& v) {
  const auto b = std::as_bytes(std::span(v));
  return Bytes(b.begin(), b.end());
}

Rgba8 texel_at(const Bytes& level, uint32_t width, uint32_t x, uint32_t y) {
  Rgba8 t;
  std::memcpy(t.data(), level.data() + (size_t(y) * width + x) * 4, 4);
  return t;
}


// IEC 61966-2-1 in double, independent of the library's tables.
double srgb_decode(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
double srgb_encode(double l) { return l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055; }

// ---- The box filter of a mip step, in double ------------------------------------

// One axis: the texels of the level above under destination texel x and
// their weights. An even size halves, a half each; an odd size s = 2n + 1
// has n texels whose footprints [x s / n, (x + 1) s / n) cover 2x, 2x + 1
// and 2x + 2 by (n - x) / s, n / s and (x + 1) / s; size 1 stays itself.
struct Tap {
  uint32_t index;
  double weight;
};
std::vector<Tap> box_taps(uint32_t src, uint32_t x) {
  if (src == 1) return {{0, 1.0}};
  if (src % 2 == 0) return {{2 * x, 0.5}, {2 * x + 1, 0.5}};
  const double s = src, n = (src - 1) / 2;
  return {{2 * x, (n - x) / s}, {2 * x + 1, n / s}, {2 * x + 2, (x + 1) / s}};
}

// The next level of a width x height level of 4-byte texels; `decode` and
// `encode` map a byte to the value filtered and back (sRGB colour is
// filtered in linear), rounding to nearest.
template <class Decode, class Encode>
Bytes box_downsample(const Bytes& src, uint32_t width, uint32_t height, Decode decode, Encode encode) {
  const uint32_t dw = mip_extent(width, 1), dh = mip_extent(height, 1);
  Bytes dst(size_t(dw) * dh * 4);
  for (uint32_t y = 0; y < dh; ++y) {
    for (uint32_t x = 0; x < dw; ++x) {
      for (uint32_t c = 0; c < 4; ++c) {
        double sum = 0;
        for (const Tap& ty : box_taps(height, y))
          for (const Tap& tx : box_taps(width, x))
            sum += ty.weight * tx.weight * decode(c, uint8_t(src[(size_t(ty.index) * width + tx.index) * 4 + c]));
        dst[(size_t(y) * dw + x) * 4 + c] = std::byte(encode(c, sum));
      }
    }
  }
  return dst;
}
Bytes box_downsample_unorm8(const Bytes& src, uint32_t width, uint32_t height) {
  return box_downsample(
      src, width, height, [](uint32_t, uint8_t v) { return double(v); },
      [](uint32_t, double v) { return uint8_t(std::floor(v + 0.5)); });
}

// The largest channel difference of two 8-bit images of equal size.
int max_step_difference(const Bytes& a, const Bytes& b) {
  int worst = a.size() == b.size() ? 0 : 256;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    worst = std::max(worst, std::abs(int(a[i]) - int(b[i])));
  return worst;
}

Bytes random_bytes(size_t n, Rng& rng) {
  Bytes out(n);
  for (std::byte& b : out) b = std::byte(rng.next() & 0xFF);
  return out;
}

// A valid texel of f in read_texture's layout: depths in [0, 1], stencil
// words with only their low byte set, finite floats.
void random_texel(Format f, Rng& rng, std::byte* out) {
  const uint32_t bpp = bytes_per_pixel(f);
  if (f == Format::kD32_FLOAT || f == Format::kD32_FLOAT_S8_UINT) {
    const float depth = float(rng.uniform(0.0, 1.0));
    std::memcpy(out, &depth, 4);
    if (f == Format::kD32_FLOAT_S8_UINT) {
      const uint32_t stencil = uint32_t(rng.range(0, 255));
      std::memcpy(out + 4, &stencil, 4);
    }
  } else if (f == Format::kRGBA32_FLOAT) {
    for (int c = 0; c < 4; ++c) {
      const float v = float(rng.uniform(-4.0, 4.0));
      std::memcpy(out + 4 * c, &v, 4);
    }
  } else {
    for (uint32_t i = 0; i < bpp; ++i) out[i] = std::byte(rng.next() & 0xFF);
  }
}
Bytes random_texels(Format f, size_t count, Rng& rng) {
  Bytes out(count * bytes_per_pixel(f));
  for (size_t i = 0; i < count; ++i) random_texel(f, rng, out.data() + i * bytes_per_pixel(f));
  return out;
}

// ---- Draws through TexturedColor ---------------------------------------------------

struct TexVertex {
  float x, y, z;
  float r, g, b, a;
  float u, v;
};

// Two triangles over the window rectangle (x0, y0)-(x1, y1) in pixels,
// uv from (u0, v0) at its top left to (u1, v1) at its bottom right.
std::vector<TexVertex> quad(float x0, float y0, float x1, float y1, Color c = {1, 1, 1, 1},
                            std::array<float, 4> uv = {0, 0, 1, 1}) {
  const TexVertex tl{x0, y0, 0, c[0], c[1], c[2], c[3], uv[0], uv[1]};
  const TexVertex tr{x1, y0, 0, c[0], c[1], c[2], c[3], uv[2], uv[1]};
  const TexVertex br{x1, y1, 0, c[0], c[1], c[2], c[3], uv[2], uv[3]};
  const TexVertex bl{x0, y1, 0, c[0], c[1], c[2], c[3], uv[0], uv[3]};
  return {tl, tr, br, tl, br, bl};
}

struct Draw {
  std::vector<TexVertex> vertices;
  Texture texture{};
  Sampler sampler{};
};

DrawDesc draw_desc(Buffer vertices, uint32_t count, const app::BenchUniforms& u, Texture t, Sampler s) {
  DrawDesc d;
  d.vertex_buffers[0] = {vertices, 0};
  d.count = count;
  d.uniforms = tessera::as_bytes(u);
  d.textures[0] = t;
  d.samplers[0] = s;
  return d;
}

class TextureTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto d = Device::create({.threads = 2});
    ASSERT_TRUE(d.ok()) << d.error().message;
    dev_.emplace(std::move(*d));
    textured_ = must(dev().create_pipeline(app::TexturedColor_program(), {}));
    white_ = texture({.width = 1, .height = 1});
    const Bytes white(4, std::byte{255});
    ASSERT_TRUE(dev().write_texture(white_, white));
    nearest_ = must(dev().create_sampler(
        {.mag_filter = Filter::kNearest, .min_filter = Filter::kNearest, .mipmap_mode = MipmapMode::kNearest}));
  }

  Device& dev() { return *dev_; }
  Texture texture(const TextureDesc& desc) { return must(dev().create_texture(desc)); }

  // One pass of the draws over a width x height attachment, positions in
  // its window pixels; the first error (vertex buffers freed either way).
  Status render(const PassDesc& pass, uint32_t width, uint32_t height, const std::vector<Draw>& draws) {
    const app::BenchUniforms u{window_to_clip(width, height)};
    std::vector<Buffer> buffers;
    Status s;
    for (const Draw& d : draws) {
      auto b = dev().create_buffer({std::as_bytes(std::span(d.vertices))});
      if (!b) {
        s = b.error();
        break;
      }
      buffers.push_back(*b);
    }
    if (s) s = dev().begin_pass(pass);
    if (s) {
      for (size_t i = 0; i < draws.size() && s; ++i)
        s = dev().draw(textured_, draw_desc(buffers[i], uint32_t(draws[i].vertices.size()), u, draws[i].texture,
                                            draws[i].sampler));
      const Status ended = dev().end_pass();
      if (s) s = ended;
    }
    for (Buffer b : buffers) EXPECT_TRUE(dev().destroy(b));
    return s;
  }

  // A width x height RGBA8 target cleared to `clear` with the draws in it, read back.
  Bytes render_rgba8(uint32_t width, uint32_t height, Color clear, const std::vector<Draw>& draws) {
    const Texture target = texture({.width = width, .height = height});
    PassDesc pass;
    pass.color[0] = {.texture = target, .clear_color = clear};
    Status s = render(pass, width, height, draws);
    EXPECT_TRUE(s) << s.error().message;
    Bytes out(size_t(width) * height * 4);
    EXPECT_TRUE(dev().read_texture(target, out));
    EXPECT_TRUE(dev().destroy(target));
    return out;
  }

  // Level `level` of layer `layer`, whole; the caller gives its size.
  Bytes read_level(Texture t, Format f, uint32_t width, uint32_t height, uint32_t level, uint32_t layer = 0) {
    Bytes out(size_t(width) * height * bytes_per_pixel(f));
    Status s = dev().read_texture(t, {.level = level, .layer = layer}, out);
    EXPECT_TRUE(s) << s.error().message;
    return out;
  }

  // That the device still renders after failed calls: a white quad over
  // the middle of a blue 8 x 8 target.
  void expect_device_renders() {
    const Bytes out = render_rgba8(8, 8, {0, 0, 1, 1}, {{quad(2, 2, 6, 6), white_, nearest_}});
    ASSERT_EQ(out.size(), 8u * 8u * 4u);
    EXPECT_EQ(texel_at(out, 8, 4, 4), (Rgba8{255, 255, 255, 255}));
    EXPECT_EQ(texel_at(out, 8, 0, 0), (Rgba8{0, 0, 255, 255}));
  }

  std::optional<Device> dev_;
  Pipeline textured_{};
  Texture white_{};
  Sampler nearest_{};
};

// ---- 1. Bad input ---------------------------------------------------------------------

TEST_F(TextureTest, CreateTextureRejectsImpossibleDescriptions) {
  struct Case {
    const char* what;
    TextureDesc desc;
    ErrorCode code;
    const char* names;
  };
  const Case cases[] = {
      {"width 0", {.width = 0, .height = 16}, ErrorCode::kInvalidSize, "texture size 0x16"},
      {"height 0", {.width = 16, .height = 0}, ErrorCode::kInvalidSize, "texture size 16x0"},
      {"width 16385", {.width = 16385, .height = 16}, ErrorCode::kInvalidSize, "texture size 16385x16"},
      {"height 16385", {.width = 16, .height = 16385}, ErrorCode::kInvalidSize, "texture size 16x16385"},
      {"mip levels past the chain", {.width = 16, .height = 8, .mip_levels = 6}, ErrorCode::kInvalidArgument,
       "6 mip levels asked of a 16x8 texture, whose chain has 5"},
      {"layers 0", {.width = 16, .height = 16, .layers = 0}, ErrorCode::kInvalidSize, "layer count 0"},
      {"layers 2049", {.width = 16, .height = 16, .layers = 2049}, ErrorCode::kInvalidSize, "layer count 2049"},
      {"cube not square", {.width = 16, .height = 8, .type = TextureType::kCube, .layers = 6},
       ErrorCode::kInvalidArgument, "cube texture has 6 square layers; asked 6 of 16x8"},
      {"cube of 5 layers", {.width = 16, .height = 16, .type = TextureType::kCube, .layers = 5},
       ErrorCode::kInvalidArgument, "asked 5 of 16x16"},
      {"multisampled with mips", {.width = 16, .height = 16, .samples = 4, .mip_levels = 2},
       ErrorCode::kUnsupported, "multisampled texture has one mip level"},
      {"256 GiB of layers",
       {.width = 16384, .height = 16384, .format = Format::kRGBA32_FLOAT, .layers = 64},
       ErrorCode::kInvalidSize, "over the 16 GiB limit"},
  };
  for (const Case& c : cases) EXPECT_TRUE(fails_with(dev().create_texture(c.desc), c.code, c.names)) << c.what;
  // The limits themselves are accepted.
  EXPECT_TRUE(dev().create_texture({.width = 16, .height = 8, .mip_levels = 5}));
  EXPECT_TRUE(dev().create_texture({.width = 1, .height = 1, .layers = 2048}));
  EXPECT_TRUE(dev().create_texture({.width = 4, .height = 4, .type = TextureType::kCube, .layers = 6}));
  expect_device_renders();
}

TEST_F(TextureTest, OutOfRangeRegionsFailAndTouchNothing) {
  // Levels 8x4, 4x2, 2x1; two layers.
  const TextureDesc desc{.width = 8, .height = 4, .mip_levels = 3, .layers = 2};
  const Texture t = texture(desc);
  Rng rng(7);
  std::vector<Bytes> before;
  for (uint32_t layer = 0; layer < 2; ++layer) {
    for (uint32_t level = 0; level < 3; ++level) {
      before.push_back(random_bytes(size_t(mip_extent(8, level)) * mip_extent(4, level) * 4, rng));
      ASSERT_TRUE(dev().write_texture(t, {.level = level, .layer = layer}, before.back()));
    }
  }
  struct Case {
    const char* what;
    TextureRegion region;
    size_t bytes;
    ErrorCode code;
    const char* names;
  };
  const Case cases[] = {
      {"level past the chain", {.level = 3}, 4, ErrorCode::kInvalidArgument,
       "level 3 layer 0 of a texture with 3 levels and 2 layers"},
      {"layer past the array", {.layer = 2}, 8 * 4 * 4, ErrorCode::kInvalidArgument,
       "level 0 layer 2 of a texture with 3 levels and 2 layers"},
      {"origin right of level 0", {.x = 8}, 4, ErrorCode::kInvalidSize, "origin 8,0 is outside level 0 (8x4)"},
      {"origin below level 1", {.level = 1, .y = 2}, 4, ErrorCode::kInvalidSize,
       "origin 0,2 is outside level 1 (4x2)"},
      {"width past the edge", {.x = 6, .width = 3, .height = 1}, 12, ErrorCode::kInvalidSize,
       "a 3x1 region at 6,0 reaches past level 0 (8x4)"},
      {"height past the edge", {.level = 2, .layer = 1, .width = 1, .height = 2}, 8, ErrorCode::kInvalidSize,
       "a 1x2 region at 0,0 reaches past level 2 (2x1)"},
      {"data short of the region", {.level = 1, .x = 1, .width = 2, .height = 2}, 15, ErrorCode::kInvalidSize,
       "a 2x2 region needs 16 bytes, got 15"},
      {"data beyond the region", {.level = 1, .x = 1, .width = 2, .height = 2}, 17, ErrorCode::kInvalidSize,
       "a 2x2 region needs 16 bytes, got 17"},
  };
  for (const Case& c : cases) {
    const Bytes data(c.bytes, std::byte{0x5A});
    EXPECT_TRUE(fails_with(dev().write_texture(t, c.region, data), c.code, "write_texture: " + std::string(c.names)))
        << c.what;
    Bytes out(c.bytes, std::byte{0xA5});
    EXPECT_TRUE(fails_with(dev().read_texture(t, c.region, out), c.code, "read_texture: " + std::string(c.names)))
        << c.what;
    EXPECT_EQ(out, Bytes(c.bytes, std::byte{0xA5})) << c.what << ": a failed read wrote into its output";
  }
  // The whole-texture calls: level 0 of layer 0, 128 bytes.
  EXPECT_TRUE(fails_with(dev().write_texture(t, Bytes(127)), ErrorCode::kInvalidSize, "needs 128 bytes, got 127"));
  EXPECT_TRUE(fails_with(dev().write_texture(t, Bytes(129)), ErrorCode::kInvalidSize, "needs 128 bytes, got 129"));
  Bytes short_out(127);
  EXPECT_TRUE(fails_with(dev().read_texture(t, short_out), ErrorCode::kInvalidSize, "needs 128 bytes, got 127"));

  size_t i = 0;
  for (uint32_t layer = 0; layer < 2; ++layer)
    for (uint32_t level = 0; level < 3; ++level, ++i)
      EXPECT_EQ(read_level(t, desc.format, mip_extent(8, level), mip_extent(4, level), level, layer), before[i])
          << "level " << level << " layer " << layer << " changed";
  expect_device_renders();
}

TEST_F(TextureTest, CreateSamplerRejectsStateOutsideItsRanges) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  struct Case {
    const char* what;
    SamplerDesc desc;
    const char* names;
  };
  auto with = [](auto change) {
    SamplerDesc d;
    change(d);
    return d;
  };
  const Case cases[] = {
      {"NaN lod_bias", with([&](SamplerDesc& d) { d.lod_bias = nan; }), "lod_bias must be within -16 .. 16"},
      {"lod_bias 17", with([](SamplerDesc& d) { d.lod_bias = 17.0f; }), "lod_bias must be within -16 .. 16"},
      {"lod_bias -17", with([](SamplerDesc& d) { d.lod_bias = -17.0f; }), "lod_bias must be within -16 .. 16"},
      {"max_anisotropy 0.5", with([](SamplerDesc& d) { d.max_anisotropy = 0.5f; }),
       "max_anisotropy must be within 1 .. 16"},
      {"max_anisotropy 17", with([](SamplerDesc& d) { d.max_anisotropy = 17.0f; }),
       "max_anisotropy must be within 1 .. 16"},
      {"NaN max_anisotropy", with([&](SamplerDesc& d) { d.max_anisotropy = nan; }),
       "max_anisotropy must be within 1 .. 16"},
      {"max_lod < min_lod", with([](SamplerDesc& d) { d.min_lod = 3.0f;
        d.max_lod = 2.0f; }),
       "min_lod <= max_lod"},
      {"NaN min_lod", with([&](SamplerDesc& d) { d.min_lod = nan; }), "min_lod <= max_lod, not NaN"},
      {"NaN border colour", with([&](SamplerDesc& d) { d.border_color[2] = nan; }), "border colour must be finite"},
      {"infinite border colour", with([&](SamplerDesc& d) { d.border_color[0] = inf; }),
       "border colour must be finite"},
      {"unknown mag filter", with([](SamplerDesc& d) { d.mag_filter = Filter(2); }), "unknown filter"},
      {"unknown min filter", with([](SamplerDesc& d) { d.min_filter = Filter(0xFF); }), "unknown filter"},
      {"unknown mipmap mode", with([](SamplerDesc& d) { d.mipmap_mode = MipmapMode(3); }), "unknown filter"},
      {"unknown address u", with([](SamplerDesc& d) { d.address_u = AddressMode(5); }), "address mode"},
      {"unknown address v", with([](SamplerDesc& d) { d.address_v = AddressMode(200); }), "address mode"},
      {"unknown compare", with([](SamplerDesc& d) { d.compare = Compare(8); }), "compare"},
  };
  for (const Case& c : cases)
    EXPECT_TRUE(fails_with(dev().create_sampler(c.desc), ErrorCode::kInvalidArgument, c.names)) << c.what;
  // The ends of the ranges are accepted.
  EXPECT_TRUE(dev().create_sampler({.lod_bias = 16.0f, .max_anisotropy = 16.0f}));
  EXPECT_TRUE(dev().create_sampler({.lod_bias = -16.0f, .min_lod = 2.0f, .max_lod = 2.0f, .max_anisotropy = 1.0f}));
  expect_device_renders();
}

TEST_F(TextureTest, DrawRejectsBindingsItCannotSample) {
  constexpr uint32_t kSize = 8;
  const Texture target = texture({.width = kSize, .height = kSize});
  const Texture depth = texture({.width = kSize, .height = kSize, .format = Format::kD32_FLOAT});
  const Texture msaa = texture({.width = kSize, .height = kSize, .samples = 4});
  const Texture gone = texture({.width = 2, .height = 2});
  const Sampler gone_sampler = must(dev().create_sampler({}));
  ASSERT_TRUE(dev().destroy(gone));
  ASSERT_TRUE(dev().destroy(gone_sampler));

  const std::vector<TexVertex> full = quad(0, 0, kSize, kSize);
  const std::vector<TexVertex> middle = quad(2, 2, 6, 6, {0, 1, 0, 1});
  const Buffer full_vb = must(dev().create_buffer({std::as_bytes(std::span(full))}));
  const Buffer middle_vb = must(dev().create_buffer({std::as_bytes(std::span(middle))}));
  const app::BenchUniforms u{window_to_clip(kSize, kSize)};

  PassDesc pass;
  pass.color[0] = {.texture = target, .clear_color = {0, 0, 1, 1}};
  pass.depth = {.texture = depth};
  ASSERT_TRUE(dev().begin_pass(pass));
  struct Case {
    const char* what;
    uint32_t slot;
    Texture texture;
    Sampler sampler;
    ErrorCode code;
    const char* names;
  };
  const Case cases[] = {
      {"destroyed texture", 3, gone, nearest_, ErrorCode::kInvalidHandle, "draw: texture 3 is stale or unknown"},
      {"destroyed sampler", 5, white_, gone_sampler, ErrorCode::kInvalidHandle, "draw: sampler 5 is stale or unknown"},
      {"the pass's colour attachment", 0, target, nearest_, ErrorCode::kInvalidArgument,
       "draw: texture 0 is colour attachment 0 of the open pass"},
      {"the pass's depth attachment", 1, depth, nearest_, ErrorCode::kInvalidArgument,
       "draw: texture 1 is the depth attachment of the open pass"},
      {"a multisampled texture", 2, msaa, nearest_, ErrorCode::kInvalidArgument,
       "draw: texture 2 is multisampled; resolve it"},
  };
  for (const Case& c : cases) {
    DrawDesc d = draw_desc(full_vb, uint32_t(full.size()), u, white_, nearest_);
    d.textures[c.slot] = c.texture;
    d.samplers[c.slot] = c.sampler;
    EXPECT_TRUE(fails_with(dev().draw(textured_, d), c.code, c.names)) << c.what;
  }
  // The failed draws recorded nothing; a good one in the same pass renders.
  EXPECT_TRUE(dev().draw(textured_, draw_desc(middle_vb, uint32_t(middle.size()), u, white_, nearest_)));
  ASSERT_TRUE(dev().end_pass());
  const Bytes out = read_level(target, Format::kRGBA8_UNORM, kSize, kSize, 0);
  for (uint32_t y = 0; y < kSize; ++y)
    for (uint32_t x = 0; x < kSize; ++x) {
      const bool inside = x >= 2 && x < 6 && y >= 2 && y < 6;
      EXPECT_EQ(texel_at(out, kSize, x, y), (inside ? Rgba8{0, 255, 0, 255} : Rgba8{0, 0, 255, 255}))
          << "pixel " << x << "," << y;
    }
  EXPECT_TRUE(dev().destroy(full_vb));
  EXPECT_TRUE(dev().destroy(middle_vb));
  expect_device_renders();
}

TEST_F(TextureTest, GenerateMipmapsRejectsDepthAndOpenPasses) {
  for (Format f : {Format::kD32_FLOAT, Format::kD24_UNORM_S8_UINT, Format::kD16_UNORM, Format::kD32_FLOAT_S8_UINT}) {
    const Texture t = texture({.width = 4, .height = 4, .format = f, .mip_levels = 3});
    Rng rng(11);
    const Bytes level0 = random_texels(f, 16, rng), level1 = random_texels(f, 4, rng);
    ASSERT_TRUE(dev().write_texture(t, level0));
    ASSERT_TRUE(dev().write_texture(t, {.level = 1}, level1));
    EXPECT_TRUE(fails_with(dev().generate_mipmaps(t), ErrorCode::kUnsupported,
                           std::string("generate_mipmaps: ") + to_string(f) + " is not a colour format"));
    EXPECT_EQ(read_level(t, f, 2, 2, 1), level1) << to_string(f) << ": a failed generate_mipmaps wrote level 1";
  }
  const Texture color = texture({.width = 4, .height = 4, .mip_levels = 0});
  const Texture target = texture({.width = 4, .height = 4});
  PassDesc pass;
  pass.color[0] = {.texture = target};
  ASSERT_TRUE(dev().begin_pass(pass));
  EXPECT_TRUE(fails_with(dev().generate_mipmaps(color), ErrorCode::kInvalidState, "a pass is open"));
  ASSERT_TRUE(dev().end_pass());
  EXPECT_TRUE(dev().generate_mipmaps(color));
  expect_device_renders();
}

// ---- 2. Regions ------------------------------------------------------------------------

// A sub-rectangle written into level 2 of layer 1 of an array changes that
// rectangle and nothing else, for colour and for the depth formats whose
// stencil read_texture interleaves.
TEST_F(TextureTest, RegionWriteChangesOnlyItsRectangle) {
  // Levels 20x12, 10x6, 5x3; three layers.
  constexpr uint32_t kW = 20, kH = 12, kLevels = 3, kLayers = 3;
  const TextureRegion rect{.level = 2, .layer = 1, .x = 1, .y = 1, .width = 3, .height = 2};
  for (Format f : {Format::kRGBA8_UNORM, Format::kR8_UNORM, Format::kRGBA32_FLOAT, Format::kD24_UNORM_S8_UINT,
                   Format::kD32_FLOAT_S8_UINT}) {
    SCOPED_TRACE(to_string(f));
    const uint32_t bpp = bytes_per_pixel(f);
    const Texture t = texture({.width = kW, .height = kH, .format = f, .mip_levels = kLevels, .layers = kLayers});
    Rng rng(0x5EED + uint64_t(f));
    Bytes before[kLayers][kLevels];
    for (uint32_t layer = 0; layer < kLayers; ++layer)
      for (uint32_t level = 0; level < kLevels; ++level) {
        before[layer][level] =
            random_texels(f, size_t(mip_extent(kW, level)) * mip_extent(kH, level), rng);
        ASSERT_TRUE(dev().write_texture(t, {.level = level, .layer = layer}, before[layer][level]));
      }
    const Bytes patch = random_texels(f, size_t(rect.width) * rect.height, rng);
    ASSERT_TRUE(dev().write_texture(t, rect, patch));

    // The level, whole: the patch inside the rectangle, the old texels outside.
    const uint32_t lw = mip_extent(kW, 2), lh = mip_extent(kH, 2);
    Bytes expected = before[1][2];
    for (uint32_t y = 0; y < rect.height; ++y)
      std::memcpy(expected.data() + ((rect.y + y) * lw + rect.x) * bpp, patch.data() + y * rect.width * bpp,
                  rect.width * bpp);
    ASSERT_NE(expected, before[1][2]);
    EXPECT_EQ(read_level(t, f, lw, lh, 2, 1), expected);
    Bytes patch_back(patch.size());
    ASSERT_TRUE(dev().read_texture(t, rect, patch_back));
    EXPECT_EQ(patch_back, patch);
    // Every other level and layer as it was.
    for (uint32_t layer = 0; layer < kLayers; ++layer)
      for (uint32_t level = 0; level < kLevels; ++level)
        if (layer != 1 || level != 2) {
          EXPECT_EQ(read_level(t, f, mip_extent(kW, level), mip_extent(kH, level), level, layer),
                    before[layer][level])
              << "level " << level << " layer " << layer;
        }
    // The whole-texture read is level 0 of layer 0.
    Bytes whole(size_t(kW) * kH * bpp);
    ASSERT_TRUE(dev().read_texture(t, whole));
    EXPECT_EQ(whole, before[0][0]);
  }
}

// ---- 3. Mip generation -------------------------------------------------------------

TEST_F(TextureTest, GeneratedCrateChainEqualsCrateHpp) {
  const std::vector<glref::TextureLevel> chain = glref::make_crate_mip_chain();
  ASSERT_EQ(chain.size(), 9u);
  const Texture t = texture({.width = glref::kCrateSize, .height = glref::kCrateSize, .mip_levels = 0});
  ASSERT_TRUE(dev().write_texture(t, bytes_of(chain[0].rgba)));
  ASSERT_TRUE(dev().generate_mipmaps(t));
  for (uint32_t l = 0; l < chain.size(); ++l)
    EXPECT_EQ(read_level(t, Format::kRGBA8_UNORM, uint32_t(chain[l].width), uint32_t(chain[l].height), l),
              bytes_of(chain[l].rgba))
        << "level " << l;
}

// Odd sides take the exact footprint's three texels; every level is checked
// against a double-precision box of the level above as the device made it,
// within one 8-bit step.
TEST_F(TextureTest, OddSizesFilterTheExactFootprint) {
  struct Size {
    uint32_t width, height;
  };
  for (Size s : {Size{7, 5}, Size{37, 10}, Size{5, 17}}) {
    SCOPED_TRACE(std::to_string(s.width) + "x" + std::to_string(s.height));
    const uint32_t levels = full_mip_count(s.width, s.height);
    const Texture t = texture({.width = s.width, .height = s.height, .mip_levels = 0});
    Rng rng(1000 + s.width * 31 + s.height);
    ASSERT_TRUE(dev().write_texture(t, random_bytes(size_t(s.width) * s.height * 4, rng)));
    ASSERT_TRUE(dev().generate_mipmaps(t));
    Bytes above = read_level(t, Format::kRGBA8_UNORM, s.width, s.height, 0);
    for (uint32_t l = 1; l < levels; ++l) {
      const uint32_t aw = mip_extent(s.width, l - 1), ah = mip_extent(s.height, l - 1);
      const Bytes level = read_level(t, Format::kRGBA8_UNORM, mip_extent(s.width, l), mip_extent(s.height, l), l);
      EXPECT_LE(max_step_difference(level, box_downsample_unorm8(above, aw, ah)), 1) << "level " << l;
      above = level;
    }
  }
  // 7x5: level 1 is 3x2 and level 2 1x1, the last.
  EXPECT_EQ(full_mip_count(7, 5), 3u);
}

TEST_F(TextureTest, ChainSizesHalveRoundingDown) {
  // 37x10: 18x5, 9x2, 4x1, 2x1, 1x1.
  const uint32_t widths[] = {37, 18, 9, 4, 2, 1}, heights[] = {10, 5, 2, 1, 1, 1};
  ASSERT_EQ(full_mip_count(37, 10), 6u);
  EXPECT_TRUE(fails_with(dev().create_texture({.width = 37, .height = 10, .mip_levels = 7}),
                         ErrorCode::kInvalidArgument, "whose chain has 6"));
  const Texture t = texture({.width = 37, .height = 10, .mip_levels = 0});
  for (uint32_t l = 0; l < 6; ++l) {
    EXPECT_EQ(mip_extent(37, l), widths[l]);
    EXPECT_EQ(mip_extent(10, l), heights[l]);
    // A whole-level read takes exactly that many texels.
    Bytes exact(size_t(widths[l]) * heights[l] * 4), over(exact.size() + 4);
    EXPECT_TRUE(dev().read_texture(t, {.level = l}, exact)) << "level " << l;
    EXPECT_FALSE(dev().read_texture(t, {.level = l}, over)) << "level " << l;
  }
  Bytes past(4);
  EXPECT_TRUE(fails_with(dev().read_texture(t, {.level = 6}, past), ErrorCode::kInvalidArgument, "level 6"));
}

// sRGB texels are decoded, averaged and encoded again: 0 and 255 average to
// encode(0.5) = 188, not 128. Alpha is linear.
TEST_F(TextureTest, SrgbIsFilteredInLinear) {
  const Texture t = texture({.width = 2, .height = 2, .format = Format::kRGBA8_SRGB, .mip_levels = 0});
  const std::vector<uint8_t> texels = {0,  255, 0, 255,  // row 0: R 0 then 255
                                       255, 64, 0, 255,  //
                                       0,  128, 0, 255,  // row 1
                                       255, 192, 0, 51};
  ASSERT_TRUE(dev().write_texture(t, bytes_of(texels)));
  ASSERT_TRUE(dev().generate_mipmaps(t));
  const Bytes level1 = read_level(t, Format::kRGBA8_SRGB, 1, 1, 1);
  const Rgba8 got = texel_at(level1, 1, 0, 0);
  EXPECT_EQ(std::lround(255.0 * srgb_encode(0.5)), 188);
  EXPECT_EQ(got[0], 188);
  const double g = (srgb_decode(255 / 255.0) + srgb_decode(64 / 255.0) + srgb_decode(128 / 255.0) +
                    srgb_decode(192 / 255.0)) / 4;
  EXPECT_NEAR(got[1], 255.0 * srgb_encode(g), 1.0);
  EXPECT_EQ(got[2], 0);
  EXPECT_EQ(got[3], 204);  // (3 * 255 + 51) / 4, linear
}

// RGBA32F halves exactly where the average is representable: values k / 8
// average over 2 x 2 to k / 32, over 4 x 4 to k / 128 and so on.
TEST_F(TextureTest, FloatChainsAreExactAverages) {
  constexpr uint32_t kW = 8, kH = 4;
  const Texture t = texture({.width = kW, .height = kH, .format = Format::kRGBA32_FLOAT, .mip_levels = 0});
  Rng rng(42);
  std::vector<float> level0(size_t(kW) * kH * 4);
  for (float& v : level0) v = float(rng.range(-1000, 1000)) / 8.0f;
  ASSERT_TRUE(dev().write_texture(t, bytes_of(level0)));
  ASSERT_TRUE(dev().generate_mipmaps(t));
  std::vector<double> above(level0.begin(), level0.end());
  for (uint32_t l = 1; l < full_mip_count(kW, kH); ++l) {
    const uint32_t aw = mip_extent(kW, l - 1), ah = mip_extent(kH, l - 1);
    const uint32_t w = mip_extent(kW, l), h = mip_extent(kH, l);
    const Bytes got = read_level(t, Format::kRGBA32_FLOAT, w, h, l);
    std::vector<double> expected(size_t(w) * h * 4);
    for (uint32_t y = 0; y < h; ++y)
      for (uint32_t x = 0; x < w; ++x)
        for (uint32_t c = 0; c < 4; ++c) {
          double sum = 0;
          for (const Tap& ty : box_taps(ah, y))
            for (const Tap& tx : box_taps(aw, x)) sum += ty.weight * tx.weight * above[(ty.index * aw + tx.index) * 4 + c];
          expected[(y * w + x) * 4 + c] = sum;
          float v;
          std::memcpy(&v, got.data() + ((y * w + x) * 4 + c) * 4, 4);
          EXPECT_EQ(double(v), sum) << "level " << l << " texel " << x << "," << y << " channel " << c;
        }
    above = expected;
  }
}

// Each face of a cube is its own chain: no texel of one face reaches
// another's levels.
TEST_F(TextureTest, CubeFacesEachGenerateTheirOwnChain) {
  constexpr uint32_t kSize = 8;
  const Texture t =
      texture({.width = kSize, .height = kSize, .type = TextureType::kCube, .mip_levels = 0, .layers = 6});
  Rng rng(6);
  for (uint32_t face = 0; face < 6; ++face)
    ASSERT_TRUE(dev().write_texture(t, {.layer = face}, random_bytes(kSize * kSize * 4, rng)));
  ASSERT_TRUE(dev().generate_mipmaps(t));
  std::vector<Bytes> last_levels;
  for (uint32_t face = 0; face < 6; ++face) {
    Bytes above = read_level(t, Format::kRGBA8_UNORM, kSize, kSize, 0, face);
    for (uint32_t l = 1; l < full_mip_count(kSize, kSize); ++l) {
      const uint32_t s = mip_extent(kSize, l);
      const Bytes level = read_level(t, Format::kRGBA8_UNORM, s, s, l, face);
      // Power-of-two sides: the 2 x 2 box, (a + b + c + d + 2) / 4 exactly.
      Bytes expected(level.size());
      for (uint32_t y = 0; y < s; ++y)
        for (uint32_t x = 0; x < s; ++x)
          for (uint32_t c = 0; c < 4; ++c) {
            auto at = [&](uint32_t ax, uint32_t ay) { return uint32_t(above[(ay * 2 * s + ax) * 4 + c]); };
            expected[(y * s + x) * 4 + c] =
                std::byte((at(2 * x, 2 * y) + at(2 * x + 1, 2 * y) + at(2 * x, 2 * y + 1) + at(2 * x + 1, 2 * y + 1) + 2) / 4);
          }
      EXPECT_EQ(level, expected) << "face " << face << " level " << l;
      above = level;
    }
    last_levels.push_back(above);
  }
  // Random faces of 64 texels each average to distinct 1x1 levels.
  for (uint32_t a = 0; a < 6; ++a)
    for (uint32_t b = a + 1; b < 6; ++b)
      EXPECT_NE(last_levels[a], last_levels[b]) << "faces " << a << " and " << b << " end in the same texel";
}

// ---- 4. Render to texture, then sample ----------------------------------------------

TEST_F(TextureTest, RenderedLevelIsSampledInALaterPass) {
  constexpr uint32_t kSize = 64;
  const Texture rt = texture({.width = kSize, .height = kSize, .mip_levels = 0});
  // A quad whose vertex colours differ, so its pixels do.
  std::vector<TexVertex> q = quad(8, 12, 56, 40);
  const Color corner[4] = {{0, 1, 0, 1}, {0, 0, 1, 1}, {1, 1, 0, 1}, {0.5f, 0.25f, 1, 0.5f}};
  const int which[6] = {0, 1, 2, 0, 2, 3};
  for (int i = 0; i < 6; ++i) {
    const Color& c = corner[which[i]];
    q[i].r = c[0], q[i].g = c[1], q[i].b = c[2], q[i].a = c[3];
  }
  PassDesc first;
  first.color[0] = {.texture = rt, .clear_color = {1, 0, 0, 1}};
  ASSERT_TRUE(render(first, kSize, kSize, {{q, white_, nearest_}}));
  const Bytes written = read_level(rt, Format::kRGBA8_UNORM, kSize, kSize, 0);
  EXPECT_EQ(texel_at(written, kSize, 0, 0), (Rgba8{255, 0, 0, 255}));
  EXPECT_EQ(texel_at(written, kSize, 63, 63), (Rgba8{255, 0, 0, 255}));
  EXPECT_NE(texel_at(written, kSize, 32, 26), (Rgba8{255, 0, 0, 255}));
  EXPECT_NE(texel_at(written, kSize, 10, 14), texel_at(written, kSize, 54, 38));

  // The chain follows what was rendered.
  ASSERT_TRUE(dev().generate_mipmaps(rt));
  EXPECT_LE(max_step_difference(read_level(rt, Format::kRGBA8_UNORM, 32, 32, 1),
                                box_downsample_unorm8(written, kSize, kSize)),
            0);

  // One texel a pixel, nearest: level 0 exactly.
  const Bytes sampled = render_rgba8(kSize, kSize, {0, 0, 0, 0}, {{quad(0, 0, kSize, kSize), rt, nearest_}});
  EXPECT_EQ(sampled, written);
}

TEST_F(TextureTest, RendersIntoALevelAndLayerOfAnArray) {
  // Levels 32x16 and 16x8; three layers, each marked so stray writes show.
  const Texture arr = texture({.width = 32, .height = 16, .mip_levels = 2, .layers = 3});
  Bytes marks[3][2];
  for (uint32_t layer = 0; layer < 3; ++layer)
    for (uint32_t level = 0; level < 2; ++level) {
      marks[layer][level] = Bytes(size_t(mip_extent(32, level)) * mip_extent(16, level) * 4,
                                  std::byte(16 * layer + level + 1));
      ASSERT_TRUE(dev().write_texture(arr, {.level = level, .layer = layer}, marks[layer][level]));
    }
  PassDesc pass;
  pass.color[0] = {.texture = arr, .level = 1, .layer = 2, .clear_color = {0, 0, 1, 1}};
  ASSERT_TRUE(render(pass, 16, 8, {{quad(4, 2, 12, 6, {0, 1, 0, 1}), white_, nearest_}}));
  const Bytes got = read_level(arr, Format::kRGBA8_UNORM, 16, 8, 1, 2);
  for (uint32_t y = 0; y < 8; ++y)
    for (uint32_t x = 0; x < 16; ++x) {
      const bool inside = x >= 4 && x < 12 && y >= 2 && y < 6;
      EXPECT_EQ(texel_at(got, 16, x, y), (inside ? Rgba8{0, 255, 0, 255} : Rgba8{0, 0, 255, 255}))
          << "pixel " << x << "," << y;
    }
  // A region read of part of it agrees.
  Bytes part(4 * 2 * 4);
  ASSERT_TRUE(dev().read_texture(arr, {.level = 1, .layer = 2, .x = 10, .y = 1, .width = 4, .height = 2}, part));
  EXPECT_EQ(texel_at(part, 4, 1, 1), (Rgba8{0, 255, 0, 255}));  // pixel 11,2
  EXPECT_EQ(texel_at(part, 4, 2, 1), (Rgba8{0, 0, 255, 255}));  // pixel 12,2
  EXPECT_EQ(texel_at(part, 4, 1, 0), (Rgba8{0, 0, 255, 255}));  // pixel 11,1
  for (uint32_t layer = 0; layer < 3; ++layer)
    for (uint32_t level = 0; level < 2; ++level)
      if (layer != 2 || level != 1) {
        EXPECT_EQ(read_level(arr, Format::kRGBA8_UNORM, mip_extent(32, level), mip_extent(16, level), level, layer),
                  marks[layer][level])
            << "level " << level << " layer " << layer;
      }
}

// ---- 5. Sampling through a real draw -----------------------------------------------

// uv covering [0, 1] over a target the texture's size puts every pixel
// centre on its texel's centre: nearest and linear both return the texel.
TEST_F(TextureTest, TexelCentresSampleTheirTexels) {
  constexpr uint32_t kSize = 4;
  std::vector<uint8_t> texels;
  for (uint32_t i = 0; i < kSize * kSize; ++i)
    texels.insert(texels.end(), {uint8_t(16 * i), uint8_t(255 - 16 * i), uint8_t(7 + 5 * i), uint8_t(255 - i)});
  const Texture t = texture({.width = kSize, .height = kSize});
  ASSERT_TRUE(dev().write_texture(t, bytes_of(texels)));
  for (Filter f : {Filter::kNearest, Filter::kLinear}) {
    SCOPED_TRACE(f == Filter::kNearest ? "nearest" : "linear");
    const Sampler s = must(dev().create_sampler({.mag_filter = f,
                                                 .min_filter = f,
                                                 .mipmap_mode = MipmapMode::kNone,
                                                 .address_u = AddressMode::kClampToEdge,
                                                 .address_v = AddressMode::kClampToEdge}));
    EXPECT_EQ(render_rgba8(kSize, kSize, {0, 0, 0, 0}, {{quad(0, 0, kSize, kSize), t, s}}), bytes_of(texels));
  }
  // Magnified twice, nearest: each texel fills its 2 x 2 pixels.
  const Bytes big = render_rgba8(2 * kSize, 2 * kSize, {0, 0, 0, 0}, {{quad(0, 0, 2 * kSize, 2 * kSize), t, nearest_}});
  for (uint32_t y = 0; y < 2 * kSize; ++y)
    for (uint32_t x = 0; x < 2 * kSize; ++x)
      EXPECT_EQ(texel_at(big, 2 * kSize, x, y), texel_at(bytes_of(texels), kSize, x / 2, y / 2))
          << "pixel " << x << "," << y;
}

// shader_textures.hpp's sample() reads 8-bit RGBA at level 0 inline (SamplerBinding::
// direct), and trilinear too; a mip-linear sampler with a colour key over
// the same texture, magnified so that every lane is at level 0, takes the
// general kernel instead (no texel has red 0, nor can a mip level's, so
// the key (0, 0, 0) changes nothing). All must give the same bytes:
// rotated, with uv on both sides of zero (repeat's reduction), on clamp,
// and on a size that is not a power of two.
TEST_F(TextureTest, InlineSamplingEqualsTheKernel) {
  struct Case {
    uint32_t w, h;
    Format format;
    AddressMode address;
  };
  const Case cases[] = {{8, 8, Format::kRGBA8_UNORM, AddressMode::kRepeat},
                        {16, 4, Format::kBGRA8_UNORM, AddressMode::kRepeat},
                        {8, 8, Format::kRGBA8_UNORM, AddressMode::kMirroredRepeat},
                        {6, 5, Format::kRGBA8_UNORM, AddressMode::kRepeat},
                        {8, 8, Format::kBGRA8_UNORM, AddressMode::kClampToEdge}};
  constexpr uint32_t kTarget = 64;
  // A quad turned by about 23 degrees, uv from -1.37 to 1.61: about five
  // pixels a texel.
  auto turned = [](float c, float s) {
    std::vector<TexVertex> v;
    const float uv[4][2] = {{-1.37f, -1.21f}, {1.61f, -1.21f}, {1.61f, 1.45f}, {-1.37f, 1.45f}};
    const float corner[4][2] = {{-40, -40}, {40, -40}, {40, 40}, {-40, 40}};
    TexVertex q[4];
    for (int i = 0; i < 4; ++i)
      q[i] = {32 + c * corner[i][0] - s * corner[i][1], 32 + s * corner[i][0] + c * corner[i][1], 0, 1, 1, 1, 1,
              uv[i][0], uv[i][1]};
    v = {q[0], q[1], q[2], q[0], q[2], q[3]};
    return v;
  };
  const auto geometry = turned(0.9205f, 0.3907f);
  for (const Case& k : cases) {
    SCOPED_TRACE(std::to_string(k.w) + "x" + std::to_string(k.h) + " " + to_string(k.format) + " address " +
                 std::to_string(int(k.address)));
    std::vector<uint8_t> texels;
    for (uint32_t i = 0; i < k.w * k.h; ++i)
      texels.insert(texels.end(),
                    {uint8_t(128 | (37 * i)), uint8_t(255 - 11 * i), uint8_t(91 + 23 * i), uint8_t(200 + i)});
    const Texture t = texture({.width = k.w, .height = k.h, .format = k.format, .mip_levels = 0});
    ASSERT_TRUE(dev().write_texture(t, bytes_of(texels)));
    ASSERT_TRUE(dev().generate_mipmaps(t));
    for (Filter f : {Filter::kNearest, Filter::kLinear}) {
      SCOPED_TRACE(f == Filter::kNearest ? "nearest" : "linear");
      SamplerDesc desc{.mag_filter = f, .min_filter = f, .mipmap_mode = MipmapMode::kNone,
                       .address_u = k.address, .address_v = k.address};
      const Sampler inline_sampler = must(dev().create_sampler(desc));
      desc.mipmap_mode = MipmapMode::kLinear;
      const Sampler mip_sampler = must(dev().create_sampler(desc));  // inline trilinear when linear
      desc.color_key_enable = true;
      const Sampler kernel_sampler = must(dev().create_sampler(desc));
      dev().reset_stats();
      const Bytes a = render_rgba8(kTarget, kTarget, {0, 0, 0, 0}, {{geometry, t, inline_sampler}});
      const uint64_t inline_texels = dev().stats().texels_fetched;
      dev().reset_stats();
      const Bytes m = render_rgba8(kTarget, kTarget, {0, 0, 0, 0}, {{geometry, t, mip_sampler}});
      const uint64_t mip_texels = dev().stats().texels_fetched;
      dev().reset_stats();
      const Bytes b = render_rgba8(kTarget, kTarget, {0, 0, 0, 0}, {{geometry, t, kernel_sampler}});
      EXPECT_EQ(a, b);
      EXPECT_EQ(m, b);
      EXPECT_EQ(inline_texels, dev().stats().texels_fetched);
      EXPECT_EQ(mip_texels, dev().stats().texels_fetched);
      EXPECT_GT(inline_texels, 0u);
      EXPECT_TRUE(dev().destroy(inline_sampler));
      EXPECT_TRUE(dev().destroy(mip_sampler));
      EXPECT_TRUE(dev().destroy(kernel_sampler));
    }
    EXPECT_TRUE(dev().destroy(t));
  }
}

TEST_F(TextureTest, EmptySlotsSampleZero) {
  const Color clear{0.2f, 0.4f, 0.6f, 1.0f};
  const Bytes zero(4 * 4 * 4, std::byte{0});
  dev().reset_stats();
  EXPECT_EQ(render_rgba8(4, 4, clear, {{quad(0, 0, 4, 4), Texture{}, nearest_}}), zero) << "no texture";
  EXPECT_EQ(render_rgba8(4, 4, clear, {{quad(0, 0, 4, 4), white_, Sampler{}}}), zero) << "no sampler";
  EXPECT_EQ(dev().stats().texels_fetched, 0u);
  EXPECT_GT(dev().stats().fragments_shaded, 0u);
}

TEST_F(TextureTest, TexelsFetchedCountsTexturedDrawsOnly) {
  dev().reset_stats();
  (void)render_rgba8(8, 8, {0, 0, 0, 1}, {{quad(0, 0, 8, 8), white_, nearest_}});
  EXPECT_GE(dev().stats().texels_fetched, 64u) << "a textured draw of 64 pixels";

  // The untextured shader over the same pixels.
  struct Vertex {
    float x, y, z, r, g, b, a;
  };
  std::vector<Vertex> v;
  for (const TexVertex& t : quad(0, 0, 8, 8)) v.push_back({t.x, t.y, t.z, t.r, t.g, t.b, t.a});
  const Pipeline plain = must(dev().create_pipeline(app::VertexColor_program(), {}));
  const Buffer vb = must(dev().create_buffer({std::as_bytes(std::span(v))}));
  const Texture target = texture({.width = 8, .height = 8});
  PassDesc pass;
  pass.color[0] = {.texture = target};
  const app::BenchUniforms u{window_to_clip(8, 8)};
  DrawDesc d;
  d.vertex_buffers[0] = {vb, 0};
  d.count = uint32_t(v.size());
  d.uniforms = tessera::as_bytes(u);
  dev().reset_stats();
  ASSERT_TRUE(dev().begin_pass(pass));
  ASSERT_TRUE(dev().draw(plain, d));
  ASSERT_TRUE(dev().end_pass());
  EXPECT_EQ(dev().stats().fragments_shaded, 64u);
  EXPECT_EQ(dev().stats().texels_fetched, 0u);
}

// ---- 6. Determinism ---------------------------------------------------------------

// The landscape scenes' floor (bench_scenes.cpp) at 192 x 108 with the
// crate's generated chain, trilinear and 16x anisotropic: the same bytes
// with 1 and 2 threads on every SIMD target this CPU runs.
// ---- Colour keys --------------------------------------------------------------------------

TEST_F(TextureTest, ColourKeyedTexelsAreTransparentAndDropWithTheAlphaTest) {
  const Texture t = texture({.width = 4, .height = 1});
  const uint8_t texels[16] = {255, 0, 255, 255, 200, 10, 10, 255, 255, 0, 255, 255, 10, 10, 200, 255};
  ASSERT_TRUE(dev().write_texture(t, std::as_bytes(std::span(texels))));
  SamplerDesc desc{.mag_filter = Filter::kNearest, .min_filter = Filter::kNearest, .mipmap_mode = MipmapMode::kNone,
                   .color_key_enable = true, .color_key = {255, 0, 255}};
  const Sampler keyed = must(dev().create_sampler(desc));
  desc.mag_filter = desc.min_filter = Filter::kLinear;
  const Sampler keyed_linear = must(dev().create_sampler(desc));
  // Keyed texels read as transparent black.
  Bytes out = render_rgba8(4, 1, {0, 1, 0, 1}, {{quad(0, 0, 4, 1), t, keyed}});
  EXPECT_EQ(texel_at(out, 4, 0, 0), (Rgba8{0, 0, 0, 0}));
  EXPECT_EQ(texel_at(out, 4, 1, 0), (Rgba8{200, 10, 10, 255}));
  EXPECT_EQ(texel_at(out, 4, 2, 0), (Rgba8{0, 0, 0, 0}));
  // Halfway between a keyed texel and the red one, bilinear fades: half the
  // red, half the alpha.
  out = render_rgba8(4, 1, {0, 1, 0, 1}, {{quad(0, 0, 4, 1, {1, 1, 1, 1}, {0.125f, 0, 1.125f, 1}), t, keyed_linear}});
  const Rgba8 half = texel_at(out, 4, 0, 0);
  EXPECT_NEAR(half[0], 100, 1);
  EXPECT_NEAR(half[3], 128, 1);
  // With the alpha test the keyed texels are dropped: the clear stays.
  textured_ = must(dev().create_pipeline(
      app::TexturedColor_program(), {.alpha_test = {.enable = true, .compare = Compare::kGreater, .reference = 0.5f}}));
  out = render_rgba8(4, 1, {0, 1, 0, 1}, {{quad(0, 0, 4, 1), t, keyed}});
  EXPECT_EQ(texel_at(out, 4, 0, 0), (Rgba8{0, 255, 0, 255}));
  EXPECT_EQ(texel_at(out, 4, 1, 0), (Rgba8{200, 10, 10, 255}));
  EXPECT_EQ(texel_at(out, 4, 2, 0), (Rgba8{0, 255, 0, 255}));
  EXPECT_EQ(texel_at(out, 4, 3, 0), (Rgba8{10, 10, 200, 255}));
}

// ---- Image files into textures ----------------------------------------------------------

TEST_F(TextureTest, ImageFilesBecomeTextures) {
  // A 3 x 2 RGB PNG through the file, load_image and texture_from_image.
  Image rgb{.width = 3, .height = 2, .channels = 3, .pixels = {}};
  for (int i = 0; i < 18; ++i) rgb.pixels.push_back(uint8_t(i * 13 + 7));
  const std::string path = ::testing::TempDir() + "/texture_from_image.png";
  ASSERT_TRUE(save_png(rgb, path));
  auto loaded = load_image(path);
  ASSERT_TRUE(loaded) << loaded.error().message;
  auto tex = texture_from_image(dev(), *loaded);
  ASSERT_TRUE(tex) << tex.error().message;
  std::vector<std::byte> level0(3 * 2 * 4), level1(4);
  ASSERT_TRUE(dev().read_texture(*tex, TextureRegion{.level = 0}, level0));
  for (int i = 0; i < 6; ++i) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(uint8_t(level0[size_t(i * 4 + k)]), rgb.pixels[size_t(i * 3 + k)]);
    EXPECT_EQ(uint8_t(level0[size_t(i * 4 + 3)]), 255);
  }
  // 3 x 2 has a 1 x 1 level: the footprint mean of all six texels.
  ASSERT_TRUE(dev().read_texture(*tex, TextureRegion{.level = 1}, level1));
  for (int k = 0; k < 3; ++k) {
    double sum = 0;
    for (int i = 0; i < 6; ++i) sum += rgb.pixels[size_t(i * 3 + k)];
    EXPECT_NEAR(double(uint8_t(level1[size_t(k)])), sum / 6.0, 1.0);
  }
  // Grey: R8; grey as sRGB: RGBA8_SRGB with the grey in R, G and B.
  Image grey{.width = 2, .height = 2, .channels = 1, .pixels = {10, 20, 30, 40}};
  auto g = texture_from_image(dev(), grey, {.srgb = false, .mipmaps = false});
  ASSERT_TRUE(g);
  std::vector<std::byte> r8(4), srgb(16);
  ASSERT_TRUE(dev().read_texture(*g, r8));
  EXPECT_EQ(uint8_t(r8[3]), 40);
  auto gs = texture_from_image(dev(), grey, {.srgb = true, .mipmaps = false});
  ASSERT_TRUE(gs);
  ASSERT_TRUE(dev().read_texture(*gs, srgb));
  EXPECT_EQ(uint8_t(srgb[12]), 40);
  EXPECT_EQ(uint8_t(srgb[14]), 40);
  EXPECT_EQ(uint8_t(srgb[15]), 255);
}

TEST_F(TextureTest, ImagesThatCannotBeTexturesFail) {
  EXPECT_TRUE(fails_with(texture_from_image(dev(), Image{}), ErrorCode::kInvalidSize, "the image is empty"));
  Image two{.width = 2, .height = 2, .channels = 2, .pixels = std::vector<uint8_t>(8)};
  EXPECT_TRUE(fails_with(texture_from_image(dev(), two), ErrorCode::kInvalidArgument, "1, 3 or 4 channels"));
  Image short_image{.width = 4, .height = 4, .channels = 4, .pixels = std::vector<uint8_t>(63)};
  EXPECT_TRUE(fails_with(texture_from_image(dev(), short_image), ErrorCode::kInvalidSize, "holds 63 bytes, not 64"));
  Image huge{.width = 16385, .height = 1, .channels = 1, .pixels = std::vector<uint8_t>(16385)};
  EXPECT_TRUE(fails_with(texture_from_image(dev(), huge), ErrorCode::kInvalidSize, "16385x1"));
  expect_device_renders();
}

TEST(TextureDeterminism, LandscapeIsBitIdenticalAcrossThreadsAndTargets) {
  constexpr uint32_t kW = 192, kH = 108;
  const std::vector<glref::TextureLevel> chain = glref::make_crate_mip_chain();
  std::vector<TexVertex> floor_quad;
  const float corners[4][2] = {{-1000, 10}, {1000, 10}, {1000, -2000}, {-1000, -2000}};
  for (int i : {0, 1, 2, 0, 2, 3})
    floor_quad.push_back({corners[i][0], 0, corners[i][1], 1, 1, 1, 1, corners[i][0] / 2, corners[i][1] / 2});
  const app::BenchUniforms u{app::landscape_mvp()};
  const SamplerDesc samplers[] = {
      {.mag_filter = Filter::kLinear, .min_filter = Filter::kLinear, .mipmap_mode = MipmapMode::kLinear},
      {.mag_filter = Filter::kLinear,
       .min_filter = Filter::kLinear,
       .mipmap_mode = MipmapMode::kLinear,
       .max_anisotropy = 16.0f},
      // Without mipmaps: sample()'s inline path (SamplerBinding::direct).
      {.mag_filter = Filter::kNearest, .min_filter = Filter::kNearest, .mipmap_mode = MipmapMode::kNone},
      {.mag_filter = Filter::kLinear, .min_filter = Filter::kLinear, .mipmap_mode = MipmapMode::kNone},
      // Trilinear again with a colour key that no level's texel has, which
      // sends it through the kernel: its image must be the inline one's.
      {.mag_filter = Filter::kLinear,
       .min_filter = Filter::kLinear,
       .mipmap_mode = MipmapMode::kLinear,
       .color_key_enable = true,
       .color_key = {1, 2, 3}},
  };
  for (const glref::TextureLevel& level : chain)
    for (size_t i = 0; i < level.rgba.size(); i += 4)
      ASSERT_FALSE(level.rgba[i] == 1 && level.rgba[i + 1] == 2 && level.rgba[i + 2] == 3)
          << "the crate holds the key colour; pick another";

  // Every sampler's image from one device configuration; empty on an error.
  auto render_on = [&](SimdTarget simd, uint32_t threads) -> std::vector<Bytes> {
    auto created = Device::create({.threads = threads, .simd = simd});
    if (!created) {
      ADD_FAILURE() << created.error().message;
      return {};
    }
    Device& dev = *created;
    const Texture crate = must(dev.create_texture({.width = glref::kCrateSize, .height = glref::kCrateSize, .mip_levels = 0}));
    const Texture color = must(dev.create_texture({.width = kW, .height = kH}));
    const Texture depth = must(dev.create_texture({.width = kW, .height = kH, .format = Format::kD32_FLOAT}));
    const Buffer vb = must(dev.create_buffer({std::as_bytes(std::span(floor_quad))}));
    const Pipeline pipe = must(dev.create_pipeline(
        app::TexturedColor_program(), {.depth = {.test = true, .write = true, .compare = Compare::kLess}}));
    if (!dev.write_texture(crate, bytes_of(chain[0].rgba)) || !dev.generate_mipmaps(crate)) {
      ADD_FAILURE() << "crate upload failed";
      return {};
    }
    std::vector<Bytes> images;
    for (const SamplerDesc& sd : samplers) {
      const Sampler s = must(dev.create_sampler(sd));
      PassDesc pass;
      pass.color[0] = {.texture = color, .clear_color = {0, 0, 0, 1}};
      pass.depth = {.texture = depth};
      Status st = dev.begin_pass(pass);
      if (st) st = dev.draw(pipe, draw_desc(vb, uint32_t(floor_quad.size()), u, crate, s));
      if (st) st = dev.end_pass();
      if (!st) {
        ADD_FAILURE() << st.error().message;
        return {};
      }
      Bytes out(size_t(kW) * kH * 4);
      EXPECT_TRUE(dev.read_texture(color, out));
      images.push_back(std::move(out));
    }
    return images;
  };

  const std::vector<SimdTarget> targets = device_targets();
  ASSERT_FALSE(targets.empty());
  const std::vector<Bytes> reference = render_on(targets[0], 1);
  ASSERT_EQ(reference.size(), std::size(samplers));
  // The floor fills the lower part of the frame with many distinct colours
  // (a blank or flat image would match itself trivially).
  // Nearest gives only the crate's own colours, a few dozen.
  for (size_t k = 0; k < reference.size(); ++k) {
    std::set<uint32_t> colors;
    for (size_t i = 0; i < reference[k].size(); i += 4) {
      uint32_t c;
      std::memcpy(&c, reference[k].data() + i, 4);
      colors.insert(c);
    }
    EXPECT_GT(colors.size(), k == 2 ? 20u : 100u) << k;
  }
  EXPECT_NE(reference[0], reference[1]) << "anisotropic filtering changed nothing";
  const auto inline_diff = std::mismatch(reference[0].begin(), reference[0].end(), reference[4].begin());
  EXPECT_TRUE(inline_diff.first == reference[0].end())
      << "inline trilinear differs from the kernel's at pixel " << (inline_diff.first - reference[0].begin()) / 4;
  for (SimdTarget simd : targets) {
    for (uint32_t threads : {1u, 2u}) {
      const std::vector<Bytes> images = render_on(simd, threads);
      ASSERT_EQ(images.size(), std::size(samplers));
      static constexpr const char* kNames[] = {"trilinear", "aniso16", "nearest", "bilinear", "trilinear keyed"};
      static_assert(std::size(kNames) == std::size(samplers));
      for (size_t k = 0; k < images.size(); ++k) {
        const auto diff = std::mismatch(images[k].begin(), images[k].end(), reference[k].begin());
        EXPECT_TRUE(diff.first == images[k].end())
            << to_string(simd) << ", " << threads << " threads, " << kNames[k]
            << ": first difference at pixel " << (diff.first - images[k].begin()) / 4;
      }
    }
  }
}

}  // namespace
}  // namespace tessera::test
