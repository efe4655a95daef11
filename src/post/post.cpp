// The host side of the full-frame passes (tessera/post.hpp): each pass's
// resources, the checks of its arguments, and the one draw of a full-screen
// triangle it records; and the tone curves' scalar reference, the same float
// operations in the same order as the shader (tone_map.cpp).
#include <cmath>
#include <string>
#include <utility>

#include "post/tone_map.hpp"
#include "tessera/post.hpp"

namespace tessera::post {

namespace {

// One triangle whose clip-space corners (-1, -1), (3, -1), (-1, 3) put the
// whole viewport inside it: every pixel is covered once, with no diagonal
// seam for the pipeline's quads to shade twice.
constexpr float kFullScreenTriangle[6] = {-1.0f, -1.0f, 3.0f, -1.0f, -1.0f, 3.0f};

std::string size_text(const TextureDesc& d) { return std::to_string(d.width) + "x" + std::to_string(d.height); }

// The texture's description, or an error that names its role in the pass.
Result<TextureDesc> describe(const Device& device, Texture t, const char* who, const char* role) {
  Result<TextureDesc> d = device.texture_desc(t);
  if (!d) return make_error(ErrorCode::kInvalidHandle, std::string(who) + ": the " + role + " is not a live texture");
  return d;
}

float sanitize(float v, float hi) { return std::fmin(v > 0.0f ? v : 0.0f, hi); }
float saturate(float v) { return std::fmin(std::fmax(v, 0.0f), 1.0f); }

Vec3f mul_rows(const float (&m)[3][3], Vec3f v) {
  return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z, m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
          m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
}

}  // namespace

Vec3f tone_map_reference(Vec3f linear, const ToneMapDesc& desc) {
  Vec3f c = linear * desc.exposure;
  c = {sanitize(c.x, detail::kMaxInput), sanitize(c.y, detail::kMaxInput), sanitize(c.z, detail::kMaxInput)};
  switch (desc.curve) {
    case ToneMap::kAces: {
      const Vec3f v = mul_rows(detail::kAcesInput, c);
      auto fit = [](float x) {
        return (x * (x + detail::kAcesA0) - detail::kAcesA1) /
               (x * (detail::kAcesB0 * x + detail::kAcesB1) + detail::kAcesB2);
      };
      const Vec3f r = mul_rows(detail::kAcesOutput, {fit(v.x), fit(v.y), fit(v.z)});
      return {saturate(r.x), saturate(r.y), saturate(r.z)};
    }
    case ToneMap::kReinhard: return {c.x / (1.0f + c.x), c.y / (1.0f + c.y), c.z / (1.0f + c.z)};
    case ToneMap::kNone: break;
  }
  return {saturate(c.x), saturate(c.y), saturate(c.z)};
}

Vec4f tone_map_pixel_reference(Vec4f src, const ToneMapDesc& desc) {
  float a = sanitize(src.w, 1.0f);
  Vec3f c{src.x, src.y, src.z};
  if (desc.composite) c = a > 0.0f ? Vec3f{c.x / a, c.y / a, c.z / a} : Vec3f{0, 0, 0};
  c = tone_map_reference(c, desc);
  if (desc.composite) {
    const auto& bg = desc.background;
    const float out_a = bg[3] + a * (1.0f - bg[3]);
    const float k = bg[3] * (1.0f - a);
    const Vec3f over{c.x * a + bg[0] * k, c.y * a + bg[1] * k, c.z * a + bg[2] * k};
    c = out_a > 0.0f ? Vec3f{over.x / out_a, over.y / out_a, over.z / out_a} : Vec3f{0, 0, 0};
    a = out_a;
  }
  return {c.x, c.y, c.z, a};
}

Result<ToneMapper> ToneMapper::create(Device& device) {
  Result<Buffer> triangle = device.create_buffer({.data = std::as_bytes(std::span(kFullScreenTriangle))});
  if (!triangle) return triangle.error();
  PipelineDesc pd{};
  pd.bindings[0].stride = 2 * sizeof(float);
  pd.attributes[0] = {.binding = 0, .format = VertexFormat::kFloat32x2, .offset = 0};
  pd.attribute_count = 1;
  Result<Pipeline> pipeline = device.create_pipeline(detail::ToneMapShader_program(), pd);
  if (!pipeline) {
    (void)device.destroy(*triangle);
    return pipeline.error();
  }
  return ToneMapper(&device, *triangle, *pipeline);
}

ToneMapper::ToneMapper(ToneMapper&& other) noexcept
    : device_(std::exchange(other.device_, nullptr)), triangle_(other.triangle_), pipeline_(other.pipeline_) {}

ToneMapper& ToneMapper::operator=(ToneMapper&& other) noexcept {
  if (this != &other) {
    release();
    device_ = std::exchange(other.device_, nullptr);
    triangle_ = other.triangle_;
    pipeline_ = other.pipeline_;
  }
  return *this;
}

ToneMapper::~ToneMapper() { release(); }

void ToneMapper::release() {
  if (device_ == nullptr) return;
  // Fails only inside an open pass; the device then frees them itself.
  (void)device_->destroy(pipeline_);
  (void)device_->destroy(triangle_);
  device_ = nullptr;
}

Status ToneMapper::apply(Texture src, Texture dst, const ToneMapDesc& desc) {
  constexpr const char* kWhat = "ToneMapper::apply";
  auto fail = [&](ErrorCode code, const std::string& why) -> Status {
    return make_error(code, std::string(kWhat) + ": " + why);
  };
  if (device_ == nullptr) return fail(ErrorCode::kInvalidState, "the tone mapper was moved from");
  if (const std::string why = tessera::detail::tone_map_problem(desc); !why.empty())
    return fail(ErrorCode::kInvalidArgument, why);
  const Result<TextureDesc> src_desc = describe(*device_, src, kWhat, "source");
  if (!src_desc) return src_desc.error();
  const Result<TextureDesc> dst_desc = describe(*device_, dst, kWhat, "destination");
  if (!dst_desc) return dst_desc.error();
  const TextureDesc* s = &src_desc.value();
  const TextureDesc* d = &dst_desc.value();
  if (src == dst) return fail(ErrorCode::kInvalidArgument, "the source and the destination are the same texture");
  if (s->format != Format::kRGBA16_FLOAT && s->format != Format::kRGBA32_FLOAT)
    return fail(ErrorCode::kUnsupported, std::string("the source is ") + to_string(s->format) +
                                             "; it takes RGBA16_FLOAT or RGBA32_FLOAT");
  if (d->format != Format::kRGBA8_SRGB && d->format != Format::kRGBA8_UNORM && d->format != Format::kRGBA16_FLOAT &&
      d->format != Format::kRGBA32_FLOAT)
    return fail(ErrorCode::kUnsupported, std::string("the destination is ") + to_string(d->format) +
                                             "; it takes RGBA8_SRGB, RGBA8_UNORM, RGBA16_FLOAT or RGBA32_FLOAT");
  if (s->samples != 1) return fail(ErrorCode::kInvalidArgument, "the source is multisampled; resolve it first");
  if (d->samples != 1) return fail(ErrorCode::kInvalidArgument, "the destination is multisampled");
  if (s->type != TextureType::k2D || d->type != TextureType::k2D)
    return fail(ErrorCode::kUnsupported, "cube textures are not taken; both must be 2D");
  if (s->width != d->width || s->height != d->height)
    return fail(ErrorCode::kInvalidSize,
                "the source is " + size_text(*s) + " but the destination " + size_text(*d) + "; they must match");

  // The whole target is written, so the clear only spares the pass a load.
  PassDesc pass{};
  pass.color[0] = {.texture = dst, .clear = true, .clear_color = {0, 0, 0, 0}};
  if (Status st = device_->begin_pass(pass); !st) return fail(st.error().code, st.error().message);
  const detail::ToneMapUniforms u = tessera::detail::tone_map_uniforms(desc, d->format == Format::kRGBA8_UNORM);
  DrawDesc draw{};
  draw.vertex_buffers[0] = {.buffer = triangle_};
  draw.count = 3;
  draw.uniforms = as_bytes(u);
  draw.textures[0] = src;
  if (Status st = device_->draw(pipeline_, draw); !st) {
    (void)device_->end_pass();
    return fail(st.error().code, st.error().message);
  }
  if (Status st = device_->end_pass(); !st) return fail(st.error().code, st.error().message);
  return {};
}

}  // namespace tessera::post
