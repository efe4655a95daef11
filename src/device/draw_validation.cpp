// The device layer's validation of a draw: what Device::draw records is
// first checked against its pipeline and the open pass, and resolved into
// a DrawRecord (vertex input, bound resources, the fragment kernel and
// state, setup parameters) step by step; each step fails with a message
// naming the problem. Device::draw (device.cpp) calls the steps in order.
#include <algorithm>
#include <cstring>
#include <memory>
#include <string>

#include "core/errors.hpp"
#include "device/draw_validation.hpp"
#include "output/blend.hpp"
#include "texture/sampler.hpp"

namespace tessera::detail {

namespace {

// What blend_color must apply on each write to a target of format f.
TargetEncoding encoding_of(Format f, bool dither) {
  switch (f) {
    case Format::kRGBA8_SRGB: return TargetEncoding::kSRGB;
    case Format::kRGB565_UNORM: return dither ? TargetEncoding::kRGB565Dither : TargetEncoding::kRGB565;
    case Format::kRG8_UNORM: return TargetEncoding::kRG8;
    case Format::kRGBA16_FLOAT: return TargetEncoding::kRGBA16F;
    default: return TargetEncoding::kNone;
  }
}

}  // namespace

Status check_draw(const PipelineResource& pipe, const PassState& pass, const DrawDesc& desc) {
  const auto& info = pipe.program.info();
  if (desc.uniforms.size() != info.uniform_size)
    return invalid(ErrorCode::kInvalidArgument, std::string("draw: shader ") + info.name + " takes " +
                                                    std::to_string(info.uniform_size) +
                                                    " bytes of uniforms, got " +
                                                    std::to_string(desc.uniforms.size()));
  if (uses_dual_source(pipe.desc.blend[0]) && pass.desc.color_count > 1)
    return invalid(ErrorCode::kInvalidArgument, "draw: the pipeline blends with SRC1 factors (dual-source), "
                                                "which allows one colour target; the pass has " +
                                                    std::to_string(pass.desc.color_count));
  if (pipe.desc.stencil.enable && (pass.depth == nullptr || !has_stencil(pass.depth->desc.format)))
    return invalid(ErrorCode::kInvalidArgument,
                   std::string("draw: the pipeline tests stencil but the pass has no stencil buffer (") +
                       (pass.depth == nullptr ? "no depth attachment" : to_string(pass.depth->desc.format)) +
                       "; use a D24_UNORM_S8_UINT or D32_FLOAT_S8_UINT depth attachment)");
  return {};
}

Status resolve_vertex_input(DeviceImpl& impl, const DrawDesc& desc, DrawRecord& rec) {
  const auto& info = rec.pipe->program.info();
  BoundBuffer bound[kMaxVertexBindings];
  size_t offsets[kMaxVertexBindings] = {};
  for (uint32_t b = 0; b < kMaxVertexBindings; ++b) {
    if (!desc.vertex_buffers[b].buffer.valid()) continue;
    const auto* buf = impl.buffers.get(desc.vertex_buffers[b].buffer);
    if (buf == nullptr)
      return invalid(ErrorCode::kInvalidHandle, "draw: vertex buffer " + std::to_string(b) + " is stale or unknown");
    bound[b] = BoundBuffer{buf->data.data(), buf->data.size()};
    offsets[b] = desc.vertex_buffers[b].offset;
  }
  std::string err = resolve_attributes(rec.pipe->desc, info.attribute_count, bound, offsets, &rec.fetch);
  if (!err.empty()) return invalid(ErrorCode::kInvalidSize, "draw: " + err);
  if (uint64_t(desc.first_instance) + desc.instance_count > rec.fetch.instance_limit)
    return invalid(ErrorCode::kInvalidSize, "draw: instance attributes hold " +
                                                std::to_string(rec.fetch.instance_limit) +
                                                " instances, the draw needs " +
                                                std::to_string(uint64_t(desc.first_instance) + desc.instance_count));

  IndexSource idx;
  idx.count = desc.count;
  idx.base_vertex = desc.base_vertex;
  if (desc.index_type != IndexType::kNone) {
    const auto* ib = impl.buffers.get(desc.index_buffer);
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
  rec.assembly = std::make_unique<Assembly>(rec.pipe->desc.topology, idx, rec.pipe->desc.primitive_restart);
  rec.instance_count = desc.instance_count;
  rec.first_instance = desc.first_instance;
  return {};
}

Status bind_draw_resources(DeviceImpl& impl, PassState& pass, const DrawDesc& desc, DrawRecord& rec) {
  // Uniforms are copied, 16-byte aligned, into the pass's arena.
  rec.uniform_offset = (pass.uniforms.size() + 15) & ~size_t(15);
  pass.uniforms.resize(rec.uniform_offset + std::max<size_t>(desc.uniforms.size(), 16));
  if (!desc.uniforms.empty())
    std::memcpy(pass.uniforms.data() + rec.uniform_offset, desc.uniforms.data(), desc.uniforms.size());

  // Textures and samplers, resolved now; the pass reads what the textures
  // hold when it runs (no upload may happen while it is open).
  rec.binding_offset = pass.textures.size();
  pass.textures.resize(rec.binding_offset + kMaxTextureBindings);
  pass.samplers.resize(rec.binding_offset + kMaxTextureBindings);
  for (uint32_t i = 0; i < kMaxTextureBindings; ++i) {
    TextureBinding& tb = pass.textures[rec.binding_offset + i];
    tb.sample = empty_sample_fn(impl.target);
    if (desc.textures[i].valid()) {
      const std::string which = "draw: texture " + std::to_string(i);
      auto* t = impl.textures.get(desc.textures[i]);
      if (t == nullptr) return invalid(ErrorCode::kInvalidHandle, which + " is stale or unknown");
      if (t->desc.samples != 1)
        return invalid(ErrorCode::kInvalidArgument, which + " is multisampled; resolve it into a texture to sample");
      for (uint32_t a = 0; a < pass.desc.color_count; ++a)
        if (pass.color[a] == t)
          return invalid(ErrorCode::kInvalidArgument, which + " is colour attachment " + std::to_string(a) +
                                                          " of the open pass; sample it in a later pass");
      if (pass.depth == t)
        return invalid(ErrorCode::kInvalidArgument, which + " is the depth attachment of the open pass");
      for (uint32_t a = 0; a < pass.desc.color_count; ++a)
        if (pass.output[a] == t)
          return invalid(ErrorCode::kInvalidArgument, which + " is colour attachment " + std::to_string(a) +
                                                          "'s output in the open pass; sample it in a later pass");
      if (t->plane.size() > kMaxSampledBytes)
        return invalid(ErrorCode::kUnsupported, which + " holds " + std::to_string(t->plane.size() >> 20) +
                                                    " MiB; sampled textures are limited to 2 GiB");
      tb.sample = sample_fn_for(impl.target, t->desc.format);
      tb.format = t->desc.format;
      tb.type = t->desc.type;
      tb.levels = t->desc.mip_levels;
      tb.layers = t->desc.layers;
      for (uint32_t l = 0; l < tb.levels; ++l) {
        tb.level[l] = TextureLevelView{t->plane.data() + t->level_offset[l] * t->bpp(), t->level_width(l),
                                       t->level_height(l), size_t(t->level_width(l)) * t->bpp(),
                                       t->layer_pixels * t->bpp()};
      }
      fill_level_tables(tb);
    }
    SamplerBinding& sb = pass.samplers[rec.binding_offset + i];
    sb = {};
    if (desc.samplers[i].valid()) {
      const auto* s = impl.samplers.get(desc.samplers[i]);
      if (s == nullptr)
        return invalid(ErrorCode::kInvalidHandle, "draw: sampler " + std::to_string(i) + " is stale or unknown");
      sb.desc = s->desc;
      sb.valid = true;
      sb.direct = direct_modes(s->desc);
    }
  }
  return {};
}

Status choose_fragment_kernel(const PassState& pass, DrawRecord& rec) {
  const PipelineResource* pipe = rec.pipe;
  const auto& info = pipe->program.info();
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
  fs.logic_op_enable = pipe->desc.logic_op_enable && pass.color_layout != ColorLayout::kRGBA32F;
  if (pipe->desc.logic_op_enable)
    for (BlendState& b : fs.blend) b.enable = false;
  bool encodes = false;
  for (uint32_t t = 0; t < pass.desc.color_count; ++t) {
    fs.encoding[t] = encoding_of(pass.color[t]->desc.format, pipe->desc.dither);
    // The plain write of the fast kernels does the half rounding.
    const TargetEncoding e = fs.encoding[t];
    encodes = encodes || (t < fs.color_count && e != TargetEncoding::kNone && e != TargetEncoding::kRGBA16F);
  }
  fs.logic_op = pipe->desc.logic_op;
  for (uint32_t t = 0; t < kMaxColorTargets; ++t)
    fs.blend_fast[t] = blend_fast_form(fs.blend[t], pass.color_layout == ColorLayout::kRGBA8 &&
                                                        fs.encoding[t] == TargetEncoding::kNone &&
                                                        !fs.logic_op_enable);
  fs.alpha_test = pipe->desc.alpha_test;
  rec.depth_bias = pass.depth != nullptr && ds.bias.enable &&
                   (ds.bias.constant != 0.0f || ds.bias.slope != 0.0f);
  rec.depth_unorm_bits = pass.depth == nullptr || pass.depth_layout == DepthLayout::kD32F ? 0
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
  if (rec.fragment == nullptr)
    return invalid(ErrorCode::kUnsupported,
                   std::string("draw: shader ") + info.name + " has no fragment kernel for " +
                       layout_text(pass.color_layout) + " tiles with " +
                       (pass.depth_layout == DepthLayout::kNone   ? "no depth buffer"
                        : pass.depth_layout == DepthLayout::kD32F ? "D32F depth"
                                                                  : "D24S8 depth") +
                       " (its ShaderFeatures::color_tiles and depth_tiles leave them out)");
  return {};
}

void fill_setup_and_hiz(const PassState& pass, DrawRecord& rec) {
  const PipelineResource* pipe = rec.pipe;
  const auto& info = pipe->program.info();
  const DepthState& ds = pipe->desc.depth;
  if (rec.fragment_state.depth_test) {
    if (ds.compare == Compare::kLess || ds.compare == Compare::kLessEqual) rec.hiz_test = HizView::Test::kLess;
    if (ds.compare == Compare::kGreater || ds.compare == Compare::kGreaterEqual)
      rec.hiz_test = HizView::Test::kGreater;
    // A shader that writes depth decides after shading: no early rejection.
    if (info.writes_depth) rec.hiz_test = HizView::Test::kNone;
    // Nor may a block skip the stencil ops of fragments that fail.
    const StencilState& ss = pipe->desc.stencil;
    if (ss.enable && (ss.front.fail_op != StencilOp::kKeep || ss.front.depth_fail_op != StencilOp::kKeep ||
                      ss.back.fail_op != StencilOp::kKeep || ss.back.depth_fail_op != StencilOp::kKeep))
      rec.hiz_test = HizView::Test::kNone;
    // Clamped depth is not the vertices' range: no hierarchical rejection.
    if (ds.clamp) rec.hiz_test = HizView::Test::kNone;
    // Hierarchical bounds are kept for single-sample tiles only.
    if (pass.samples > 1) rec.hiz_test = HizView::Test::kNone;
  }
  rec.setup.viewport = pass.viewport;
  rec.setup.scissor = pass.scissor;
  rec.setup.cull = pipe->desc.cull;
  rec.setup.front_face = pipe->desc.front_face;
  rec.setup.varying_count = info.varying_count;
  rec.setup.interp = info.interp;
  rec.setup.affine = pipe->desc.affine;
  rec.setup.sample_lo = sample_offset_min(pass.samples);
  rec.setup.sample_hi = sample_offset_max(pass.samples);
}

}  // namespace tessera::detail
