// Device API: creation of resources, passes and draw recording, and their
// submission (device_impl.hpp), turning bad input into clear errors. It
// coordinates: a draw is checked and resolved by draw_validation.hpp's
// steps, and work on texels outside a pass (read, write, mips, resolve,
// accumulation) is the blitter's (src/blit/blitter.hpp).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <string>
#include <thread>

#include "blit/blitter.hpp"
#include "core/errors.hpp"
#include "core/simd_targets.hpp"
#include "device/device_impl.hpp"
#include "device/draw_validation.hpp"
#include "output/blend.hpp"
#include "texture/sampler.hpp"

namespace tessera {

using detail::DeviceImpl;
using detail::invalid;
using detail::size_text;

namespace {

// The tile layout a colour format is held in (tile_buffer.hpp converts).
detail::ColorLayout color_layout_of(Format f) {
  if (f == Format::kR8_UNORM) return detail::ColorLayout::kR8;
  if (is_float_format(f)) return detail::ColorLayout::kRGBA32F;
  return detail::ColorLayout::kRGBA8;
}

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
      samplers(buffers.tag()),
      pipelines(buffers.tag()),
      setup_group_(setup_group_for(t)),
      rasterize_tile_(rasterize_tile_for(t)),
      outcodes_(outcodes_for(t)),
      tile_simd_(tile_simd_for(t)),
      tone_map_tile_(tone_map_tile_for(t)) {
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
  if (desc.width == 0 || desc.height == 0 || desc.width > kMaxTextureSize || desc.height > kMaxTextureSize)
    return invalid(ErrorCode::kInvalidSize, "texture size " + size_text(desc.width, desc.height) +
                                                " is outside 1x1 .. 16384x16384");
  if (desc.format == Format::kUndefined)
    return invalid(ErrorCode::kInvalidArgument, "texture format is undefined");
  if (bytes_per_pixel(desc.format) == 0)
    return invalid(ErrorCode::kInvalidArgument, "texture format " + std::to_string(int(desc.format)) + " is unknown");
  if (!detail::valid_sample_count(desc.samples))
    return invalid(ErrorCode::kUnsupported, "texture sample count " + std::to_string(desc.samples) +
                                                " is not supported (1, 2, 4 or 8)");
  if (uint8_t(desc.type) > uint8_t(TextureType::kCube))
    return invalid(ErrorCode::kInvalidArgument, "texture type holds an unknown value");
  const uint32_t full = full_mip_count(desc.width, desc.height);
  TextureDesc d = desc;
  if (d.mip_levels == 0) d.mip_levels = full;
  if (d.mip_levels > full)
    return invalid(ErrorCode::kInvalidArgument, std::to_string(desc.mip_levels) + " mip levels asked of a " +
                                                    size_text(desc.width, desc.height) + " texture, whose chain has " +
                                                    std::to_string(full));
  if (d.layers == 0 || d.layers > kMaxTextureLayers)
    return invalid(ErrorCode::kInvalidSize, "texture layer count " + std::to_string(d.layers) +
                                                " is outside 1 .. 2048");
  if (d.type == TextureType::kCube && (d.layers != 6 || d.width != d.height))
    return invalid(ErrorCode::kInvalidArgument, "a cube texture has 6 square layers; asked " +
                                                    std::to_string(d.layers) + " of " + size_text(d.width, d.height));
  if (d.samples > 1 && (d.mip_levels != 1 || d.layers != 1 || d.type != TextureType::k2D))
    return invalid(ErrorCode::kUnsupported, "a multisampled texture has one mip level and one layer");
  detail::TextureResource t;
  t.desc = d;
  size_t layer_pixels = 0;
  for (uint32_t l = 0; l < d.mip_levels; ++l) {
    t.level_offset[l] = layer_pixels;
    layer_pixels += size_t(mip_extent(d.width, l)) * mip_extent(d.height, l) * d.samples;
  }
  t.layer_pixels = layer_pixels;
  const size_t pixels = layer_pixels * d.layers;
  const size_t bytes = pixels * detail::plane_bytes_per_pixel(d.format);
  // Beyond this a texture is taken for a mistake rather than attempted.
  if (bytes > (size_t(1) << 34))
    return invalid(ErrorCode::kInvalidSize, "a " + size_text(d.width, d.height) + " texture of " +
                                                std::to_string(d.layers) + " layers and " +
                                                std::to_string(d.mip_levels) + " levels needs " +
                                                std::to_string(bytes >> 20) + " MiB, over the 16 GiB limit");
  try {
    // Zeros, written only where something writes them (ZeroedAllocator).
    t.plane.resize(bytes + detail::kTexelPadding);  // see kTexelPadding
    if (has_stencil(d.format)) t.stencil.resize(pixels);
  } catch (const std::bad_alloc&) {
    return invalid(ErrorCode::kOutOfMemory, "not enough memory for a " + size_text(desc.width, desc.height) +
                                                " " + to_string(desc.format) + " texture");
  }
  return impl_->textures.add(std::move(t));
}

Result<Sampler> Device::create_sampler(const SamplerDesc& desc) {
  if (uint8_t(desc.mag_filter) > uint8_t(Filter::kLinear) || uint8_t(desc.min_filter) > uint8_t(Filter::kLinear) ||
      uint8_t(desc.mipmap_mode) > uint8_t(MipmapMode::kLinear) ||
      uint8_t(desc.address_u) > uint8_t(AddressMode::kMirrorClampToEdge) ||
      uint8_t(desc.address_v) > uint8_t(AddressMode::kMirrorClampToEdge) ||
      uint8_t(desc.compare) > uint8_t(Compare::kAlways))
    return invalid(ErrorCode::kInvalidArgument, "sampler state holds an unknown filter, address mode or compare");
  if (!(desc.lod_bias >= -16.0f && desc.lod_bias <= 16.0f))
    return invalid(ErrorCode::kInvalidArgument, "sampler lod_bias must be within -16 .. 16");
  if (!(desc.max_anisotropy >= 1.0f && desc.max_anisotropy <= 16.0f))
    return invalid(ErrorCode::kInvalidArgument, "sampler max_anisotropy must be within 1 .. 16");
  if (std::isnan(desc.min_lod) || std::isnan(desc.max_lod) || !(desc.max_lod >= desc.min_lod))
    return invalid(ErrorCode::kInvalidArgument, "sampler lod range must hold min_lod <= max_lod, not NaN");
  for (float c : desc.border_color)
    if (!std::isfinite(c)) return invalid(ErrorCode::kInvalidArgument, "sampler border colour must be finite");
  return impl_->samplers.add(detail::SamplerResource{desc});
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
Status Device::destroy(Sampler sampler) {
  if (impl_->pass) return invalid(ErrorCode::kInvalidState, "destroy: not allowed inside a pass");
  if (!impl_->samplers.remove(sampler)) return invalid(ErrorCode::kInvalidHandle, "destroy: stale or unknown sampler");
  return {};
}
Status Device::destroy(Pipeline pipeline) {
  if (impl_->pass) return invalid(ErrorCode::kInvalidState, "destroy: not allowed inside a pass");
  if (!impl_->pipelines.remove(pipeline)) return invalid(ErrorCode::kInvalidHandle, "destroy: stale or unknown pipeline");
  return {};
}

namespace {

// The colour attachments' outputs (types.hpp's ColorAttachment) of a pass
// whose attachments are checked, into pass.
Status check_outputs(detail::DeviceImpl& impl, detail::PassState* pass) {
  const PassDesc& desc = pass->desc;
  bool outputs_only = desc.color_count > 0;
  for (uint32_t i = 0; i < desc.color_count; ++i) {
    const ColorAttachment& a = desc.color[i];
    if (!a.output.valid()) {
      outputs_only = false;
      continue;
    }
    const std::string what = "colour attachment " + std::to_string(i) + "'s output";
    auto* t = impl.textures.get(a.output);
    if (t == nullptr) return invalid(ErrorCode::kInvalidHandle, what + " is not a live texture");
    const Format src = pass->color[i]->desc.format;
    if (src != Format::kRGBA16_FLOAT && src != Format::kRGBA32_FLOAT)
      return invalid(ErrorCode::kUnsupported, what + ": the attachment is " + to_string(src) +
                                                  "; an output takes an RGBA16_FLOAT or RGBA32_FLOAT attachment");
    if (t->desc.format != Format::kRGBA8_SRGB && t->desc.format != Format::kRGBA8_UNORM)
      return invalid(ErrorCode::kUnsupported,
                     what + " is " + to_string(t->desc.format) + "; it must be RGBA8_SRGB or RGBA8_UNORM");
    if (t->desc.samples != 1) return invalid(ErrorCode::kInvalidArgument, what + " is multisampled");
    if (t->desc.type != TextureType::k2D)
      return invalid(ErrorCode::kUnsupported, what + " is a cube; it must be 2D");
    if (t->desc.width != pass->width || t->desc.height != pass->height)
      return invalid(ErrorCode::kInvalidSize, what + " is " + std::to_string(t->desc.width) + "x" +
                                                  std::to_string(t->desc.height) + ", the attachments " +
                                                  std::to_string(pass->width) + "x" + std::to_string(pass->height));
    // 8-bit, so not an attachment of this pass, whose colour ones are float.
    for (uint32_t j = 0; j < i; ++j)
      if (pass->output[j] == t)
        return invalid(ErrorCode::kInvalidArgument, what + " is colour attachment " + std::to_string(j) + "'s too");
    if (const std::string why = detail::tone_map_problem(a.output_transform); !why.empty())
      return invalid(ErrorCode::kInvalidArgument, what + ": " + why);
    pass->output[i] = t;
    pass->output_plane[i] = t->target_plane();
    pass->output_uniforms[i] = detail::tone_map_uniforms(a.output_transform, false);
    pass->any_output = true;
    outputs_only = outputs_only && a.clear && !a.store;
  }
  if (pass->depth != nullptr) outputs_only = outputs_only && desc.depth.clear && !desc.depth.store;
  pass->outputs_only = outputs_only;
  return {};
}

}  // namespace

Status Device::begin_pass(const PassDesc& desc) {
  if (impl_->pass) return invalid(ErrorCode::kInvalidState, "begin_pass: a pass is already open");
  if (desc.color_count > kMaxColorTargets)
    return invalid(ErrorCode::kInvalidArgument, "at most 8 colour attachments");
  detail::PassState pass;
  pass.desc = desc;
  uint32_t w = 0, h = 0;
  auto check_size = [&](const detail::TextureResource& t, uint32_t level) {
    if (w == 0) {
      w = t.level_width(level), h = t.level_height(level);
      pass.samples = t.desc.samples;
      return true;
    }
    return t.level_width(level) == w && t.level_height(level) == h;
  };
  auto check_subresource = [&](const detail::TextureResource& t, uint32_t level, uint32_t layer,
                               const std::string& what) -> Status {
    if (level < t.desc.mip_levels && layer < t.desc.layers) return {};
    return invalid(ErrorCode::kInvalidArgument, what + " names level " + std::to_string(level) + " layer " +
                                                    std::to_string(layer) + " of a texture with " +
                                                    std::to_string(t.desc.mip_levels) + " levels and " +
                                                    std::to_string(t.desc.layers) + " layers");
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
                         detail::layout_text(layout) + " tiles) but attachment 0 is " +
                         to_string(pass.color[0]->desc.format) + " (" + detail::layout_text(pass.color_layout) +
                         " tiles); the colour attachments of a pass must share a tile layout: R8 alone, "
                         "RGBA8/BGRA8/RGBA8_SRGB/RGB565/RG8, or RGBA32_FLOAT/RGBA16_FLOAT");
    pass.color_layout = layout;
    const auto& a = desc.color[i];
    if (Status s = check_subresource(*t, a.level, a.layer, "colour attachment " + std::to_string(i)); !s) return s;
    if (!check_size(*t, a.level)) return invalid(ErrorCode::kInvalidSize, "attachments differ in size");
    if (Status s = check_samples(*t, "colour attachment " + std::to_string(i)); !s) return s;
    for (uint32_t j = 0; j < i; ++j)
      if (pass.color[j] == t && desc.color[j].level == a.level && desc.color[j].layer == a.layer)
        return invalid(ErrorCode::kInvalidArgument, "colour attachments " + std::to_string(j) + " and " +
                                                        std::to_string(i) + " are the same texture level");
    pass.color[i] = t;
    pass.color_plane[i] = t->target_plane(a.level, a.layer);
  }
  if (desc.depth.texture.valid()) {
    auto* t = impl_->textures.get(desc.depth.texture);
    if (t == nullptr) return invalid(ErrorCode::kInvalidHandle, "depth attachment is not a live texture");
    if (!is_depth_format(t->desc.format))
      return invalid(ErrorCode::kInvalidArgument, std::string("depth attachment has format ") +
                                                      to_string(t->desc.format));
    const auto& a = desc.depth;
    if (Status s = check_subresource(*t, a.level, a.layer, "the depth attachment"); !s) return s;
    if (!check_size(*t, a.level)) return invalid(ErrorCode::kInvalidSize, "attachments differ in size");
    if (Status s = check_samples(*t, "the depth attachment"); !s) return s;
    pass.depth = t;
    pass.depth_plane = t->target_plane(a.level, a.layer);
    if (t->has_stencil_plane()) pass.stencil_plane = t->stencil_plane(a.level, a.layer);
    const bool float_depth = t->desc.format == Format::kD32_FLOAT || t->desc.format == Format::kD32_FLOAT_S8_UINT;
    pass.depth_layout = float_depth ? detail::DepthLayout::kD32F : detail::DepthLayout::kD24S8;
    if (!(desc.depth.clear_depth >= 0.0f && desc.depth.clear_depth <= 1.0f))
      return invalid(ErrorCode::kInvalidArgument, "clear depth must be in [0, 1]");
  }
  if (w == 0) return invalid(ErrorCode::kInvalidArgument, "a pass needs at least one attachment");
  pass.width = w, pass.height = h;
  if (Status s = check_outputs(*impl_, &pass); !s) return s;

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
  if (Status s = detail::check_draw(*pipe, pass, desc); !s) return s;
  if (desc.count == 0 || desc.instance_count == 0) return {};
  detail::DrawRecord rec;
  rec.pipe = pipe;
  if (Status s = detail::resolve_vertex_input(*impl_, desc, rec); !s) return s;
  if (Status s = detail::bind_draw_resources(*impl_, pass, desc, rec); !s) return s;
  if (Status s = detail::choose_fragment_kernel(pass, rec); !s) return s;
  detail::fill_setup_and_hiz(pass, rec);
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
  return detail::read_texels(*t, out);
}

Status Device::read_texture(Texture texture, const TextureRegion& region, std::span<std::byte> out) const {
  const auto* t = impl_->textures.get(texture);
  if (t == nullptr) return invalid(ErrorCode::kInvalidHandle, "read_texture: stale or unknown texture");
  return detail::read_texels(*t, region, out);
}

Status Device::write_texture(Texture texture, std::span<const std::byte> data) {
  if (impl_->pass) return invalid(ErrorCode::kInvalidState, "write_texture: a pass is open");
  auto* t = impl_->textures.get(texture);
  if (t == nullptr) return invalid(ErrorCode::kInvalidHandle, "write_texture: stale or unknown texture");
  return detail::write_texels(*t, data);
}

Status Device::write_texture(Texture texture, const TextureRegion& region, std::span<const std::byte> data) {
  if (impl_->pass) return invalid(ErrorCode::kInvalidState, "write_texture: a pass is open");
  auto* t = impl_->textures.get(texture);
  if (t == nullptr) return invalid(ErrorCode::kInvalidHandle, "write_texture: stale or unknown texture");
  return detail::write_texels(*t, region, data);
}

Status Device::generate_mipmaps(Texture texture) {
  if (impl_->pass) return invalid(ErrorCode::kInvalidState, "generate_mipmaps: a pass is open");
  auto* t = impl_->textures.get(texture);
  if (t == nullptr) return invalid(ErrorCode::kInvalidHandle, "generate_mipmaps: stale or unknown texture");
  return detail::generate_mipmaps(*t, &impl_->pool);
}

Status Device::accumulate(AccumOp op, Texture accum, Texture color, float value) {
  if (impl_->pass) return invalid(ErrorCode::kInvalidState, "accumulate: a pass is open");
  if (uint8_t(op) > uint8_t(AccumOp::kReturn))
    return invalid(ErrorCode::kInvalidArgument, "accumulate: unknown operation");
  if (!std::isfinite(value)) return invalid(ErrorCode::kInvalidArgument, "accumulate: value must be finite");
  auto* a = impl_->textures.get(accum);
  auto* c = impl_->textures.get(color);
  if (a == nullptr || c == nullptr) return invalid(ErrorCode::kInvalidHandle, "accumulate: stale or unknown texture");
  return detail::accumulate(op, *a, *c, value);
}

Status Device::resolve(Texture src, Texture dst) {
  if (impl_->pass) return invalid(ErrorCode::kInvalidState, "resolve: a pass is open");
  const auto* a = impl_->textures.get(src);
  auto* b = impl_->textures.get(dst);
  if (a == nullptr || b == nullptr) return invalid(ErrorCode::kInvalidHandle, "resolve: stale or unknown texture");
  return detail::resolve(*a, *b, impl_->pool, impl_->target);
}

Result<TextureDesc> Device::texture_desc(Texture texture) const {
  const auto* t = impl_->textures.get(texture);
  if (t == nullptr) return invalid(ErrorCode::kInvalidHandle, "texture_desc: stale or unknown texture");
  return t->desc;
}

Result<Image> Device::read_image(Texture texture) const {
  const auto* t = impl_->textures.get(texture);
  if (t == nullptr) return invalid(ErrorCode::kInvalidHandle, "read_image: stale or unknown texture");
  return detail::read_image(*t);
}

}  // namespace tessera
