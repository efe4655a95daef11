// Stage 4, assemble: topology to primitives. Maps a primitive number of a
// draw to its vertex ids (index + base vertex), following Vulkan's vertex
// orders (strip triangle i is (i, i+1, i+2) with the last two swapped on odd
// i; fan triangle i is (i+1, i+2, 0); the first vertex provokes). Strips and
// fans with primitive restart are resolved by one serial pass into a list.
// Called by the front end; face culling happens in setup.
#pragma once

#include <cstdint>
#include <vector>

#include "tessera/types.hpp"

namespace tessera::detail {

inline constexpr uint32_t kInvalidVertex = 0xFFFFFFFFu;

uint32_t vertices_per_primitive(Topology t);

struct IndexSource {
  const uint8_t* data = nullptr;  // first index of the draw; null: not indexed
  IndexType type = IndexType::kNone;
  uint32_t first_vertex = 0;      // non-indexed: the first vertex id
  int32_t base_vertex = 0;
  uint32_t count = 0;             // indices or vertices
};

// The primitives of one instance of a draw.
class Assembly {
 public:
  Assembly(Topology topology, const IndexSource& indices, bool restart);

  uint32_t primitive_count() const { return primitive_count_; }
  // Vertex ids of primitive p (vertices_per_primitive of them); an id that
  // an index plus base vertex makes negative is kInvalidVertex.
  void vertices(uint32_t p, uint32_t out[3]) const;
  // The same for primitives [first, first + count): vertices_per_primitive
  // ids each, one after another.
  void vertices(uint32_t first, uint32_t count, uint32_t* out) const;
  // Smallest and largest valid vertex id any primitive uses; false if none.
  bool vertex_range(uint32_t* lo, uint32_t* hi) const;

 private:
  uint32_t id_at(uint32_t i) const;  // vertex id of index position i

  Topology topology_;
  IndexSource src_;
  uint32_t primitive_count_ = 0;
  std::vector<uint32_t> resolved_;  // strips and fans with restart: ids per primitive
};

}  // namespace tessera::detail
