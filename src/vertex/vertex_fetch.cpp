// Vertex fetch layout (vertex_fetch.hpp).
#include "vertex/vertex_fetch.hpp"

#include <algorithm>

namespace tessera::detail {

std::string resolve_attributes(const PipelineDesc& pipe, uint32_t attribute_count,
                               const BoundBuffer (&buffers)[kMaxVertexBindings],
                               const size_t (&offsets)[kMaxVertexBindings], FetchLayout* out) {
  *out = FetchLayout{};
  out->count = attribute_count;
  for (uint32_t i = 0; i < attribute_count; ++i) {
    const VertexAttribute& attr = pipe.attributes[i];
    const VertexBinding& binding = pipe.bindings[attr.binding];
    const BoundBuffer& buf = buffers[attr.binding];
    if (buf.data == nullptr)
      return "attribute " + std::to_string(i) + " reads binding " + std::to_string(attr.binding) +
             ", which has no vertex buffer";
    const size_t start = offsets[attr.binding] + attr.offset;
    const size_t bytes = bytes_of(attr.format);
    if (start > buf.size || buf.size - start < bytes)
      return "vertex buffer of binding " + std::to_string(attr.binding) +
             " is too small for one element of attribute " + std::to_string(i);
    uint64_t count = binding.stride == 0 ? 0xFFFFFFFFu : (buf.size - start - bytes) / binding.stride + 1;
    count = std::min<uint64_t>(count, 0xFFFFFFFFu);
    AttributeSource& src = out->sources[i];
    src.base = buf.data + start;
    src.stride = binding.stride;
    src.format = attr.format;
    src.per_instance = binding.per_instance;
    src.count = uint32_t(count);
    if (binding.per_instance) {
      out->instance_limit = std::min(out->instance_limit, src.count);
    } else {
      out->vertex_limit = std::min(out->vertex_limit, src.count);
    }
  }
  return {};
}

}  // namespace tessera::detail
