// Texture sampling of cube maps, one lane at a time (a face per lane): the
// face of a direction, lambda from Vulkan's cube map derivatives, nearest
// or bilinear filtering that reads the neighbouring face's texel across an
// edge and averages the three texels at a corner, and gather. The same
// arithmetic as the vector path, in scalar. Per SIMD target; a part of
// sampler.cpp's translation unit, whose Sample calls sample_cube.

#if defined(TESSERA_TEXTURE_CUBE_MAP_INL_HPP_) == defined(HWY_TARGET_TOGGLE)
#ifdef TESSERA_TEXTURE_CUBE_MAP_INL_HPP_
#undef TESSERA_TEXTURE_CUBE_MAP_INL_HPP_
#else
#define TESSERA_TEXTURE_CUBE_MAP_INL_HPP_
#endif

#include <hwy/highway.h>

#include <algorithm>
#include <cmath>

#include "tessera/shader.hpp"
#include "texture/level_of_detail-inl.hpp"
#include "texture/texel_read-inl.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
namespace sl = tessera::HWY_NAMESPACE;

// Face and face coordinates of a direction (SamplerDesc's table): sc, tc
// and the major axis value ma.
struct CubeFace {
  int face;
  float sc, tc, ma;
};
CubeFace cube_face(float x, float y, float z) {
  const float ax = std::fabs(x), ay = std::fabs(y), az = std::fabs(z);
  if (ax >= ay && ax >= az) return x >= 0 ? CubeFace{0, -z, -y, x} : CubeFace{1, z, -y, x};
  if (ay >= az) return y >= 0 ? CubeFace{2, x, z, y} : CubeFace{3, x, -z, y};
  return z >= 0 ? CubeFace{4, x, -y, z} : CubeFace{5, -x, -y, z};
}
// The inverse: the direction of face coordinates (sc, tc) at major-axis
// value ma (signed: negative on the -X, -Y and -Z faces).
void cube_direction(int face, int64_t sc, int64_t tc, int64_t ma, int64_t out[3]) {
  switch (face) {
    case 0: out[0] = ma, out[1] = -tc, out[2] = -sc; break;
    case 1: out[0] = ma, out[1] = -tc, out[2] = sc; break;
    case 2: out[0] = sc, out[1] = ma, out[2] = tc; break;
    case 3: out[0] = sc, out[1] = ma, out[2] = -tc; break;
    case 4: out[0] = sc, out[1] = -tc, out[2] = ma; break;
    default: out[0] = -sc, out[1] = -tc, out[2] = ma; break;
  }
}
// Texel (i, j) of face `face` at size n, with one index possibly a step
// outside: the texel of the neighbouring face there, found in doubled
// integer units (a texel centre is 2i + 1 - n from the face centre).
// Returns false for a corner (both outside), which has no texel.
bool cube_texel(int face, int32_t i, int32_t j, int32_t n, int* out_face, int32_t* oi, int32_t* oj) {
  const bool in_i = i >= 0 && i < n, in_j = j >= 0 && j < n;
  if (in_i && in_j) {
    *out_face = face, *oi = i, *oj = j;
    return true;
  }
  if (!in_i && !in_j) return false;
  int64_t dir[3];
  const int64_t ma = (face & 1) ? -int64_t(n) : int64_t(n);
  cube_direction(face, 2 * int64_t(i) + 1 - n, 2 * int64_t(j) + 1 - n, ma, dir);
  int64_t a[3] = {dir[0] < 0 ? -dir[0] : dir[0], dir[1] < 0 ? -dir[1] : dir[1], dir[2] < 0 ? -dir[2] : dir[2]};
  int f;
  int64_t sc, tc, m;
  if (a[0] > a[1] && a[0] > a[2]) {
    f = dir[0] >= 0 ? 0 : 1;
    sc = f == 0 ? -dir[2] : dir[2], tc = -dir[1], m = a[0];
  } else if (a[1] > a[2]) {
    f = dir[1] >= 0 ? 2 : 3;
    sc = dir[0], tc = f == 2 ? dir[2] : -dir[2], m = a[1];
  } else {
    f = dir[2] >= 0 ? 4 : 5;
    sc = f == 4 ? dir[0] : -dir[0], tc = -dir[1], m = a[2];
  }
  // index = floor((c + m) * n / (2 m)), c in [-m, m].
  auto idx = [&](int64_t cc) {
    const int64_t k = ((cc + m) * n) / (2 * m);
    return int32_t(std::clamp<int64_t>(k, 0, n - 1));
  };
  *out_face = f, *oi = idx(sc), *oj = idx(tc);
  return true;
}

template <Format F>
void cube_texel_value(const Ctx& c, int level, int face, int32_t i, int32_t j, float ref, float out[4]) {
  const uint8_t* p = c.base + size_t(face) * size_t(c.layer_bytes) + size_t(c.offset[level]) +
                     (size_t(j) * size_t(c.width[level]) + size_t(i)) * kBpp<F>;
  fetch_scalar<F>(p, out, c.keyed, c.key);
  if constexpr (kIsDepth<F>) {
    if (c.compare) out[0] = compare_holds(c.s->compare, ref, out[0]) ? 1.0f : 0.0f;
  }
}

// One cube level at face coordinates (s, t) in [0, 1].
template <Format F>
void cube_level(Ctx& c, int level, int face, float s, float t, bool lin, float ref, float out[4]) {
  const int32_t n = c.width[level];
  const float x = std::clamp(s * float(n), 0.0f, float(n)), y = std::clamp(t * float(n), 0.0f, float(n));
  if (!lin) {
    const int32_t i = std::min(int32_t(std::floor(x)), n - 1), j = std::min(int32_t(std::floor(y)), n - 1);
    cube_texel_value<F>(c, level, face, i, j, ref, out);
    c.texels += 1;
    return;
  }
  const float xs = x - 0.5f, ys = y - 0.5f;
  const float fx = std::floor(xs), fy = std::floor(ys);
  const float a = xs - fx, b = ys - fy;
  const int32_t i0 = int32_t(fx), j0 = int32_t(fy);
  float tex[4][4];
  bool have[4];
  const int32_t ti[4] = {i0, i0 + 1, i0, i0 + 1}, tj[4] = {j0, j0, j0 + 1, j0 + 1};
  for (int k = 0; k < 4; ++k) {
    int f;
    int32_t ii, jj;
    have[k] = cube_texel(face, ti[k], tj[k], n, &f, &ii, &jj);
    if (have[k]) cube_texel_value<F>(c, level, f, ii, jj, ref, tex[k]);
  }
  // A corner: the missing texel is the mean of the three that exist.
  for (int k = 0; k < 4; ++k) {
    if (have[k]) continue;
    for (int ch = 0; ch < 4; ++ch) {
      float sum = 0.0f;
      for (int m = 0; m < 4; ++m)
        if (m != k) sum += tex[m][ch];
      tex[k][ch] = sum * (1.0f / 3.0f);
    }
  }
  c.texels += 4;
  const float na = 1.0f - a, nb = 1.0f - b;
  for (int ch = 0; ch < 4; ++ch) {
    const float top = tex[0][ch] * na + tex[1][ch] * a;
    const float bottom = tex[2][ch] * na + tex[3][ch] * a;
    out[ch] = top * nb + bottom * b;
  }
}

// The scalar twin of the shading language's log2, one lane through the SIMD
// one.
float log2_scalar(float x) {
  HWY_ALIGN float v[16];
  const D d;
  hn::Store(sl::log2(sl::Float<D>(hn::Set(d, x))).v, d, v);
  return v[0];
}

template <Format F>
void sample_cube(Ctx& c, const SampleArgs& a, size_t first, float* out) {
  const D d;
  const size_t n = hn::Lanes(d);
  const SamplerDesc& s = *c.s;
  HWY_ALIGN float dx[3][16], dy[3][16];
  // Direction derivatives: the quad's, or the given gradients.
  for (int k = 0; k < 3; ++k) {
    if (a.op == SampleOp::kGrad) {
      hn::Store(hn::LoadU(d, a.grad[k] + first), d, dx[k]);
      hn::Store(hn::LoadU(d, a.grad[3 + k] + first), d, dy[k]);
    } else {
      const VF v = hn::LoadU(d, a.coord[k] + first);
      hn::Store(dfdx(v), d, dx[k]);
      hn::Store(dfdy(v), d, dy[k]);
    }
  }
  const int32_t size = c.width[0];
  for (size_t lane = 0; lane < n; ++lane) {
    const size_t i = first + lane;
    float dir[3];
    for (int k = 0; k < 3; ++k) {
      dir[k] = a.coord[k][i];
      if (!std::isfinite(dir[k])) dir[k] = 0.0f;
    }
    if (dir[0] == 0.0f && dir[1] == 0.0f && dir[2] == 0.0f) dir[2] = 1.0f;
    const CubeFace cf = cube_face(dir[0], dir[1], dir[2]);
    const float am = std::fabs(cf.ma);
    const float fs = 0.5f * (cf.sc / am + 1.0f), ft = 0.5f * (cf.tc / am + 1.0f);
    float res[4] = {0, 0, 0, 1};
    const float ref = a.compare && a.reference != nullptr
                          ? (kUnormDepth<F> ? std::clamp(a.reference[i], 0.0f, 1.0f) : a.reference[i])
                          : 0.0f;
    if (a.op == SampleOp::kGather) {
      // Gather on a cube: the 2 x 2 footprint of level 0 (edges included).
      const float x = std::clamp(fs * float(size), 0.0f, float(size)) - 0.5f;
      const float y = std::clamp(ft * float(size), 0.0f, float(size)) - 0.5f;
      const int32_t i0 = int32_t(std::floor(x)), j0 = int32_t(std::floor(y));
      const int32_t ti[4] = {i0, i0 + 1, i0 + 1, i0}, tj[4] = {j0 + 1, j0 + 1, j0, j0};
      float vals[4] = {};
      bool have[4];
      for (int k = 0; k < 4; ++k) {
        int f;
        int32_t ii, jj;
        float t4[4];
        have[k] = cube_texel(cf.face, ti[k], tj[k], size, &f, &ii, &jj);
        if (have[k]) {
          cube_texel_value<F>(c, 0, f, ii, jj, ref, t4);
          vals[k] = t4[c.compare ? 0 : a.component & 3];
        }
      }
      for (int k = 0; k < 4; ++k) {
        if (have[k]) continue;
        float sum = 0.0f;
        for (int m = 0; m < 4; ++m)
          if (m != k) sum += vals[m];
        vals[k] = sum * (1.0f / 3.0f);
      }
      for (int k = 0; k < 4; ++k) out[k * a.lanes + i] = vals[k];
      continue;
    }
    float lambda;
    if (a.op == SampleOp::kLod) {
      lambda = a.lod[i];
    } else {
      // d(s)/dx = 0.5 (dsc |ma| - sc d|ma|) / ma^2, and so on (Vulkan's
      // cube map derivatives), in face texels.
      auto face_d = [&](const float* dd, float out2[2]) {
        const CubeFace g = cube_face(dir[0], dir[1], dir[2]);
        float dsc, dtc, dma;
        switch (g.face) {
          case 0: dsc = -dd[2], dtc = -dd[1], dma = dd[0]; break;
          case 1: dsc = dd[2], dtc = -dd[1], dma = dd[0]; break;
          case 2: dsc = dd[0], dtc = dd[2], dma = dd[1]; break;
          case 3: dsc = dd[0], dtc = -dd[2], dma = dd[1]; break;
          case 4: dsc = dd[0], dtc = -dd[1], dma = dd[2]; break;
          default: dsc = -dd[0], dtc = -dd[1], dma = dd[2]; break;
        }
        const float dam = g.ma < 0 ? -dma : dma;
        const float m2 = g.ma * g.ma;
        out2[0] = 0.5f * (dsc * am - g.sc * dam) / m2 * float(size);
        out2[1] = 0.5f * (dtc * am - g.tc * dam) / m2 * float(size);
      };
      const float ddx[3] = {dx[0][lane], dx[1][lane], dx[2][lane]};
      const float ddy[3] = {dy[0][lane], dy[1][lane], dy[2][lane]};
      float gx[2], gy[2];
      face_d(ddx, gx);
      face_d(ddy, gy);
      const float rx2 = gx[0] * gx[0] + gx[1] * gx[1], ry2 = gy[0] * gy[0] + gy[1] * gy[1];
      lambda = 0.5f * log2_scalar(std::max(rx2, ry2));
      if (a.op == SampleOp::kBias) lambda += 0.0f;  // the bias joins below
    }
    float bias = a.op == SampleOp::kBias ? a.lod[i] : 0.0f;
    bias = std::clamp(s.lod_bias + bias, -16.0f, 16.0f);
    lambda = lambda + bias;
    if (std::isnan(lambda)) lambda = s.min_lod;
    lambda = std::clamp(std::clamp(lambda, s.min_lod, s.max_lod), -64.0f, 64.0f);
    const bool mag = lambda <= 0.0f;
    const bool lin = (mag ? s.mag_filter : s.min_filter) == Filter::kLinear;
    int hi = 0, lo = 0;
    float delta = 0.0f;
    if (s.mipmap_mode != MipmapMode::kNone && c.last_level > 0) {
      const float l = std::max(lambda, 0.0f);
      if (s.mipmap_mode == MipmapMode::kNearest) {
        hi = lo = std::clamp(int(std::ceil(l + 0.5f) - 1.0f), 0, c.last_level);
      } else {
        const float fl = std::floor(l);
        hi = std::min(int(fl), c.last_level);
        lo = std::min(hi + 1, c.last_level);
        delta = hi == c.last_level ? 0.0f : l - fl;
      }
    }
    cube_level<F>(c, hi, cf.face, fs, ft, lin, ref, res);
    if (delta != 0.0f) {
      float r2[4];
      cube_level<F>(c, lo, cf.face, fs, ft, lin, ref, r2);
      for (int k = 0; k < 4; ++k) res[k] = res[k] * (1.0f - delta) + r2[k] * delta;
    }
    if constexpr (kIsDepth<F>) res[1] = res[2] = 0.0f, res[3] = 1.0f;
    for (int k = 0; k < 4; ++k) out[k * a.lanes + i] = res[k];
  }
}

}  // namespace tessera::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // TESSERA_TEXTURE_CUBE_MAP_INL_HPP_
