// Unit tests of stage 4, assemble (src/assemble): the batch query of vertex
// ids gives what the per-primitive one gives, for every topology, index
// type, base vertex (including ones that make ids negative) and restart.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "assemble/assembler.hpp"
#include "support/rng.hpp"

namespace tessera::detail {
namespace {

TEST(Assembly, BatchIdsMatchPerPrimitiveIds) {
  const Topology topologies[] = {Topology::kPointList,    Topology::kLineList,     Topology::kLineStrip,
                                 Topology::kTriangleList, Topology::kTriangleStrip, Topology::kTriangleFan};
  test::Rng rng(7);
  for (Topology topo : topologies) {
    for (IndexType type : {IndexType::kNone, IndexType::kUint16, IndexType::kUint32}) {
      for (int32_t base : {0, 5, -3}) {
        for (bool restart : {false, true}) {
          SCOPED_TRACE(::testing::Message() << "topology " << int(topo) << " index type " << int(type)
                                            << " base " << base << " restart " << restart);
          const uint32_t count = 301;
          std::vector<uint8_t> data(count * 4);
          for (uint32_t i = 0; i < count; ++i) {
            uint32_t v = uint32_t(rng.range(0, 40));
            if (restart && i % 17 == 16) v = 0xFFFFFFFFu;
            if (type == IndexType::kUint16) {
              const uint16_t s = uint16_t(v);
              std::memcpy(&data[2 * i], &s, 2);
            } else {
              std::memcpy(&data[4 * i], &v, 4);
            }
          }
          IndexSource src;
          src.data = type == IndexType::kNone ? nullptr : data.data();
          src.type = type;
          src.first_vertex = 2;
          src.base_vertex = type == IndexType::kNone ? 0 : base;
          src.count = count;
          const Assembly a(topo, src, restart);
          const uint32_t per = vertices_per_primitive(topo);
          ASSERT_GT(a.primitive_count(), 0u);
          for (uint32_t first : {0u, 1u, 7u}) {
            if (first >= a.primitive_count()) continue;
            const uint32_t n = a.primitive_count() - first;
            std::vector<uint32_t> batch(size_t(n) * per, 0xDEADBEEFu);
            a.vertices(first, n, batch.data());
            for (uint32_t p = 0; p < n; ++p) {
              uint32_t one[3] = {};
              a.vertices(first + p, one);
              for (uint32_t k = 0; k < per; ++k)
                ASSERT_EQ(batch[size_t(p) * per + k], one[k]) << "primitive " << first + p << " vertex " << k;
            }
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace tessera::detail
