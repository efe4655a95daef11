// The device layer's validation of a draw, in the steps Device::draw takes:
// the draw checked against its pipeline and the open pass, then resolved
// into the DrawRecord the pass runs. A step that fails returns the error
// naming the problem and the draw is not recorded (draw_validation.cpp).
#pragma once

#include "device/device_impl.hpp"
#include "tessera/device.hpp"

namespace tessera::detail {

// Refuses a draw its pipeline and the pass cannot run together: uniforms
// of another size than the shader's, dual-source blending into several
// targets, a stencil test without a stencil buffer.
Status check_draw(const PipelineResource& pipe, const PassState& pass, const DrawDesc& desc);

// rec.pipe's vertex buffers, instance range and indices (rec.fetch,
// rec.indices, rec.assembly), each checked against its buffer's size.
Status resolve_vertex_input(DeviceImpl& impl, const DrawDesc& desc, DrawRecord& rec);

// The uniforms copied into the pass's arena and the textures and samplers
// bound; a texture the pass renders into, or a multisampled one, is
// refused.
Status bind_draw_resources(DeviceImpl& impl, PassState& pass, const DrawDesc& desc, DrawRecord& rec);

// The fragment state for the pass's targets and the shader's kernel for
// its tile layouts; fails when the shader was compiled without that kernel.
Status choose_fragment_kernel(const PassState& pass, DrawRecord& rec);

// The hierarchical depth test the draw may use (none where the shader,
// stencil ops, depth clamp or multisampling need every fragment) and the
// parameters of triangle setup. After choose_fragment_kernel.
void fill_setup_and_hiz(const PassState& pass, DrawRecord& rec);

}  // namespace tessera::detail
