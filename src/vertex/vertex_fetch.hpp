// Stage 1's input side, vertex fetch: turns a pipeline's attribute layout
// and a draw's vertex buffer views into the AttributeSources the vertex
// kernel reads, with how many elements each can read, so no fetch ever
// leaves a buffer. The vertex shader itself runs in the kernel compiled with
// the shader (tessera/detail/vertex_kernel-inl.hpp); the front end calls both.
#pragma once

#include <cstdint>
#include <string>

#include "tessera/detail/contract.hpp"
#include "tessera/types.hpp"

namespace tessera::detail {

struct BoundBuffer {
  const std::byte* data = nullptr;  // null: nothing bound
  size_t size = 0;
};

struct FetchLayout {
  AttributeSource sources[kMaxVertexAttributes];
  uint32_t count = 0;
  uint32_t vertex_limit = 0xFFFFFFFFu;    // per-vertex attributes read ids below this
  uint32_t instance_limit = 0xFFFFFFFFu;  // per-instance ones, instances below this
};

// Resolves the attributes; returns an empty string, or what is wrong.
std::string resolve_attributes(const PipelineDesc& pipe, uint32_t attribute_count,
                               const BoundBuffer (&buffers)[kMaxVertexBindings],
                               const size_t (&offsets)[kMaxVertexBindings], FetchLayout* out);

}  // namespace tessera::detail
