// Texel order: the same nearest reads in the linear order Tessera stores
// textures in (rows, as read_texture gives them) and in 4 x 4 tiles of 64
// bytes (one cache line each), to decide whether a tiled layout pays. One
// call is one 1920 x 1080 frame of 4 x 4 pixel blocks, each block a gather
// of 16 texels along a footprint of `scale` texels a pixel turned by
// `angle` radians, as a receding floor reads them. Compiled for every SIMD
// target; tessera_micro registers it as texel_order/<order>/<scale>/<size>.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "micro_texel_order.cpp"
#include <hwy/foreach_target.h>

#include <hwy/highway.h>

#include <cstdint>
#include <vector>

#include "micro_texel_order.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::bench::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Lane l of a 4 x 4 block is pixel (kLaneX[l], kLaneY[l]), as in the tile
// buffers.
HWY_ALIGN constexpr int32_t kLaneX[16] = {0, 1, 0, 1, 2, 3, 2, 3, 0, 1, 0, 1, 2, 3, 2, 3};
HWY_ALIGN constexpr int32_t kLaneY[16] = {0, 0, 1, 1, 0, 0, 1, 1, 2, 2, 3, 3, 2, 2, 3, 3};

int64_t ReadFrame(const uint32_t* texels, int32_t size, bool tiled, float scale_cos, float scale_sin) {
  const hn::CappedTag<float, 16> d;
  const hn::RebindToSigned<decltype(d)> di;
  const size_t n = hn::Lanes(d);
  const auto mask = hn::Set(di, size - 1);
  auto acc = hn::Zero(di);
  for (int32_t by = 0; by < 1080; by += 4) {
    for (int32_t bx = 0; bx < 1920; bx += 4) {
      for (size_t first = 0; first < 16; first += n) {
        const auto px = hn::ConvertTo(d, hn::Add(hn::LoadU(di, kLaneX + first), hn::Set(di, bx)));
        const auto py = hn::ConvertTo(d, hn::Add(hn::LoadU(di, kLaneY + first), hn::Set(di, by)));
        const auto u = hn::Sub(hn::Mul(px, hn::Set(d, scale_cos)), hn::Mul(py, hn::Set(d, scale_sin)));
        const auto v = hn::Add(hn::Mul(px, hn::Set(d, scale_sin)), hn::Mul(py, hn::Set(d, scale_cos)));
        const auto i = hn::And(hn::ConvertTo(di, hn::Floor(u)), mask);
        const auto j = hn::And(hn::ConvertTo(di, hn::Floor(v)), mask);
        hn::Vec<decltype(di)> texel;
        if (tiled) {
          const auto tile = hn::Add(hn::Mul(hn::ShiftRight<2>(j), hn::Set(di, size / 4)), hn::ShiftRight<2>(i));
          const auto within = hn::Add(hn::ShiftLeft<2>(hn::And(j, hn::Set(di, 3))), hn::And(i, hn::Set(di, 3)));
          texel = hn::Add(hn::ShiftLeft<4>(tile), within);
        } else {
          texel = hn::Add(hn::Mul(j, hn::Set(di, size)), i);
        }
        acc = hn::Add(acc, hn::GatherIndex(di, reinterpret_cast<const int32_t*>(texels), texel));
      }
    }
  }
  HWY_ALIGN int32_t lanes[16];
  hn::Store(acc, di, lanes);
  int64_t sum = 0;
  for (size_t l = 0; l < n; ++l) sum += lanes[l];
  return sum;
}

}  // namespace tessera::bench::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace tessera::bench {
HWY_EXPORT(ReadFrame);

int64_t read_frame(const uint32_t* texels, int32_t size, bool tiled, float scale_cos, float scale_sin) {
  return HWY_DYNAMIC_DISPATCH(ReadFrame)(texels, size, tiled, scale_cos, scale_sin);
}
}  // namespace tessera::bench
#endif
