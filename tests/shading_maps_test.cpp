// The material maps through SceneRenderer: normal maps the right way round
// on NormalTangentTest (the bumps of real geometry as the reference), a
// light map against base colour times map times scale decoded in double,
// a bump map's tilt and an occlusion map's darkening against Lambert's law
// for the normal and texel values they give.
#include "shading_scene.hpp"

namespace tessera::scene::shading_fixture {
namespace {

// ---- Normal maps -------------------------------------------------------------------

// NormalTangentTest pairs real bumps (left of each pair) with flat quads
// normal-mapped to look the same (right), and generates its tangents. Lit
// in turn from the left, right, top and bottom (directional lights 37
// degrees off the view axis), a pixel brighter under the left light than
// the right faces left, and likewise up or down. Each bump is a blob of
// such pixels; on every one, real or mapped, the left-facing pixels must
// lie left of the right-facing ones and the up-facing above the
// down-facing: a flipped red or green channel (or a wrong tangent or
// bitangent) puts a mapped bump's light on the wrong side. Without its
// normal map the model shows only the real bumps: half the blobs.
struct BumpCount {
  size_t blobs = 0, right_way = 0;
};

// A directional light that an animation turns: at time k (0, 1, ...) it
// shines from towards[k] (STEP keys), so that one renderer shows each.
void add_turning_light(Model& m, const std::vector<V3>& towards, float intensity) {
  add_directional(m, towards[0], {1, 1, 1}, intensity);
  AnimationSampler keys{.components = 4, .interpolation = Interpolation::kStep};
  for (size_t k = 0; k < towards.size(); ++k) {
    const Quat q = rotation_to(unit(towards[k]));
    keys.input.push_back(float(k));
    keys.output.insert(keys.output.end(), {q.x, q.y, q.z, q.w});
  }
  m.animations.push_back({.name = "turning light", .samplers = {keys},
                          .channels = {{.sampler = 0, .node = uint32_t(m.nodes.size() - 1), .path = AnimPath::kRotation}},
                          .start = 0.0f, .end = float(towards.size() - 1)});
}

BumpCount count_bumps(const Model& base, bool with_normal_map) {
  Model m = base;
  if (!with_normal_map)
    for (Material& mat : m.materials) mat.normal = {};
  constexpr uint32_t kSize = 192;
  add_turning_light(m, {{-0.6, 0, 0.8}, {0.6, 0, 0.8}, {0, 0.6, 0.8}, {0, -0.6, 0.8}}, 3.0f);
  // Orthographic from far in front (the model spans x -1.11..1.11, y
  // -1.2..0.95): the shaders take the camera's position as the eye, so
  // from 20 units the view direction is nearly the same over the model
  // and the flat parts of glossy cells look alike under opposite lights.
  add_ortho_camera(m, {0, -0.125, 20}, Quat{}, 1.15f);
  RenderOptions options = lit_only(kSize, kSize, Shading::kPbr);
  options.shadows = false;
  const int32_t turn = int32_t(m.animations.size() - 1);
  const int32_t camera = int32_t(m.cameras.size() - 1);
  std::vector<FrameOptions> frames_at;
  for (int k = 0; k < 4; ++k) frames_at.push_back({.animation = turn, .time = float(k), .camera = camera});
  auto frames = render_frames(m, options, frames_at);
  if (!frames.ok()) {
    ADD_FAILURE() << frames.error().message;
    return {};
  }
  std::vector<double> lum[4];
  for (int k = 0; k < 4; ++k) {
    const Frame& f = (*frames)[size_t(k)];
    for (uint32_t y = 0; y < kSize; ++y)
      for (uint32_t x = 0; x < kSize; ++x) lum[k].push_back(luminance(f.at(x, y)));
  }
  // A pixel of a bump: its brightness changes by more than 15% between
  // the two lights of a pair.
  auto differs = [&](size_t i, int pair) {
    const double a = lum[2 * pair][i], b = lum[2 * pair + 1][i];
    return std::abs(a - b) > 0.15 * (a + b) * 0.5 && a + b > 1e-3;
  };
  std::vector<bool> seen(size_t(kSize) * kSize, false);
  BumpCount count;
  for (size_t start = 0; start < seen.size(); ++start) {
    if (seen[start] || !(differs(start, 0) || differs(start, 1))) continue;
    std::vector<size_t> stack{start}, members;
    seen[start] = true;
    while (!stack.empty()) {
      const size_t i = stack.back();
      stack.pop_back();
      members.push_back(i);
      const uint32_t x = uint32_t(i % kSize), y = uint32_t(i / kSize);
      const size_t next[4] = {x > 0 ? i - 1 : i, x + 1 < kSize ? i + 1 : i, y > 0 ? i - kSize : i,
                              y + 1 < kSize ? i + kSize : i};
      for (size_t j : next)
        if (!seen[j] && (differs(j, 0) || differs(j, 1))) {
          seen[j] = true;
          stack.push_back(j);
        }
    }
    double sum[4] = {}, n[4] = {};
    for (size_t i : members) {
      const double x = double(i % kSize), y = double(i / kSize);
      if (lum[0][i] > lum[1][i]) sum[0] += x, n[0] += 1;  // faces left
      if (lum[1][i] > lum[0][i]) sum[1] += x, n[1] += 1;  // faces right
      if (lum[2][i] > lum[3][i]) sum[2] += y, n[2] += 1;  // faces up
      if (lum[3][i] > lum[2][i]) sum[3] += y, n[3] += 1;  // faces down
    }
    // A bump has pixels facing each way; specks at the cells' edges and
    // the tilted label plate do not.
    if (members.size() < 100 || n[0] == 0 || n[1] == 0 || n[2] == 0 || n[3] == 0) continue;
    ++count.blobs;
    if (sum[0] / n[0] < sum[1] / n[1] && sum[2] / n[2] < sum[3] / n[3]) ++count.right_way;
  }
  return count;
}

TEST(ShadingNormalMaps, NormalTangentTestBumpsFaceTheRightWay) {
  const Model* model = loaded(kNormalTangentTest);
  ASSERT_NE(model, nullptr);
  const BumpCount mapped = count_bumps(*model, true);
  const BumpCount real = count_bumps(*model, false);
  // Two columns of five pairs show (the third, gold, is metal: black
  // without an environment but for highlights).
  EXPECT_EQ(real.blobs, size_t(10));
  EXPECT_EQ(real.right_way, real.blobs);
  EXPECT_EQ(mapped.blobs, 2 * real.blobs);
  EXPECT_EQ(mapped.right_way, mapped.blobs);
  // The check can fail: with the map's green channel inverted (a
  // DirectX-convention map), every mapped bump has its up and down swapped.
  Model flipped = *model;
  const TextureUse& normal = flipped.materials[0].normal;
  ASSERT_TRUE(normal.valid());
  Image& map = flipped.images[size_t(flipped.textures[size_t(normal.texture)].image)].image;
  for (size_t i = 1; i < map.pixels.size(); i += map.channels) map.pixels[i] = uint8_t(255 - map.pixels[i]);
  const BumpCount wrong = count_bumps(flipped, true);
  EXPECT_EQ(wrong.blobs, mapped.blobs);
  EXPECT_EQ(wrong.right_way, real.blobs);
}

// sRGB-encoded byte to linear, as the texture unit decodes it.
double srgb_to_linear(uint8_t b) {
  const double c = b / 255.0;
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// A brick wall's base texture: 128 x 64 texels, bricks 32 x 16 in rows
// offset by half a brick, 2 texels of mortar, each brick its own red.
Image brick_texture() {
  Image im{.width = 128, .height = 64, .channels = 4, .pixels = std::vector<uint8_t>(128 * 64 * 4)};
  for (uint32_t y = 0; y < im.height; ++y)
    for (uint32_t x = 0; x < im.width; ++x) {
      const uint32_t row = y / 16, sx = x + (row % 2) * 16;
      const bool mortar = y % 16 < 2 || sx % 32 < 2;
      const uint32_t hash = ((sx / 32) * 7919u + row * 104729u) * 2654435761u >> 24;
      uint8_t* p = im.row(y) + 4 * x;
      if (mortar) {
        p[0] = 168, p[1] = 162, p[2] = 150;
      } else {
        p[0] = uint8_t(140 + hash % 50), p[1] = uint8_t(58 + hash % 23), p[2] = uint8_t(44 + hash % 17);
      }
      p[3] = 255;
    }
  return im;
}

// A 16 x 8 light map: a dim base, a bright spot whose four central texels
// (10..11, 2..3) saturate to one warm white, and a dark corner (texels
// x <= 3, y >= 5) of one value.
Image light_map_texture() {
  Image im{.width = 16, .height = 8, .channels = 4, .pixels = std::vector<uint8_t>(16 * 8 * 4)};
  for (uint32_t y = 0; y < im.height; ++y)
    for (uint32_t x = 0; x < im.width; ++x) {
      const double dx = x + 0.5 - 11.0, dy = y + 0.5 - 3.0;
      const double spot = std::max(0.0, 1.0 - std::sqrt(dx * dx + dy * dy) / 5.0);
      double v = std::min(1.0, 0.25 + 0.9 * spot);
      if (x <= 3 && y >= 5) v = 0.04;
      uint8_t* p = im.row(y) + 4 * x;
      p[0] = uint8_t(std::lround(255 * v)), p[1] = uint8_t(std::lround(240 * v)), p[2] = uint8_t(std::lround(210 * v));
      p[3] = 255;
    }
  return im;
}

}  // namespace

// The light-mapped wall: a 4:3 quad filling an orthographic view (pixel
// (px, py) of 192 x 144 samples uv ((px + 0.5) / 192, (py + 0.5) / 144) on
// both sets), the bricks on TEXCOORD_0, the light map on TEXCOORD_1 at
// scale 2 (an overbright map, as Quake's were). An environment of zero
// radiance keeps the renderer from adding lights of its own (with neither
// lights nor an environment it adds a key and a fill light), so the light
// map is all the light: colour = base * light map * 2.
constexpr uint32_t kWallW = 192, kWallH = 144;
Model light_mapped_wall() {
  Model m = empty_model("light-mapped wall");
  add_mesh(m, front_quad(4.0f / 3.0f, 1.0f, 0));
  m.images.push_back({.name = "bricks", .image = brick_texture()});
  m.images.push_back({.name = "light map", .image = light_map_texture()});
  m.textures.push_back({.image = 0});
  m.textures.push_back({.image = 1});
  Material mat{.name = "wall", .metallic_factor = 0.0f, .roughness_factor = 0.8f};
  mat.base_color = TextureUse{.texture = 0, .texcoord = 0};
  mat.light_map = TextureUse{.texture = 1, .texcoord = 1, .scale = 2.0f};
  m.materials.push_back(mat);
  add_ortho_camera(m, kFrontEye, Quat{}, 1.0f);
  return m;
}

// Only wall_options (declared in shading_scene.hpp, so shared with the
// goldens) needs it.
static const Environment& dark_environment() {
  static const Result<Environment> env = prefilter([](Vec3f) { return Vec3f{0, 0, 0}; }, {.size = 8, .levels = 4});
  EXPECT_TRUE(env.ok());
  return env.value();
}

RenderOptions wall_options() {
  return {.width = kWallW, .height = kWallH, .shading = Shading::kPhong, .background = {0, 0, 0, 1},
          .environment = &dark_environment(), .sky = false};
}

namespace {

// The texel a bilinear sample of `im` (repeat) at uv returns when its four
// taps are one colour; false otherwise.
bool uniform_sample(const Image& im, double u, double v, std::array<uint8_t, 3>* rgb) {
  const int x0 = int(std::floor(u * im.width - 0.5)), y0 = int(std::floor(v * im.height - 0.5));
  bool first = true;
  for (int dy = 0; dy <= 1; ++dy)
    for (int dx = 0; dx <= 1; ++dx) {
      const uint32_t x = uint32_t((x0 + dx + int(im.width)) % int(im.width));
      const uint32_t y = uint32_t((y0 + dy + int(im.height)) % int(im.height));
      const uint8_t* p = im.row(y) + 4 * x;
      const std::array<uint8_t, 3> c{p[0], p[1], p[2]};
      if (first) *rgb = c, first = false;
      if (c != *rgb) return false;
    }
  return true;
}

TEST(ShadingLightMap, WallIsBaseTimesLightMapTimesScale) {
  const Model m = light_mapped_wall();
  auto frame = render(m, wall_options(), kCamera0);
  ASSERT_TRUE(frame.ok()) << frame.error().message;
  const Image& bricks = m.images[0].image;
  const Image& lmap = m.images[1].image;
  // Near the spot's centre (light-map texel corner (11, 3)) and in the dark
  // corner (texel corner (2, 6)): the first pixel nearby whose samples of
  // both maps are a single texel each.
  struct Probe {
    const char* what;
    uint32_t px, py;
  };
  for (const Probe& probe : {Probe{"spot", 131, 53}, Probe{"dark corner", 23, 107}}) {
    bool found = false;
    for (uint32_t py = probe.py - 6; py <= probe.py + 6 && !found; ++py)
      for (uint32_t px = probe.px - 6; px <= probe.px + 6 && !found; ++px) {
        const double u = (px + 0.5) / kWallW, v = (py + 0.5) / kWallH;
        std::array<uint8_t, 3> base, light;
        if (!uniform_sample(bricks, u, v, &base) || !uniform_sample(lmap, u, v, &light)) continue;
        found = true;
        const V3 got = frame->at(px, py);
        for (int c = 0; c < 3; ++c) {
          const double want = srgb_to_linear(base[size_t(c)]) * srgb_to_linear(light[size_t(c)]) * 2.0;
          const double g = c == 0 ? got.x : c == 1 ? got.y : got.z;
          EXPECT_NEAR(g, want, 2e-3 * want + 1e-5) << probe.what << ", pixel (" << px << ", " << py << ") channel " << c;
        }
      }
    EXPECT_TRUE(found) << probe.what;
  }
}

// ---- Bump and occlusion maps ----------------------------------------------------

// An 8-bit image of one channel value per texel, grey, as a texture with
// nearest filtering and clamped edges (exact texels in the tests below).
int32_t add_grey_texture(Model& m, uint32_t w, uint32_t h, const std::function<uint8_t(uint32_t, uint32_t)>& value) {
  Image im{w, h, 4, std::vector<uint8_t>(size_t(w) * h * 4)};
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) {
      uint8_t* px = &im.pixels[(size_t(y) * w + x) * 4];
      px[0] = px[1] = px[2] = value(x, y), px[3] = 255;
    }
  m.images.push_back({"grey " + std::to_string(m.images.size()), std::move(im)});
  const SamplerDesc nearest{.mag_filter = Filter::kNearest, .min_filter = Filter::kNearest,
                            .mipmap_mode = MipmapMode::kNone, .address_u = AddressMode::kClampToEdge,
                            .address_v = AddressMode::kClampToEdge};
  m.textures.push_back({.image = int32_t(m.images.size() - 1), .sampler = nearest, .sampler_given = true});
  return int32_t(m.textures.size() - 1);
}

// Bump mapping: a height map rising 16 steps a texel to the right (+X on
// the quad) tilts the normal to -X by the step times the bump scale:
// n' = normalize(-scale * 16 / 255, 0, 1). Lit from the right it is darker
// than the flat quad, from the left brighter, each as Lambert's law gives
// for n' (nearest texels: the steps are exact, but for the last column).
TEST(ShadingMaps, BumpMapTiltsTheNormalDownItsSlope) {
  constexpr uint32_t kSize = 64;
  const double scale = 8.0, tilt = scale * 16.0 / 255.0;
  const V3 bent = unit({-tilt, 0, 1});
  for (const bool from_right : {true, false}) {
    SCOPED_TRACE(from_right ? "light from the right" : "light from the left");
    const V3 l = unit({from_right ? 0.8 : -0.8, 0, 1});
    Model m = empty_model("bumped quad");
    Primitive quad = front_quad(1, 1, 0);
    quad.vertex_count = uint32_t(quad.positions.size());
    generate_tangents(quad, 0);
    ASSERT_EQ(quad.tangents.size(), 4u);
    add_mesh(m, std::move(quad));
    Material mat = lambert({1, 1, 1, 1});
    mat.bump.texture = add_grey_texture(m, 16, 16, [](uint32_t x, uint32_t) { return uint8_t(x * 16); });
    mat.bump.scale = float(scale);
    m.materials.push_back(mat);
    add_directional(m, l, {1, 1, 1}, float(kPi));
    add_ortho_camera(m, kFrontEye, Quat{}, 1.0f);
    const RenderOptions options = lit_only(kSize, kSize, Shading::kPhong);
    auto bumped = render(m, options, kCamera0);
    ASSERT_TRUE(bumped.ok()) << bumped.error().message;
    m.materials[0].bump = TextureUse{};
    auto flat = render(m, options, kCamera0);
    ASSERT_TRUE(flat.ok()) << flat.error().message;
    // Away from the last texel column (its right neighbour is itself).
    for (uint32_t y : {8u, 32u, 56u})
      for (uint32_t x : {4u, 20u, 40u}) {
        EXPECT_NEAR(flat->at(x, y).x, dot({0, 0, 1}, l) + kAmbient, 2e-3) << x << ", " << y;
        EXPECT_NEAR(bumped->at(x, y).x, std::max(dot(bent, l), 0.0) + kAmbient, 3e-3) << x << ", " << y;
      }
    if (from_right) EXPECT_LT(bumped->at(20, 32).x, flat->at(20, 32).x - 0.2);
    else EXPECT_GT(bumped->at(20, 32).x, flat->at(20, 32).x + 0.05);
  }
}

// The occlusion map darkens the environment's light by its texel value
// (strength 1): a white Lambert quad in a uniform environment of 1 reads
// the map's value, 1 where it is white.
TEST(ShadingMaps, OcclusionMapDarkensIndirectLight) {
  Model m = empty_model("occluded quad");
  add_mesh(m, front_quad(1, 1, 0));
  Material mat = lambert({1, 1, 1, 1});
  mat.occlusion.texture = add_grey_texture(m, 2, 1, [](uint32_t x, uint32_t) { return uint8_t(x == 0 ? 64 : 255); });
  m.materials.push_back(mat);
  add_ortho_camera(m, kFrontEye, Quat{}, 1.0f);
  auto env = prefilter([](Vec3f) { return Vec3f{1, 1, 1}; });
  ASSERT_TRUE(env.ok()) << env.error().message;
  RenderOptions options = lit_only(32, 32, Shading::kPhong);
  options.environment = &*env;
  options.sky = false;
  auto frame = render(m, options, kCamera0);
  ASSERT_TRUE(frame.ok()) << frame.error().message;
  EXPECT_NEAR(frame->at(8, 16).x, 64.0 / 255.0, 4e-3);   // left half: the dark texel
  EXPECT_NEAR(frame->at(24, 16).x, 1.0, 4e-3);           // right half: unoccluded
}

}  // namespace
}  // namespace tessera::scene::shading_fixture
