// Primitive assembly (assembler.hpp).
#include "assemble/assembler.hpp"

#include <algorithm>
#include <cstring>

namespace tessera::detail {

uint32_t vertices_per_primitive(Topology t) {
  switch (t) {
    case Topology::kPointList: return 1;
    case Topology::kLineList:
    case Topology::kLineStrip: return 2;
    default: return 3;
  }
}

namespace {

uint32_t primitives_for(Topology t, uint32_t n) {
  switch (t) {
    case Topology::kPointList: return n;
    case Topology::kLineList: return n / 2;
    case Topology::kLineStrip: return n >= 2 ? n - 1 : 0;
    case Topology::kTriangleList: return n / 3;
    case Topology::kTriangleStrip:
    case Topology::kTriangleFan: return n >= 3 ? n - 2 : 0;
  }
  return 0;
}

// Vertex positions within a strip or fan run for its primitive i.
void run_positions(Topology t, uint32_t i, uint32_t out[3]) {
  switch (t) {
    case Topology::kLineStrip:
      out[0] = i, out[1] = i + 1;
      break;
    case Topology::kTriangleStrip:
      out[0] = i;
      out[1] = i + 1 + (i & 1);
      out[2] = i + 2 - (i & 1);
      break;
    case Topology::kTriangleFan:
      out[0] = i + 1, out[1] = i + 2, out[2] = 0;
      break;
    default:
      break;
  }
}

// The vertex id of an index: index + base vertex, or kInvalidVertex where
// that is negative or past the 32-bit ids.
uint32_t vertex_id(uint32_t index, int32_t base_vertex) {
  const int64_t id = int64_t(index) + base_vertex;
  return id < 0 || id >= int64_t(kInvalidVertex) ? kInvalidVertex : uint32_t(id);
}

}  // namespace

Assembly::Assembly(Topology topology, const IndexSource& indices, bool restart)
    : topology_(topology), src_(indices) {
  const bool is_strip = topology == Topology::kLineStrip || topology == Topology::kTriangleStrip ||
                        topology == Topology::kTriangleFan;
  if (!(restart && is_strip && src_.data != nullptr)) {
    primitive_count_ = primitives_for(topology, src_.count);
    return;
  }
  // Primitive restart: split the index stream into runs at the restart value.
  const uint32_t restart_value = src_.type == IndexType::kUint16 ? 0xFFFFu : 0xFFFFFFFFu;
  const uint32_t per = vertices_per_primitive(topology);
  auto raw = [&](uint32_t i) {
    if (src_.type == IndexType::kUint16) {
      uint16_t v;
      std::memcpy(&v, src_.data + 2 * size_t(i), 2);
      return uint32_t(v);
    }
    uint32_t v;
    std::memcpy(&v, src_.data + 4 * size_t(i), 4);
    return v;
  };
  uint32_t run_start = 0;
  for (uint32_t i = 0; i <= src_.count; ++i) {
    if (i < src_.count && raw(i) != restart_value) continue;
    const uint32_t n = i - run_start;
    const uint32_t prims = primitives_for(topology, n);
    for (uint32_t p = 0; p < prims; ++p) {
      uint32_t pos[3];
      run_positions(topology, p, pos);
      for (uint32_t k = 0; k < per; ++k) resolved_.push_back(id_at(run_start + pos[k]));
    }
    primitive_count_ += prims;
    run_start = i + 1;
  }
}

uint32_t Assembly::id_at(uint32_t i) const {
  if (src_.data == nullptr) return src_.first_vertex + i;
  uint32_t index;
  if (src_.type == IndexType::kUint16) {
    uint16_t v;
    std::memcpy(&v, src_.data + 2 * size_t(i), 2);
    index = v;
  } else {
    std::memcpy(&index, src_.data + 4 * size_t(i), 4);
  }
  return vertex_id(index, src_.base_vertex);
}

void Assembly::vertices(uint32_t p, uint32_t out[3]) const {
  const uint32_t per = vertices_per_primitive(topology_);
  if (!resolved_.empty()) {
    for (uint32_t k = 0; k < per; ++k) out[k] = resolved_[size_t(p) * per + k];
    return;
  }
  uint32_t pos[3] = {0, 0, 0};
  switch (topology_) {
    case Topology::kPointList: pos[0] = p; break;
    case Topology::kLineList: pos[0] = 2 * p, pos[1] = 2 * p + 1; break;
    case Topology::kTriangleList: pos[0] = 3 * p, pos[1] = 3 * p + 1, pos[2] = 3 * p + 2; break;
    default: run_positions(topology_, p, pos); break;
  }
  for (uint32_t k = 0; k < per; ++k) out[k] = id_at(pos[k]);
}

void Assembly::vertices(uint32_t first, uint32_t count, uint32_t* out) const {
  const uint32_t per = vertices_per_primitive(topology_);
  // Lists read their indices in order: one loop per index type, without
  // the per-id dispatch (the hot case of large indexed meshes).
  const bool list = topology_ == Topology::kPointList || topology_ == Topology::kLineList ||
                    topology_ == Topology::kTriangleList;
  if (resolved_.empty() && list && src_.data != nullptr) {
    const size_t n = size_t(count) * per, at = size_t(first) * per;
    if (src_.type == IndexType::kUint16) {
      for (size_t i = 0; i < n; ++i) {
        uint16_t v;
        std::memcpy(&v, src_.data + 2 * (at + i), 2);
        out[i] = vertex_id(v, src_.base_vertex);
      }
    } else {
      for (size_t i = 0; i < n; ++i) {
        uint32_t v;
        std::memcpy(&v, src_.data + 4 * (at + i), 4);
        out[i] = vertex_id(v, src_.base_vertex);
      }
    }
    return;
  }
  for (uint32_t p = 0; p < count; ++p) vertices(first + p, out + size_t(p) * per);
}

bool Assembly::vertex_range(uint32_t* lo, uint32_t* hi) const {
  uint32_t mn = kInvalidVertex, mx = 0;
  bool any = false;
  auto visit = [&](uint32_t id) {
    if (id == kInvalidVertex) return;
    any = true;
    mn = std::min(mn, id);
    mx = std::max(mx, id);
  };
  if (!resolved_.empty()) {
    for (uint32_t id : resolved_) visit(id);
  } else if (src_.data == nullptr) {
    if (primitive_count_ > 0) {
      visit(src_.first_vertex);
      visit(src_.first_vertex + src_.count - 1);
    }
  } else {
    const uint32_t used = topology_ == Topology::kTriangleList ? primitive_count_ * 3
                          : topology_ == Topology::kLineList   ? primitive_count_ * 2
                                                               : (primitive_count_ ? src_.count : 0);
    if (used == 0) return false;
    // A tight min/max over the raw indices (it vectorises), then the base
    // vertex; ids it makes negative are invalid and are not shaded.
    uint32_t raw_lo = 0xFFFFFFFFu, raw_hi = 0;
    if (src_.type == IndexType::kUint16) {
      const auto* p = reinterpret_cast<const uint16_t*>(src_.data);
      for (uint32_t i = 0; i < used; ++i) {
        uint16_t v;
        std::memcpy(&v, p + i, 2);
        raw_lo = std::min<uint32_t>(raw_lo, v);
        raw_hi = std::max<uint32_t>(raw_hi, v);
      }
    } else {
      const auto* p = reinterpret_cast<const uint32_t*>(src_.data);
      for (uint32_t i = 0; i < used; ++i) {
        uint32_t v;
        std::memcpy(&v, p + i, 4);
        raw_lo = std::min(raw_lo, v);
        raw_hi = std::max(raw_hi, v);
      }
    }
    const int64_t id_lo = int64_t(raw_lo) + src_.base_vertex, id_hi = int64_t(raw_hi) + src_.base_vertex;
    if (id_hi < 0) return false;
    any = true;
    mn = uint32_t(std::max<int64_t>(id_lo, 0));
    mx = uint32_t(std::min<int64_t>(id_hi, int64_t(kInvalidVertex) - 1));
  }
  *lo = mn;
  *hi = mx;
  return any;
}

}  // namespace tessera::detail
