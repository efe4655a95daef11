// Device API: creation, resources, pass and draw recording with the
// validation that turns bad input into clear errors (device_impl.hpp).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <string>
#include <thread>

#include "core/simd_targets.hpp"
#include "device/device_impl.hpp"
#include "output/blend.hpp"
#include "tessera/math.hpp"

namespace tessera {

using detail::DeviceImpl;

namespace {

Error invalid(ErrorCode code, std::string message) { return Error{code, std::move(message)}; }

std::string size_text(uint32_t w, uint32_t h) { return std::to_string(w) + "x" + std::to_string(h); }

// The tile layout a colour format is held in (tile_buffer.hpp converts).
detail::ColorLayout color_layout_of(Format f) {
  if (f == Format::kR8_UNORM) return detail::ColorLayout::kR8;
  if (is_float_format(f)) return detail::ColorLayout::kRGBA32F;
  return detail::ColorLayout::kRGBA8;
}
const char* layout_text(detail::ColorLayout l) {
  return l == detail::ColorLayout::kR8 ? "R8" : l == detail::ColorLayout::kRGBA32F ? "float RGBA" : "8-bit RGBA";
}

// What blend_color must apply on each write to a target of format f.
detail::TargetEncoding encoding_of(Format f, bool dither) {
  switch (f) {
    case Format::kRGBA8_SRGB: return detail::TargetEncoding::kSRGB;
    case Format::kRGB565_UNORM: return dither ? detail::TargetEncoding::kRGB565Dither : detail::TargetEncoding::kRGB565;
    case Format::kRG8_UNORM: return detail::TargetEncoding::kRG8;
    case Format::kRGBA16_FLOAT: return detail::TargetEncoding::kRGBA16F;
    default: return detail::TargetEncoding::kNone;
  }
}

// A colour texel as a shader would read it (linear; channels the format
// lacks as 0 and alpha 1), and a colour stored as a draw without blending
// or dither stores it.
void texel_to_float(Format f, const uint8_t* p, float c[4]) {
  c[0] = c[1] = c[2] = 0.0f;
  c[3] = 1.0f;
  switch (f) {
    case Format::kR8_UNORM: c[0] = detail::unorm8_to_float(p[0]); break;
    case Format::kRGBA8_UNORM:
      for (int k = 0; k < 4; ++k) c[k] = detail::unorm8_to_float(p[k]);
      break;
    case Format::kBGRA8_UNORM:
      for (int k = 0; k < 4; ++k) c[k] = detail::unorm8_to_float(p[k == 3 ? 3 : 2 - k]);
      break;
    case Format::kRGBA8_SRGB:
      for (int k = 0; k < 3; ++k) c[k] = detail::srgb8_to_linear(p[k]);
      c[3] = detail::unorm8_to_float(p[3]);
      break;
    case Format::kRGB565_UNORM: {
      const uint32_t v = uint32_t(p[0]) | uint32_t(p[1]) << 8;
      c[0] = float(v >> 11) / 31.0f;
      c[1] = float((v >> 5) & 63) / 63.0f;
      c[2] = float(v & 31) / 31.0f;
      break;
    }
    case Format::kRG8_UNORM:
      c[0] = detail::unorm8_to_float(p[0]);
      c[1] = detail::unorm8_to_float(p[1]);
      break;
    case Format::kRGBA16_FLOAT:
      for (int k = 0; k < 4; ++k) c[k] = half_to_float(uint16_t(p[2 * k] | p[2 * k + 1] << 8));
      break;
    default: std::memcpy(c, p, 16); break;  // RGBA32F
  }
}
void float_to_texel(Format f, const float c[4], uint8_t* p) {
  switch (f) {
    case Format::kR8_UNORM: p[0] = detail::float_to_unorm8(c[0]); break;
    case Format::kRGBA8_UNORM:
      for (int k = 0; k < 4; ++k) p[k] = detail::float_to_unorm8(c[k]);
      break;
    case Format::kBGRA8_UNORM:
      for (int k = 0; k < 4; ++k) p[k == 3 ? 3 : 2 - k] = detail::float_to_unorm8(c[k]);
      break;
    case Format::kRGBA8_SRGB:
      for (int k = 0; k < 3; ++k) p[k] = detail::linear_to_srgb8(c[k]);
      p[3] = detail::float_to_unorm8(c[3]);
      break;
    case Format::kRGB565_UNORM: {
      const uint32_t v = uint32_t(detail::quantize_unorm_bits(c[0], 5, 0.5f) >> 3) << 11 |
                         uint32_t(detail::quantize_unorm_bits(c[1], 6, 0.5f) >> 2) << 5 |
                         uint32_t(detail::quantize_unorm_bits(c[2], 5, 0.5f) >> 3);
      p[0] = uint8_t(v), p[1] = uint8_t(v >> 8);
      break;
    }
    case Format::kRG8_UNORM:
      p[0] = detail::float_to_unorm8(c[0]);
      p[1] = detail::float_to_unorm8(c[1]);
      break;
    case Format::kRGBA16_FLOAT:
      for (int k = 0; k < 4; ++k) {
        const uint16_t h = float_to_half(c[k]);
        p[2 * k] = uint8_t(h), p[2 * k + 1] = uint8_t(h >> 8);
      }
      break;
    default: std::memcpy(p, c, 16); break;  // RGBA32F
  }
}

}  // namespace

namespace {
// Tags handles with the device that made them; only identity, never state
// that changes what a device computes.
uint32_t next_device_tag() {
  static std::atomic<uint32_t> counter{0};
  return counter.fetch_add(1, std::memory_order_relaxed) + 1;
}
}  // namespace

detail::DeviceImpl::DeviceImpl(const DeviceDesc& d, uint32_t threads, int64_t t)
    : desc(d),
      target(t),
      pool(threads),
      buffers(next_device_tag()),
      textures(buffers.tag()),
      pipelines(buffers.tag()),
      setup_group_(setup_group_for(t)),
      rasterize_tile_(rasterize_tile_for(t)),
      outcodes_(outcodes_for(t)),
      store_blocks32_(store_blocks32_for(t)) {
  tile_stores_.resize(threads);
  block_scratch_.resize(threads);
  sample_scratch_.resize(threads);
  worker_stats_.resize(threads);
}

Result<Device> Device::create(const DeviceDesc& desc) {
  uint32_t threads = desc.threads;
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  if (threads > 256) return invalid(ErrorCode::kInvalidArgument, "threads must be at most 256");
  if (desc.tile_size != 0 &&
      (desc.tile_size < 16 || desc.tile_size > 128 || desc.tile_size % 16 != 0))
    return invalid(ErrorCode::kInvalidArgument,
                   "tile size must be 0 (automatic) or a multiple of 16 from 16 to 128, not " +
                       std::to_string(desc.tile_size));
  if (desc.bin_memory < (64u << 10))
    return invalid(ErrorCode::kInvalidArgument, "bin memory must be at least 64 KiB");
  const auto runnable = detail::runnable_targets();
  int64_t target = 0;
  if (desc.simd == SimdTarget::kBest) {
    if (!runnable.empty()) target = runnable.front();
  } else {
    const int64_t want = detail::hwy_target_of(desc.simd);
    if (std::find(runnable.begin(), runnable.end(), want) != runnable.end()) target = want;
    if (target == 0)
      return invalid(ErrorCode::kUnsupported, std::string("SIMD target ") + to_string(desc.simd) +
                                                  " is not available on this CPU or in this build");
  }
  if (target == 0) return invalid(ErrorCode::kUnsupported, "no SIMD target of this build runs on this CPU");
  return Device(std::make_unique<DeviceImpl>(desc, threads, target));
}

Device::Device(std::unique_ptr<detail::DeviceImpl> impl) : impl_(std::move(impl)) {}
Device::Device(Device&&) noexcept = default;
Device& Device::operator=(Device&&) noexcept = default;
Device::~Device() = default;

uint32_t Device::thread_count() const { return impl_->pool.size(); }
SimdTarget Device::simd_target() const { return detail::simd_target_of(impl_->target); }
uint32_t Device::last_tile_size() const { return impl_->last_tile_size; }
FrameStats Device::stats() const { return impl_->totals; }
void Device::reset_stats() { impl_->totals = FrameStats{}; }

Result<Buffer> Device::create_buffer(const BufferDesc& desc) {
  if (desc.data.empty()) return invalid(ErrorCode::kInvalidSize, "a buffer needs at least one byte");
  detail::BufferResource b;
  b.data.assign(desc.data.begin(), desc.data.end());
  return impl_->buffers.add(std::move(b));
}

Status Device::update_buffer(Buffer buffer, size_t offset, std::span<const std::byte> data) {
  auto* b = impl_->buffers.get(buffer);
  if (b == nullptr) return invalid(ErrorCode::kInvalidHandle, "update_buffer: stale or unknown buffer");
  if (impl_->pass) return invalid(ErrorCode::kInvalidState, "update_buffer: not allowed inside a pass");
  if (offset > b->data.size() || b->data.size() - offset < data.size())
    return invalid(ErrorCode::kInvalidSize, "update_buffer: " + std::to_string(data.size()) +
                                                " bytes at offset " + std::to_string(offset) +
                                                " do not fit a buffer of " + std::to_string(b->data.size()));
  if (!data.empty()) std::memcpy(b->data.data() + offset, data.data(), data.size());
  return {};
}

Result<Texture> Device::create_texture(const TextureDesc& desc) {
  if (desc.width == 0 || desc.height == 0 || desc.width > kMaxRenderTargetSize ||
      desc.height > kMaxRenderTargetSize)
    return invalid(ErrorCode::kInvalidSize, "texture size " + size_text(desc.width, desc.height) +
                                                " is outside 1x1 .. 16384x16384");
  if (desc.format == Format::kUndefined)
    return invalid(ErrorCode::kInvalidArgument, "texture format is undefined");
  if (bytes_per_pixel(desc.format) == 0)
    return invalid(ErrorCode::kInvalidArgument, "texture format " + std::to_string(int(desc.format)) + " is unknown");
  if (!detail::valid_sample_count(desc.samples))
    return invalid(ErrorCode::kUnsupported, "texture sample count " + std::to_string(desc.samples) +
                                                " is not supported (1, 2, 4 or 8)");
  detail::TextureResource t;
  t.desc = desc;
  const size_t pixels = size_t(desc.width) * desc.height * desc.samples;
  try {
    t.plane.assign(pixels * detail::plane_bytes_per_pixel(desc.format), 0);
    if (has_stencil(desc.format)) t.stencil.assign(pixels, 0);
  } catch (const std::bad_alloc&) {
    return invalid(ErrorCode::kOutOfMemory, "not enough memory for a " + size_text(desc.width, desc.height) +
                                                " " + to_string(desc.format) + " texture");
  }
  return impl_->textures.add(std::move(t));
}

Result<Pipeline> Device::create_pipeline(const Program& program, const PipelineDesc& desc) {
  if (!program.valid()) return invalid(ErrorCode::kInvalidArgument, "create_pipeline: empty program");
  const auto& info = program.info();
  const auto* kernels = program.kernels_for(impl_->target);
  if (kernels == nullptr)
    return invalid(ErrorCode::kUnsupported, std::string("shader ") + info.name +
                                                " was not compiled for SIMD target " +
                                                to_string(simd_target()));
  PipelineDesc d = desc;
  if (d.attribute_count == 0) {
    // One attribute per shader field, packed in binding 0 as float vectors.
    uint32_t offset = 0;
    for (uint32_t i = 0; i < info.attribute_count; ++i) {
      const auto fmt = VertexFormat(uint8_t(VertexFormat::kFloat32x1) + info.attribute_components[i] - 1);
      d.attributes[i] = VertexAttribute{.binding = 0, .format = fmt, .offset = offset};
      offset += 4 * info.attribute_components[i];
    }
    d.attribute_count = info.attribute_count;
    if (d.bindings[0].stride == 0) d.bindings[0].stride = offset;
  }
  if (d.attribute_count != info.attribute_count)
    return invalid(ErrorCode::kInvalidArgument,
                   std::string("shader ") + info.name + " has " + std::to_string(info.attribute_count) +
                       " attributes but the pipeline describes " + std::to_string(d.attribute_count));
  for (uint32_t i = 0; i < d.attribute_count; ++i) {
    if (d.attributes[i].binding >= kMaxVertexBindings)
      return invalid(ErrorCode::kInvalidArgument, "attribute " + std::to_string(i) + " names binding " +
                                                      std::to_string(d.attributes[i].binding) +
                                                      " (at most 7)");
    if (uint8_t(d.attributes[i].format) > uint8_t(VertexFormat::kUnorm8x4))
      return invalid(ErrorCode::kInvalidArgument, "attribute " + std::to_string(i) + " has an unknown format");
  }
  if (4 + info.varying_count > detail::kMaxClipStride)
    return invalid(ErrorCode::kInvalidArgument, std::string("shader ") + info.name + " has " +
                                                    std::to_string(info.varying_count) +
                                                    " varying components; at most 32");
  if (d.clip_plane_count > kMaxUserClipPlanes)
    return invalid(ErrorCode::kInvalidArgument, "at most 8 user clip planes");
  if (!(d.point_size > 0.0f && d.point_size <= 1024.0f))
    return invalid(ErrorCode::kInvalidArgument, "point size must be in (0, 1024]");
  if (uint8_t(d.topology) > uint8_t(Topology::kTriangleFan) ||
      uint8_t(d.polygon_mode) > uint8_t(PolygonMode::kPoint) || uint8_t(d.cull) > uint8_t(Cull::kBack) ||
      uint8_t(d.depth.compare) > uint8_t(Compare::kAlways))
    return invalid(ErrorCode::kInvalidArgument, "pipeline state holds an unknown enum value");
  if (d.depth.bias.enable && !(std::isfinite(d.depth.bias.constant) && std::isfinite(d.depth.bias.slope) &&
                              std::isfinite(d.depth.bias.clamp)))
    return invalid(ErrorCode::kInvalidArgument, "depth bias factors must be finite");
  for (const StencilFace* f : {&d.stencil.front, &d.stencil.back}) {
    if (uint8_t(f->fail_op) >= kStencilOpCount || uint8_t(f->pass_op) >= kStencilOpCount ||
        uint8_t(f->depth_fail_op) >= kStencilOpCount || uint8_t(f->compare) > uint8_t(Compare::kAlways))
      return invalid(ErrorCode::kInvalidArgument, "stencil state holds an unknown op or compare");
  }
  if (uint8_t(d.fog.mode) > uint8_t(FogMode::kTable))
    return invalid(ErrorCode::kInvalidArgument, "fog mode holds an unknown value");
  if (d.fog.mode == FogMode::kLinear && !(std::isfinite(d.fog.start) && std::isfinite(d.fog.end) &&
                                          d.fog.start != d.fog.end))
    return invalid(ErrorCode::kInvalidArgument, "linear fog needs finite start and end that differ");
  if ((d.fog.mode == FogMode::kExp || d.fog.mode == FogMode::kExp2) && !std::isfinite(d.fog.density))
    return invalid(ErrorCode::kInvalidArgument, "fog density must be finite");
  if (d.fog.mode == FogMode::kTable)
    for (float f : d.fog.table)
      if (!std::isfinite(f)) return invalid(ErrorCode::kInvalidArgument, "fog table entries must be finite");
  if (uint8_t(d.alpha_test.compare) > uint8_t(Compare::kAlways))
    return invalid(ErrorCode::kInvalidArgument, "alpha test compare holds an unknown value");
  if (d.alpha_test.enable && std::isnan(d.alpha_test.reference))
    return invalid(ErrorCode::kInvalidArgument, "alpha test reference is NaN");
  if (uint8_t(d.logic_op) >= kLogicOpCount)
    return invalid(ErrorCode::kInvalidArgument, "pipeline logic op holds an unknown value");
  for (uint32_t t = 0; t < kMaxColorTargets; ++t) {
    const BlendState& b = d.blend[t];
    const std::string which = "blend state of colour target " + std::to_string(t);
    if (uint8_t(b.src_color) >= kBlendFactorCount || uint8_t(b.dst_color) >= kBlendFactorCount ||
        uint8_t(b.src_alpha) >= kBlendFactorCount || uint8_t(b.dst_alpha) >= kBlendFactorCount ||
        uint8_t(b.color_op) >= kBlendOpCount || uint8_t(b.alpha_op) >= kBlendOpCount)
      return invalid(ErrorCode::kInvalidArgument, which + " holds an unknown factor or op");
    if (b.write_mask > kWriteAll)
      return invalid(ErrorCode::kInvalidArgument, which + ": write mask has bits beyond R, G, B, A");
    if (detail::uses_dual_source(b) && (t != 0 || info.color_outputs < 2))
      return invalid(ErrorCode::kInvalidArgument,
                     which + " uses a SRC1 factor: dual-source blending needs colour target 0 and a shader with "
                             "two outputs (shader " + info.name + " has " + std::to_string(info.color_outputs) +
                             ")");
  }
  detail::PipelineResource p;
  p.program = program;
  p.kernels = kernels;
  p.desc = d;
  return impl_->pipelines.add(std::move(p));
}

Status Device::destroy(Buffer buffer) {
  if (impl_->pass) return invalid(ErrorCode::kInvalidState, "destroy: not allowed inside a pass");
  if (!impl_->buffers.remove(buffer)) return invalid(ErrorCode::kInvalidHandle, "destroy: stale or unknown buffer");
  return {};
}
Status Device::destroy(Texture texture) {
  if (impl_->pass) return invalid(ErrorCode::kInvalidState, "destroy: not allowed inside a pass");
  if (!impl_->textures.remove(texture)) return invalid(ErrorCode::kInvalidHandle, "destroy: stale or unknown texture");
  return {};
}
Status Device::destroy(Pipeline pipeline) {
  if (impl_->pass) return invalid(ErrorCode::kInvalidState, "destroy: not allowed inside a pass");
  if (!impl_->pipelines.remove(pipeline)) return invalid(ErrorCode::kInvalidHandle, "destroy: stale or unknown pipeline");
  return {};
}

Status Device::begin_pass(const PassDesc& desc) {
  if (impl_->pass) return invalid(ErrorCode::kInvalidState, "begin_pass: a pass is already open");
  if (desc.color_count > kMaxColorTargets)
    return invalid(ErrorCode::kInvalidArgument, "at most 8 colour attachments");
  detail::PassState pass;
  pass.desc = desc;
  uint32_t w = 0, h = 0;
  auto check_size = [&](const detail::TextureResource& t) {
    if (w == 0) {
      w = t.desc.width, h = t.desc.height;
      pass.samples = t.desc.samples;
      return true;
    }
    return t.desc.width == w && t.desc.height == h;
  };
  auto check_samples = [&](const detail::TextureResource& t, const std::string& what) -> Status {
    if (t.desc.samples == pass.samples) return {};
    return invalid(ErrorCode::kInvalidArgument, what + " has " + std::to_string(t.desc.samples) +
                                                    " samples per pixel, the pass's first attachment " +
                                                    std::to_string(pass.samples));
  };
  for (uint32_t i = 0; i < desc.color_count; ++i) {
    auto* t = impl_->textures.get(desc.color[i].texture);
    if (t == nullptr)
      return invalid(ErrorCode::kInvalidHandle, "colour attachment " + std::to_string(i) + " is not a live texture");
    if (!is_color_format(t->desc.format))
      return invalid(ErrorCode::kInvalidArgument, "colour attachment " + std::to_string(i) + " has format " +
                                                      to_string(t->desc.format));
    const auto layout = color_layout_of(t->desc.format);
    if (i > 0 && layout != pass.color_layout)
      return invalid(ErrorCode::kUnsupported,
                     "colour attachment " + std::to_string(i) + " is " + to_string(t->desc.format) + " (" +
                         layout_text(layout) + " tiles) but attachment 0 is " +
                         to_string(pass.color[0]->desc.format) + " (" + layout_text(pass.color_layout) +
                         " tiles); the colour attachments of a pass must share a tile layout: R8 alone, "
                         "RGBA8/BGRA8/RGBA8_SRGB/RGB565/RG8, or RGBA32_FLOAT/RGBA16_FLOAT");
    pass.color_layout = layout;
    if (!check_size(*t)) return invalid(ErrorCode::kInvalidSize, "attachments differ in size");
    if (Status s = check_samples(*t, "colour attachment " + std::to_string(i)); !s) return s;
    pass.color[i] = t;
  }
  if (desc.depth.texture.valid()) {
    auto* t = impl_->textures.get(desc.depth.texture);
    if (t == nullptr) return invalid(ErrorCode::kInvalidHandle, "depth attachment is not a live texture");
    if (!is_depth_format(t->desc.format))
      return invalid(ErrorCode::kInvalidArgument, std::string("depth attachment has format ") +
                                                      to_string(t->desc.format));
    if (!check_size(*t)) return invalid(ErrorCode::kInvalidSize, "attachments differ in size");
    if (Status s = check_samples(*t, "the depth attachment"); !s) return s;
    pass.depth = t;
    const bool float_depth = t->desc.format == Format::kD32_FLOAT || t->desc.format == Format::kD32_FLOAT_S8_UINT;
    pass.depth_layout = float_depth ? detail::DepthLayout::kD32F : detail::DepthLayout::kD24S8;
    if (!(desc.depth.clear_depth >= 0.0f && desc.depth.clear_depth <= 1.0f))
      return invalid(ErrorCode::kInvalidArgument, "clear depth must be in [0, 1]");
  }
  if (w == 0) return invalid(ErrorCode::kInvalidArgument, "a pass needs at least one attachment");
  pass.width = w, pass.height = h;

  Viewport vp = desc.viewport;
  if (vp.width == 0 && vp.height == 0) vp.width = float(w), vp.height = float(h);
  auto finite = [](float f) { return f == f && f - f == 0.0f; };
  if (!(vp.width > 0 && vp.height > 0 && finite(vp.x) && finite(vp.y) && finite(vp.width) &&
        finite(vp.height) && vp.width <= 32768 && vp.height <= 32768 && std::abs(vp.x) <= 32768 &&
        std::abs(vp.y) <= 32768))
    return invalid(ErrorCode::kInvalidArgument, "viewport must be finite, positive and within +-32768");
  if (!(vp.min_depth >= 0 && vp.min_depth <= 1 && vp.max_depth >= 0 && vp.max_depth <= 1))
    return invalid(ErrorCode::kInvalidArgument, "viewport depth range must be within [0, 1]");
  pass.viewport = detail::ViewportTransform{
      .scale_x = vp.width * 0.5f, .offset_x = vp.x + vp.width * 0.5f,
      .scale_y = -vp.height * 0.5f, .offset_y = vp.y + vp.height * 0.5f,
      .scale_z = (vp.max_depth - vp.min_depth) * 0.5f, .offset_z = (vp.max_depth + vp.min_depth) * 0.5f};
  pass.clip_base = detail::make_clip_planes(vp.x, vp.y, vp.width, vp.height, nullptr, 0);
  pass.depth_range[0] = vp.min_depth;
  pass.depth_range[1] = vp.max_depth;
  detail::PixelRect cr{0, 0, int32_t(w), int32_t(h)};
  if (desc.clear_rect.width != 0 || desc.clear_rect.height != 0) {
    const int64_t x0 = desc.clear_rect.x, y0 = desc.clear_rect.y;
    cr.x0 = int32_t(std::clamp<int64_t>(x0, 0, w));
    cr.y0 = int32_t(std::clamp<int64_t>(y0, 0, h));
    cr.x1 = int32_t(std::clamp<int64_t>(x0 + desc.clear_rect.width, cr.x0, w));
    cr.y1 = int32_t(std::clamp<int64_t>(y0 + desc.clear_rect.height, cr.y0, h));
  }
  pass.clear_rect = cr;
  detail::PixelRect sc{0, 0, int32_t(w), int32_t(h)};
  if (desc.scissor.width != 0 && desc.scissor.height != 0) {
    const int64_t x0 = desc.scissor.x, y0 = desc.scissor.y;
    sc.x0 = int32_t(std::clamp<int64_t>(x0, 0, w));
    sc.y0 = int32_t(std::clamp<int64_t>(y0, 0, h));
    sc.x1 = int32_t(std::clamp<int64_t>(x0 + desc.scissor.width, 0, w));
    sc.y1 = int32_t(std::clamp<int64_t>(y0 + desc.scissor.height, 0, h));
  }
  // Only pixels whose centres lie inside the viewport get fragments, as in
  // Vulkan and OpenGL: x and y are not clipped to it, only to the guard band.
  auto centre_bound = [](double edge) { return int64_t(std::ceil(edge - 0.5)); };
  sc.x0 = int32_t(std::clamp<int64_t>(centre_bound(vp.x), sc.x0, sc.x1));
  sc.y0 = int32_t(std::clamp<int64_t>(centre_bound(vp.y), sc.y0, sc.y1));
  sc.x1 = int32_t(std::clamp<int64_t>(centre_bound(double(vp.x) + vp.width), sc.x0, sc.x1));
  sc.y1 = int32_t(std::clamp<int64_t>(centre_bound(double(vp.y) + vp.height), sc.y0, sc.y1));
  pass.scissor = sc;
  impl_->pass = std::move(pass);
  return {};
}

Status Device::draw(Pipeline pipeline, const DrawDesc& desc) {
  if (!impl_->pass) return invalid(ErrorCode::kInvalidState, "draw: no pass is open");
  detail::PassState& pass = *impl_->pass;
  const auto* pipe = impl_->pipelines.get(pipeline);
  if (pipe == nullptr) return invalid(ErrorCode::kInvalidHandle, "draw: stale or unknown pipeline");
  const auto& info = pipe->program.info();
  if (desc.uniforms.size() != info.uniform_size)
    return invalid(ErrorCode::kInvalidArgument, std::string("draw: shader ") + info.name + " takes " +
                                                    std::to_string(info.uniform_size) +
                                                    " bytes of uniforms, got " +
                                                    std::to_string(desc.uniforms.size()));
  if (detail::uses_dual_source(pipe->desc.blend[0]) && pass.desc.color_count > 1)
    return invalid(ErrorCode::kInvalidArgument, "draw: the pipeline blends with SRC1 factors (dual-source), "
                                                "which allows one colour target; the pass has " +
                                                    std::to_string(pass.desc.color_count));
  if (pipe->desc.stencil.enable && (pass.depth == nullptr || !has_stencil(pass.depth->desc.format)))
    return invalid(ErrorCode::kInvalidArgument,
                   std::string("draw: the pipeline tests stencil but the pass has no stencil buffer (") +
                       (pass.depth == nullptr ? "no depth attachment" : to_string(pass.depth->desc.format)) +
                       "; use a D24_UNORM_S8_UINT or D32_FLOAT_S8_UINT depth attachment)");
  if (desc.count == 0 || desc.instance_count == 0) return {};

  detail::DrawRecord rec;
  rec.pipe = pipe;
  detail::BoundBuffer bound[kMaxVertexBindings];
  size_t offsets[kMaxVertexBindings] = {};
  for (uint32_t b = 0; b < kMaxVertexBindings; ++b) {
    if (!desc.vertex_buffers[b].buffer.valid()) continue;
    const auto* buf = impl_->buffers.get(desc.vertex_buffers[b].buffer);
    if (buf == nullptr)
      return invalid(ErrorCode::kInvalidHandle, "draw: vertex buffer " + std::to_string(b) + " is stale or unknown");
    bound[b] = detail::BoundBuffer{buf->data.data(), buf->data.size()};
    offsets[b] = desc.vertex_buffers[b].offset;
  }
  std::string err = detail::resolve_attributes(pipe->desc, info.attribute_count, bound, offsets, &rec.fetch);
  if (!err.empty()) return invalid(ErrorCode::kInvalidSize, "draw: " + err);
  if (uint64_t(desc.first_instance) + desc.instance_count > rec.fetch.instance_limit)
    return invalid(ErrorCode::kInvalidSize, "draw: instance attributes hold " +
                                                std::to_string(rec.fetch.instance_limit) +
                                                " instances, the draw needs " +
                                                std::to_string(uint64_t(desc.first_instance) + desc.instance_count));

  detail::IndexSource idx;
  idx.count = desc.count;
  idx.base_vertex = desc.base_vertex;
  if (desc.index_type != IndexType::kNone) {
    const auto* ib = impl_->buffers.get(desc.index_buffer);
    if (ib == nullptr) return invalid(ErrorCode::kInvalidHandle, "draw: index buffer is stale or unknown");
    const size_t isize = desc.index_type == IndexType::kUint16 ? 2 : 4;
    // Compared as room after the offset, so no sum can wrap.
    const uint64_t need = (uint64_t(desc.first) + desc.count) * isize;
    if (desc.index_offset > ib->data.size() || need > ib->data.size() - desc.index_offset)
      return invalid(ErrorCode::kInvalidSize, "draw: indices " + std::to_string(desc.first) + ".." +
                                                  std::to_string(uint64_t(desc.first) + desc.count) +
                                                  " reach past the end of the index buffer");
    idx.data = reinterpret_cast<const uint8_t*>(ib->data.data()) + desc.index_offset + size_t(desc.first) * isize;
    idx.type = desc.index_type;
  } else {
    idx.first_vertex = desc.first;
    if (uint64_t(desc.first) + desc.count > 0xFFFFFFFFull)
      return invalid(ErrorCode::kInvalidSize, "draw: vertex range past 2^32");
  }
  rec.indices = idx;
  rec.assembly = std::make_unique<detail::Assembly>(pipe->desc.topology, idx, pipe->desc.primitive_restart);
  rec.instance_count = desc.instance_count;
  rec.first_instance = desc.first_instance;

  // Uniforms are copied, 16-byte aligned, into the pass's arena.
  rec.uniform_offset = (pass.uniforms.size() + 15) & ~size_t(15);
  pass.uniforms.resize(rec.uniform_offset + std::max<size_t>(desc.uniforms.size(), 16));
  if (!desc.uniforms.empty())
    std::memcpy(pass.uniforms.data() + rec.uniform_offset, desc.uniforms.data(), desc.uniforms.size());

  // Kernel and fragment state for this pass's formats.
  const DepthState& ds = pipe->desc.depth;
  auto& fs = rec.fragment_state;
  fs.color_count = std::min(pass.desc.color_count, info.color_outputs);
  fs.depth_test = pass.depth != nullptr && ds.test;
  fs.depth_write = fs.depth_test && ds.write;
  const uint8_t c = uint8_t(ds.compare);  // Vulkan's order: the bits are less, equal, greater
  fs.depth_less = c & 1;
  fs.depth_equal = c & 2;
  fs.depth_greater = c & 4;
  for (uint32_t t = 0; t < kMaxColorTargets; ++t) fs.blend[t] = pipe->desc.blend[t];
  for (int i = 0; i < 4; ++i) fs.blend_constant[i] = pipe->desc.blend_constant[i];
  // Logic ops apply to UNORM targets only, as in Vulkan (blend_color
  // passes sRGB targets through). With them on, blending is off for every
  // target: float targets take the shader's colour unmodified.
  fs.logic_op_enable = pipe->desc.logic_op_enable && pass.color_layout != detail::ColorLayout::kRGBA32F;
  if (pipe->desc.logic_op_enable)
    for (BlendState& b : fs.blend) b.enable = false;
  bool encodes = false;
  for (uint32_t t = 0; t < pass.desc.color_count; ++t) {
    fs.encoding[t] = encoding_of(pass.color[t]->desc.format, pipe->desc.dither);
    encodes = encodes || (t < fs.color_count && fs.encoding[t] != detail::TargetEncoding::kNone);
  }
  fs.logic_op = pipe->desc.logic_op;
  for (uint32_t t = 0; t < kMaxColorTargets; ++t)
    fs.blend_fast[t] = detail::blend_fast_form(fs.blend[t], pass.color_layout == detail::ColorLayout::kRGBA8 &&
                                                                fs.encoding[t] == detail::TargetEncoding::kNone &&
                                                                !fs.logic_op_enable);
  fs.alpha_test = pipe->desc.alpha_test;
  rec.depth_bias = pass.depth != nullptr && ds.bias.enable &&
                   (ds.bias.constant != 0.0f || ds.bias.slope != 0.0f);
  rec.depth_unorm_bits = pass.depth == nullptr || pass.depth_layout == detail::DepthLayout::kD32F ? 0
                         : pass.depth->desc.format == Format::kD16_UNORM                  ? 16
                                                                                          : 24;
  fs.depth_unorm_max = rec.depth_unorm_bits == 16 ? 65535.0f : 16777215.0f;
  fs.chroma_key = pipe->desc.chroma_key;
  fs.stencil = pipe->desc.stencil;
  fs.fog = pipe->desc.fog;
  fs.sample_shading = pipe->desc.sample_shading;
  fs.alpha_to_coverage = pipe->desc.alpha_to_coverage;
  if (ds.clamp) {
    fs.depth_clamp = true;
    fs.z_min = std::min(pass.depth_range[0], pass.depth_range[1]);
    fs.z_max = std::max(pass.depth_range[0], pass.depth_range[1]);
  }
  // The kernel that reads the fixed-function state only for draws that use it.
  bool fixed_function = fs.depth_clamp || fs.logic_op_enable || fs.alpha_test.enable || fs.chroma_key.enable ||
                        fs.stencil.enable || fs.fog.mode != FogMode::kOff || encodes || fs.alpha_to_coverage ||
                        pass.samples > 1;
  for (const BlendState& b : fs.blend) fixed_function = fixed_function || b.enable || b.write_mask != kWriteAll;
  rec.fragment = (fixed_function ? pipe->kernels->fragment_ff
                                 : pipe->kernels->fragment)[size_t(pass.color_layout)][size_t(pass.depth_layout)];
  if (fs.depth_test) {
    if (ds.compare == Compare::kLess || ds.compare == Compare::kLessEqual) rec.hiz_test = detail::HizView::Test::kLess;
    if (ds.compare == Compare::kGreater || ds.compare == Compare::kGreaterEqual)
      rec.hiz_test = detail::HizView::Test::kGreater;
    // A shader that writes depth decides after shading: no early rejection.
    if (info.writes_depth) rec.hiz_test = detail::HizView::Test::kNone;
    // Nor may a block skip the stencil ops of fragments that fail.
    const StencilState& ss = pipe->desc.stencil;
    if (ss.enable && (ss.front.fail_op != StencilOp::kKeep || ss.front.depth_fail_op != StencilOp::kKeep ||
                      ss.back.fail_op != StencilOp::kKeep || ss.back.depth_fail_op != StencilOp::kKeep))
      rec.hiz_test = detail::HizView::Test::kNone;
    // Clamped depth is not the vertices' range: no hierarchical rejection.
    if (ds.clamp) rec.hiz_test = detail::HizView::Test::kNone;
    // Hierarchical bounds are kept for single-sample tiles only.
    if (pass.samples > 1) rec.hiz_test = detail::HizView::Test::kNone;
  }
  rec.setup.viewport = pass.viewport;
  rec.setup.scissor = pass.scissor;
  rec.setup.cull = pipe->desc.cull;
  rec.setup.front_face = pipe->desc.front_face;
  rec.setup.varying_count = info.varying_count;
  rec.setup.interp = info.interp;
  rec.setup.sample_lo = detail::sample_offset_min(pass.samples);
  rec.setup.sample_hi = detail::sample_offset_max(pass.samples);
  pass.draws.push_back(std::move(rec));
  return {};
}

Status Device::end_pass() {
  if (!impl_->pass) return invalid(ErrorCode::kInvalidState, "end_pass: no pass is open");
  Status s = impl_->execute_pass();
  impl_->pass.reset();
  return s;
}

Status Device::read_texture(Texture texture, std::span<std::byte> out) const {
  const auto* t = impl_->textures.get(texture);
  if (t == nullptr) return invalid(ErrorCode::kInvalidHandle, "read_texture: stale or unknown texture");
  const size_t pixels = size_t(t->desc.width) * t->desc.height * t->desc.samples;
  const size_t need = pixels * bytes_per_pixel(t->desc.format);
  if (out.size() != need)
    return invalid(ErrorCode::kInvalidSize, "read_texture: needs " + std::to_string(need) + " bytes, got " +
                                                std::to_string(out.size()));
  if (t->desc.format == Format::kD24_UNORM_S8_UINT) {
    // Depth and stencil live in separate planes; interleave them here.
    for (size_t i = 0; i < pixels; ++i) {
      uint32_t d;
      std::memcpy(&d, t->plane.data() + 4 * i, 4);
      uint32_t v = (d << 8) | t->stencil[i];
      std::memcpy(out.data() + 4 * i, &v, 4);
    }
  } else if (t->desc.format == Format::kD32_FLOAT_S8_UINT) {
    // Float depth, then the stencil in the low byte of a uint32 (OpenGL's
    // FLOAT_32_UNSIGNED_INT_24_8_REV): a whole number of bytes per pixel.
    for (size_t i = 0; i < pixels; ++i) {
      const uint32_t v = t->stencil[i];
      std::memcpy(out.data() + 8 * i, t->plane.data() + 4 * i, 4);
      std::memcpy(out.data() + 8 * i + 4, &v, 4);
    }
  } else {
    std::memcpy(out.data(), t->plane.data(), need);
  }
  return {};
}

Status Device::write_texture(Texture texture, std::span<const std::byte> data) {
  if (impl_->pass) return invalid(ErrorCode::kInvalidState, "write_texture: a pass is open");
  auto* t = impl_->textures.get(texture);
  if (t == nullptr) return invalid(ErrorCode::kInvalidHandle, "write_texture: stale or unknown texture");
  const size_t pixels = size_t(t->desc.width) * t->desc.height * t->desc.samples;
  const size_t need = pixels * bytes_per_pixel(t->desc.format);
  if (data.size() != need)
    return invalid(ErrorCode::kInvalidSize, "write_texture: needs " + std::to_string(need) + " bytes, got " +
                                                std::to_string(data.size()));
  if (t->desc.format == Format::kD24_UNORM_S8_UINT) {
    for (size_t i = 0; i < pixels; ++i) {
      uint32_t v;
      std::memcpy(&v, data.data() + 4 * i, 4);
      const uint32_t depth = v >> 8;
      std::memcpy(t->plane.data() + 4 * i, &depth, 4);
      t->stencil[i] = uint8_t(v & 0xFF);
    }
  } else if (t->desc.format == Format::kD32_FLOAT || t->desc.format == Format::kD32_FLOAT_S8_UINT) {
    // Depth tests read stored values as they are: keep them in [0, 1].
    const uint32_t stride = bytes_per_pixel(t->desc.format);
    for (size_t i = 0; i < pixels; ++i) {
      float v;
      std::memcpy(&v, data.data() + stride * i, 4);
      if (!(v >= 0.0f && v <= 1.0f))
        return invalid(ErrorCode::kInvalidArgument, std::string("write_texture: ") + to_string(t->desc.format) +
                                                        " depth " + std::to_string(v) + " at pixel " +
                                                        std::to_string(i) + " is outside [0, 1]");
    }
    if (t->desc.format == Format::kD32_FLOAT) {
      std::memcpy(t->plane.data(), data.data(), need);
    } else {
      for (size_t i = 0; i < pixels; ++i) {
        std::memcpy(t->plane.data() + 4 * i, data.data() + 8 * i, 4);
        t->stencil[i] = uint8_t(data[8 * i + 4]);  // the low byte of the little-endian uint32
      }
    }
  } else if (t->desc.format == Format::kRGB565_UNORM || t->desc.format == Format::kRG8_UNORM ||
             t->desc.format == Format::kRGBA16_FLOAT || t->desc.format == Format::kD16_UNORM) {
    std::memcpy(t->plane.data(), data.data(), need);  // every bit pattern is a value of the format
  } else {
    std::memcpy(t->plane.data(), data.data(), need);
  }
  return {};
}

Status Device::accumulate(AccumOp op, Texture accum, Texture color, float value) {
  if (impl_->pass) return invalid(ErrorCode::kInvalidState, "accumulate: a pass is open");
  if (uint8_t(op) > uint8_t(AccumOp::kReturn))
    return invalid(ErrorCode::kInvalidArgument, "accumulate: unknown operation");
  if (!std::isfinite(value)) return invalid(ErrorCode::kInvalidArgument, "accumulate: value must be finite");
  auto* a = impl_->textures.get(accum);
  auto* c = impl_->textures.get(color);
  if (a == nullptr || c == nullptr) return invalid(ErrorCode::kInvalidHandle, "accumulate: stale or unknown texture");
  if (a->desc.samples != 1 || c->desc.samples != 1)
    return invalid(ErrorCode::kInvalidArgument, "accumulate: multisampled textures must be resolved first");
  if (a->desc.format != Format::kRGBA32_FLOAT)
    return invalid(ErrorCode::kInvalidArgument, std::string("accumulate: the accumulation texture is ") +
                                                    to_string(a->desc.format) + "; it must be RGBA32_FLOAT");
  if (!is_color_format(c->desc.format))
    return invalid(ErrorCode::kInvalidArgument,
                   std::string("accumulate: ") + to_string(c->desc.format) + " is not a colour format");
  if (a->desc.width != c->desc.width || a->desc.height != c->desc.height)
    return invalid(ErrorCode::kInvalidSize, "accumulate: the textures differ in size (" +
                                                size_text(a->desc.width, a->desc.height) + " and " +
                                                size_text(c->desc.width, c->desc.height) + ")");
  const size_t pixels = size_t(a->desc.width) * a->desc.height;
  float* acc = reinterpret_cast<float*>(a->plane.data());
  uint8_t* bytes = c->plane.data();
  const Format f = c->desc.format;
  const uint32_t bpp = bytes_per_pixel(f);
  for (size_t i = 0; i < pixels; ++i) {
    float* A = acc + 4 * i;
    float C[4];
    texel_to_float(f, bytes + bpp * i, C);
    switch (op) {
      case AccumOp::kAccumulate:
        for (int k = 0; k < 4; ++k) A[k] += value * C[k];
        break;
      case AccumOp::kLoad:
        for (int k = 0; k < 4; ++k) A[k] = value * C[k];
        break;
      case AccumOp::kAdd:
        for (int k = 0; k < 4; ++k) A[k] += value;
        break;
      case AccumOp::kMultiply:
        for (int k = 0; k < 4; ++k) A[k] *= value;
        break;
      case AccumOp::kReturn: {
        float r[4];
        for (int k = 0; k < 4; ++k) r[k] = value * A[k];
        float_to_texel(f, r, bytes + bpp * i);
        break;
      }
    }
  }
  return {};
}

Status Device::resolve(Texture src, Texture dst) {
  if (impl_->pass) return invalid(ErrorCode::kInvalidState, "resolve: a pass is open");
  const auto* a = impl_->textures.get(src);
  auto* b = impl_->textures.get(dst);
  if (a == nullptr || b == nullptr) return invalid(ErrorCode::kInvalidHandle, "resolve: stale or unknown texture");
  if (a->desc.format != b->desc.format || a->desc.width != b->desc.width || a->desc.height != b->desc.height)
    return invalid(ErrorCode::kInvalidArgument, std::string("resolve: the textures differ (") +
                                                    to_string(a->desc.format) + " " +
                                                    size_text(a->desc.width, a->desc.height) + " and " +
                                                    to_string(b->desc.format) + " " +
                                                    size_text(b->desc.width, b->desc.height) + ")");
  if (b->desc.samples != 1)
    return invalid(ErrorCode::kInvalidArgument, "resolve: the destination must have one sample per pixel");
  const Format f = a->desc.format;
  if (!is_color_format(f))
    return invalid(ErrorCode::kUnsupported, std::string("resolve: ") + to_string(f) +
                                                " textures cannot be resolved (colour formats only)");
  const uint32_t n = a->desc.samples;
  const size_t pixels = size_t(a->desc.width) * a->desc.height;
  const size_t bytes = pixels * bytes_per_pixel(f);
  const uint8_t* in = a->plane.data();
  uint8_t* out = b->plane.data();
  auto u16 = [](const uint8_t* p) { return uint16_t(p[0] | p[1] << 8); };
  if (f == Format::kRGBA32_FLOAT || f == Format::kRGBA16_FLOAT) {
    // Floats: the sum in sample order times 1 / samples (RGBA16F: of the
    // halves widened, rounded back to the nearest half).
    const bool half = f == Format::kRGBA16_FLOAT;
    const float scale = 1.0f / float(n);
    for (size_t i = 0; i < pixels * 4; ++i) {
      float sum = 0.0f;
      for (uint32_t s = 0; s < n; ++s) {
        float v;
        if (half) {
          v = half_to_float(u16(in + (s * pixels * 4 + i) * 2));
        } else {
          std::memcpy(&v, in + (s * pixels * 4 + i) * 4, 4);
        }
        sum += v;
      }
      const float mean = sum * scale;
      if (half) {
        const uint16_t h = float_to_half(mean);
        out[2 * i] = uint8_t(h), out[2 * i + 1] = uint8_t(h >> 8);
      } else {
        std::memcpy(out + 4 * i, &mean, 4);
      }
    }
  } else if (f == Format::kRGBA8_SRGB) {
    // sRGB: colour averaged in linear (sum in sample order times 1 /
    // samples) and encoded again; alpha as UNORM.
    const float scale = 1.0f / float(n);
    for (size_t i = 0; i < bytes; ++i) {
      if (i % 4 == 3) {
        uint32_t sum = 0;
        for (uint32_t s = 0; s < n; ++s) sum += in[s * bytes + i];
        out[i] = uint8_t((sum + n / 2) / n);
        continue;
      }
      float sum = 0.0f;
      for (uint32_t s = 0; s < n; ++s) sum += detail::srgb8_to_linear(in[s * bytes + i]);
      out[i] = detail::linear_to_srgb8(sum * scale);
    }
  } else if (f == Format::kRGB565_UNORM) {
    // Each 5- or 6-bit field: the rounded mean of the samples' values.
    for (size_t i = 0; i < pixels; ++i) {
      uint32_t r = 0, g = 0, bl = 0;
      for (uint32_t s = 0; s < n; ++s) {
        const uint16_t v = u16(in + (s * pixels + i) * 2);
        r += v >> 11, g += (v >> 5) & 63, bl += v & 31;
      }
      const uint16_t v = uint16_t(((r + n / 2) / n) << 11 | ((g + n / 2) / n) << 5 | ((bl + n / 2) / n));
      out[2 * i] = uint8_t(v), out[2 * i + 1] = uint8_t(v >> 8);
    }
  } else {
    // UNORM bytes (R8, RG8, RGBA8, BGRA8): the mean of the stored values,
    // rounded half up.
    for (size_t i = 0; i < bytes; ++i) {
      uint32_t sum = 0;
      for (uint32_t s = 0; s < n; ++s) sum += in[s * bytes + i];
      out[i] = uint8_t((sum + n / 2) / n);
    }
  }
  return {};
}

Result<Image> Device::read_image(Texture texture) const {
  const auto* t = impl_->textures.get(texture);
  if (t == nullptr) return invalid(ErrorCode::kInvalidHandle, "read_image: stale or unknown texture");
  if (t->desc.samples != 1)
    return invalid(ErrorCode::kInvalidArgument, "read_image: the texture is multisampled; resolve it first");
  const Format f = t->desc.format;
  if (!is_color_format(f) || is_float_format(f))
    return invalid(ErrorCode::kInvalidArgument, std::string("read_image: texture has format ") + to_string(f) +
                                                    "; images are 8-bit colour (use read_texture, or "
                                                    "image16_from_texels for float formats)");
  Image img;
  img.width = t->desc.width;
  img.height = t->desc.height;
  img.channels = f == Format::kR8_UNORM ? 1 : 4;
  if (f == Format::kR8_UNORM || f == Format::kRGBA8_UNORM || f == Format::kRGBA8_SRGB) {
    img.pixels.assign(t->plane.begin(), t->plane.end());  // sRGB bytes are what a PNG holds
    return img;
  }
  // BGRA8 reordered; RGB565 and RG8 expanded to 8 bits (blue 0, alpha 255).
  const size_t pixels = size_t(img.width) * img.height;
  const uint32_t bpp = bytes_per_pixel(f);
  img.pixels.resize(pixels * 4);
  for (size_t i = 0; i < pixels; ++i) {
    const uint8_t* p = t->plane.data() + bpp * i;
    uint8_t* q = img.pixels.data() + 4 * i;
    if (f == Format::kBGRA8_UNORM) {
      q[0] = p[2], q[1] = p[1], q[2] = p[0], q[3] = p[3];
    } else if (f == Format::kRG8_UNORM) {
      q[0] = p[0], q[1] = p[1], q[2] = 0, q[3] = 255;
    } else {
      const uint32_t v = uint32_t(p[0]) | uint32_t(p[1]) << 8, r = v >> 11, g = (v >> 5) & 63, b = v & 31;
      q[0] = uint8_t((r << 3) | (r >> 2)), q[1] = uint8_t((g << 2) | (g >> 4)), q[2] = uint8_t((b << 3) | (b >> 2));
      q[3] = 255;
    }
  }
  return img;
}

}  // namespace tessera
