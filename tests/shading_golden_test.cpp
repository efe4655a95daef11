// Shaded goldens (tests/golden/shading): the sample models, the light-mapped
// wall, the shadow scene and the built-in scene, the same bytes on one and
// on three threads; and a scene shader's draw into a tile layout it has no
// kernel for failing with an error that names it.
#include "scene/scene_shader.hpp"
#include "shading_scene.hpp"

namespace tessera::scene::shading_fixture {
namespace {

// The scene shaders compile fragment kernels only for the tile layouts they
// draw into (ShaderFeatures::color_tiles, depth_tiles): the Sky shader
// draws into an RGBA16F target over D32F depth, and a draw into an RGBA8
// target is refused with an error naming it, not run through a null kernel.
TEST(ShadingKernels, ADrawIntoALayoutTheShaderLeftOutFails) {
  auto device = Device::create({.threads = 1});
  ASSERT_TRUE(device.ok());
  const float corners[6] = {-1, -1, 3, -1, -1, 3};
  auto tri = device->create_buffer({.data = std::as_bytes(std::span(corners))});
  ASSERT_TRUE(tri.ok());
  PipelineDesc d{};
  d.bindings[0] = VertexBinding{.stride = 8};
  d.attributes[0] = VertexAttribute{.binding = 0, .format = VertexFormat::kFloat32x2, .offset = 0};
  d.attribute_count = 1;
  auto pipe = device->create_pipeline(scene::detail::Sky_program(), d);
  ASSERT_TRUE(pipe.ok()) << pipe.error().message;
  const scene::detail::SkyUniforms u{};
  const DrawDesc draw{.vertex_buffers = {VertexBufferView{*tri, 0}}, .count = 3, .uniforms = as_bytes(u)};
  for (const bool supported : {false, true}) {
    const Format color_format = supported ? Format::kRGBA16_FLOAT : Format::kRGBA8_UNORM;
    auto color = device->create_texture({.width = 16, .height = 16, .format = color_format});
    auto depth = device->create_texture({.width = 16, .height = 16, .format = Format::kD32_FLOAT});
    ASSERT_TRUE(color.ok() && depth.ok());
    PassDesc pass{};
    pass.color[0] = ColorAttachment{.texture = *color};
    pass.depth = DepthAttachment{.texture = *depth};
    ASSERT_TRUE(device->begin_pass(pass).ok());
    const Status s = device->draw(*pipe, draw);
    if (supported) {
      EXPECT_TRUE(s.ok()) << s.error().message;
    } else {
      ASSERT_FALSE(s.ok());
      EXPECT_EQ(s.error().code, ErrorCode::kUnsupported);
      EXPECT_NE(s.error().message.find("Sky"), std::string::npos) << s.error().message;
      EXPECT_NE(s.error().message.find("no fragment kernel for 8-bit RGBA tiles"), std::string::npos)
          << s.error().message;
    }
    EXPECT_TRUE(device->end_pass().ok());
  }
}

// ---- Goldens, the same bytes on one and three threads -----------------------------

struct GoldenCase {
  const char* golden;  // tests/golden/shading/<golden>.png
  std::function<Result<Frame>(uint32_t threads)> render;
};
void PrintTo(const GoldenCase& c, std::ostream* os) { *os << c.golden; }

Result<Frame> render_file(const char* file, RenderOptions options, FrameOptions frame, uint32_t threads) {
  const Model* m = loaded(file);
  if (m == nullptr) return make_error(ErrorCode::kIo, std::string(file) + " did not load");
  return render(*m, options, frame, threads);
}

const GoldenCase kGoldens[] = {
    // Under the built-in sky, as shipped: the bumps on both sides of each
    // pair should look alike, each lit from the upper right (the sun). The
    // chart is seen square on, from the front.
    {"normal_tangent_test",
     [](uint32_t t) { return render_file(kNormalTangentTest, {.width = 192, .height = 192}, {.pitch = 0, .framing = Framing::kCorners}, t); }},
    {"light_mapped_wall", [](uint32_t t) { return render(light_mapped_wall(), wall_options(), kCamera0, t); }},
    // The shadow scene from above the front left, under the built-in sky
    // and the scene's own light (which replaces the sky's sun).
    {"shadows",
     [](uint32_t t) {
       return render(shadow_scene(), {.width = 192, .height = 144, .shading = Shading::kPbr},
                     {.animation = -1, .yaw = -35, .pitch = 40}, t);
     }},
    {"damaged_helmet",
     [](uint32_t t) { return render_file(kDamagedHelmet, {.width = 256, .height = 256}, {.yaw = 40, .pitch = 10}, t); }},
    {"builtin_scene",
     [](uint32_t t) -> Result<Frame> {
       static const Result<BuiltinScene> scene = builtin_scene();
       if (!scene.ok()) return scene.error();
       // As `tessera render` shows it: the sky behind the scene.
       RenderOptions options{.width = 256, .height = 144, .material_shading = scene.value().material_shading};
       options.environment_background = true;
       return render(scene.value().model, options, {.pitch = scene.value().pitch, .framing = scene.value().framing}, t);
     }},
};

class ShadingGolden : public testing::TestWithParam<GoldenCase> {};

TEST_P(ShadingGolden, MatchesTheGoldenOnOneAndThreeThreads) {
  const GoldenCase& c = GetParam();
  auto one = c.render(1);
  ASSERT_TRUE(one.ok()) << one.error().message;
  EXPECT_TRUE(test::matches_golden(one->image, std::string("shading/") + c.golden, kGoldenTol));
  auto three = c.render(3);
  ASSERT_TRUE(three.ok()) << three.error().message;
  EXPECT_TRUE(test::images_identical(one->image, three->image));
  EXPECT_EQ(one->linear, three->linear) << "the HDR frames differ";
}

INSTANTIATE_TEST_SUITE_P(Scenes, ShadingGolden, testing::ValuesIn(kGoldens),
                         [](const testing::TestParamInfo<GoldenCase>& p) { return std::string(p.param.golden); });

}  // namespace
}  // namespace tessera::scene::shading_fixture
