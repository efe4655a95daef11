// The sampler properties (see sampler_properties.hpp). Each builds its
// textures with ref_make_texture and ref_store_texel, asks the sampler
// under test, and states its expectation from the specification's rules
// directly (texel values come from ref_texel, the decoding alone), so that
// the reference sampler is checked by them too.
#include "support/sampler_properties.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "support/rng.hpp"

namespace tessera::test {
namespace {

using Rgba = std::array<double, 4>;

constexpr Format kColorFormats[] = {Format::kR8_UNORM,    Format::kRG8_UNORM,    Format::kRGBA8_UNORM,
                                    Format::kBGRA8_UNORM, Format::kRGBA8_SRGB,   Format::kRGB565_UNORM,
                                    Format::kRGBA16_FLOAT, Format::kRGBA32_FLOAT};
constexpr Format kDepthFormats[] = {Format::kD16_UNORM, Format::kD24_UNORM_S8_UINT, Format::kD32_FLOAT,
                                    Format::kD32_FLOAT_S8_UINT};
constexpr AddressMode kAddressModes[] = {AddressMode::kRepeat, AddressMode::kMirroredRepeat,
                                         AddressMode::kClampToEdge, AddressMode::kClampToBorder,
                                         AddressMode::kMirrorClampToEdge};
constexpr Compare kCompares[] = {Compare::kNever,   Compare::kLess,     Compare::kEqual,
                                 Compare::kLessEqual, Compare::kGreater, Compare::kNotEqual,
                                 Compare::kGreaterEqual, Compare::kAlways};

const char* name(Filter f) { return f == Filter::kNearest ? "nearest" : "linear"; }
const char* name(MipmapMode m) {
  return m == MipmapMode::kNone ? "none" : m == MipmapMode::kNearest ? "nearest" : "linear";
}
const char* name(AddressMode m) {
  switch (m) {
    case AddressMode::kRepeat: return "repeat";
    case AddressMode::kMirroredRepeat: return "mirrored-repeat";
    case AddressMode::kClampToEdge: return "clamp-to-edge";
    case AddressMode::kClampToBorder: return "clamp-to-border";
    case AddressMode::kMirrorClampToEdge: return "mirror-clamp-to-edge";
  }
  return "?";
}
const char* name(RefOp op) {
  switch (op) {
    case RefOp::kGrad: return "grad";
    case RefOp::kLod: return "lod";
    case RefOp::kBias: return "bias";
    case RefOp::kGather: return "gather";
    case RefOp::kFetch: return "fetch";
  }
  return "?";
}

std::string str(const Rgba& v) {
  std::ostringstream s;
  s.precision(9);
  s << "(" << v[0] << ", " << v[1] << ", " << v[2] << ", " << v[3] << ")";
  return s.str();
}

// One line naming everything a failure depends on.
std::string describe(const RefTexture& tex, const SamplerDesc& s, const RefQuery& q) {
  std::ostringstream o;
  o.precision(9);
  o << to_string(tex.format) << (tex.type == TextureType::kCube ? " cube " : " ") << tex.width << "x"
    << tex.height << " layers " << tex.layers << " levels " << tex.levels << "; mag " << name(s.mag_filter)
    << " min " << name(s.min_filter) << " mip " << name(s.mipmap_mode) << " address " << name(s.address_u)
    << "/" << name(s.address_v) << " aniso " << s.max_anisotropy;
  if (s.compare_enable) o << " compare " << int(s.compare);
  o << "; " << name(q.op) << " coord (" << q.coord[0] << ", " << q.coord[1] << ", " << q.coord[2] << ")";
  if (q.op == RefOp::kGrad || q.op == RefOp::kBias) {
    o << " ddx (" << q.ddx[0] << ", " << q.ddx[1] << ", " << q.ddx[2] << ") ddy (" << q.ddy[0] << ", "
      << q.ddy[1] << ", " << q.ddy[2] << ")";
  }
  if (q.op == RefOp::kLod || q.op == RefOp::kBias) o << " lod " << q.lod;
  if (q.compare) o << " reference " << q.reference;
  return o.str();
}

bool close(double got, double want, double tolerance) {
  return std::abs(got - want) <= tolerance * std::max(1.0, std::abs(want));
}
bool close(const Rgba& got, const Rgba& want, double tolerance) {
  for (size_t c = 0; c < 4; ++c) {
    if (!close(got[c], want[c], tolerance)) return false;
  }
  return true;
}

// Collects a property's failures: the count, and the first few in full.
class Failures {
 public:
  explicit Failures(std::string property) : property_(std::move(property)) {}
  void seed(uint64_t s) {
    seeded_ = true;
    seed_ = s;
  }
  void add(const std::string& what) {
    if (++count_ <= 8) list_ << "\n  " << what;
  }
  // Checks got against want for one query.
  void expect(const RefTexture& tex, const SamplerDesc& s, const RefQuery& q, const Rgba& got, const Rgba& want,
              double tolerance) {
    if (!close(got, want, tolerance)) add(describe(tex, s, q) + ": got " + str(got) + ", want " + str(want));
  }
  ::testing::AssertionResult result() const {
    if (count_ == 0) return ::testing::AssertionSuccess();
    auto r = ::testing::AssertionFailure();
    r << property_ << ": " << count_ << " failures";
    if (seeded_) r << " (seed " << seed_ << ")";
    return r << list_.str();
  }

 private:
  std::string property_;
  bool seeded_ = false;
  uint64_t seed_ = 0;
  int count_ = 0;
  std::ostringstream list_;
};

// Random texels over every level and layer: [0, 1] for UNORM and depth,
// [-4, 4] for float colour formats.
void fill_random(RefTexture& tex, Rng& rng) {
  const bool wide = is_float_format(tex.format);
  for (uint32_t d = 0; d < tex.levels; ++d) {
    for (uint32_t l = 0; l < tex.layers; ++l) {
      for (uint32_t y = 0; y < mip_extent(tex.height, d); ++y) {
        for (uint32_t x = 0; x < mip_extent(tex.width, d); ++x) {
          Rgba v;
          for (double& c : v) c = wide ? rng.uniform(-4, 4) : rng.uniform(0, 1);
          ref_store_texel(tex, d, l, int32_t(x), int32_t(y), v);
        }
      }
    }
  }
}

void fill_constant(RefTexture& tex, uint32_t level, uint32_t layer, const Rgba& v) {
  for (uint32_t y = 0; y < mip_extent(tex.height, level); ++y) {
    for (uint32_t x = 0; x < mip_extent(tex.width, level); ++x) {
      ref_store_texel(tex, level, layer, int32_t(x), int32_t(y), v);
    }
  }
}

// The address modes once more, from the specification's "Wrapping
// Operation" table, so the address property does not lean on the
// reference's copy. -1: the border.
int64_t wrapped(int64_t i, int64_t n, AddressMode mode) {
  const int64_t r = ((i % n) + n) % n, m = ((i % (2 * n)) + 2 * n) % (2 * n);
  switch (mode) {
    case AddressMode::kRepeat: return r;
    case AddressMode::kMirroredRepeat: return m < n ? m : 2 * n - 1 - m;
    case AddressMode::kClampToEdge: return std::clamp<int64_t>(i, 0, n - 1);
    case AddressMode::kClampToBorder: return i < 0 || i >= n ? -1 : i;
    case AddressMode::kMirrorClampToEdge: return std::min(i < 0 ? -(i + 1) : i, n - 1);
  }
  return -1;
}

}  // namespace

::testing::AssertionResult texel_centres_return_texels(const SampleFunc& sample, double tolerance,
                                                       uint64_t seed) {
  Failures failures("texel centres return texels");
  failures.seed(seed);
  Rng rng(seed);
  struct Shape {
    uint32_t w, h, layers;
  };
  const Shape shapes[] = {{1, 1, 1}, {3, 5, 1}, {17, 9, 1}, {64, 64, 1}, {5, 3, 3}};
  std::vector<Format> formats(std::begin(kColorFormats), std::end(kColorFormats));
  formats.insert(formats.end(), std::begin(kDepthFormats), std::end(kDepthFormats));
  for (Format format : formats) {
    for (const Shape& shape : shapes) {
      // The full chain, random throughout: a sample that wrongly minifies
      // reads another level's texels and fails.
      RefTexture tex = ref_make_texture(TextureType::k2D, format, shape.w, shape.h, shape.layers, 0);
      fill_random(tex, rng);
      for (Filter mag : {Filter::kNearest, Filter::kLinear}) {
        SamplerDesc s;
        s.mag_filter = mag;
        s.min_filter = mag == Filter::kNearest ? Filter::kLinear : Filter::kNearest;
        s.mipmap_mode = MipmapMode::kLinear;
        const uint32_t count = shape.w * shape.h;
        const uint32_t picks = count <= 300 ? count : 200;  // every texel of the small ones
        for (uint32_t layer = 0; layer < shape.layers; ++layer) {
          for (uint32_t n = 0; n < picks; ++n) {
            const uint32_t t = count <= 300 ? n : uint32_t(rng.range(0, int(count) - 1));
            const int32_t x = int32_t(t % shape.w), y = int32_t(t / shape.w);
            RefQuery q;
            q.coord[0] = (x + 0.5) / shape.w;
            q.coord[1] = (y + 0.5) / shape.h;
            q.coord[2] = layer + (n % 2 == 0 ? 0.0 : 0.3);  // rounds to the layer
            const Rgba want = ref_texel(tex, 0, layer, x, y);
            q.op = RefOp::kLod;
            for (double lod : {0.0, -1.0}) {
              q.lod = lod;
              failures.expect(tex, s, q, sample(tex, s, q), want, tolerance);
            }
            q.op = RefOp::kGrad;
            for (double scale : {0.0, 0.5}) {  // lambda: clamped up to min_lod 0, and -1
              q.ddx[0] = scale / shape.w;
              q.ddy[1] = scale / shape.h;
              failures.expect(tex, s, q, sample(tex, s, q), want, tolerance);
            }
          }
        }
      }
    }
  }
  return failures.result();
}

::testing::AssertionResult address_modes_exact_at_edges(const SampleFunc& sample, double tolerance) {
  Failures failures("address modes exact at the edges");
  const Rgba border = {-1, -2, -3, -4};
  for (uint32_t n : {5u, 4u}) {
    for (bool along_v : {false, true}) {
      // An n-texel strip along u (or v), texel i = (i + 1, 10 + i, 0.5 i, -i).
      RefTexture tex = ref_make_texture(TextureType::k2D, Format::kRGBA32_FLOAT, along_v ? 1 : n, along_v ? n : 1,
                                        1, 1);
      auto value = [&](int64_t i) -> Rgba {
        if (i < 0) return border;
        return {double(i + 1), double(10 + i), 0.5 * double(i), -double(i)};
      };
      for (uint32_t i = 0; i < n; ++i) {
        ref_store_texel(tex, 0, 0, along_v ? 0 : int32_t(i), along_v ? int32_t(i) : 0, value(i));
      }
      std::vector<double> coords = {0, 1, -1, 2, -0.3, 1.7, -2.15, 2.63};
      for (int k = -2 * int(n); k < 3 * int(n); ++k) coords.push_back((k + 0.5) / n);
      for (AddressMode mode : kAddressModes) {
        for (Filter filter : {Filter::kNearest, Filter::kLinear}) {
          SamplerDesc s;
          s.mag_filter = s.min_filter = filter;
          s.border_color = {float(border[0]), float(border[1]), float(border[2]), float(border[3])};
          // The other axis, one texel wide, is sampled at its centre; a
          // different mode there must not matter.
          const AddressMode other =
              mode == AddressMode::kClampToBorder ? AddressMode::kRepeat : AddressMode::kClampToBorder;
          s.address_u = along_v ? other : mode;
          s.address_v = along_v ? mode : other;
          for (double c : coords) {
            RefQuery q;
            q.op = RefOp::kLod;
            q.coord[along_v ? 1 : 0] = c;
            q.coord[along_v ? 0 : 1] = 0.5;
            // NEAREST: texel floor(c n); LINEAR: the two around c n - 1/2.
            Rgba want{};
            const double x = c * n;
            if (filter == Filter::kNearest) {
              want = value(wrapped(int64_t(std::floor(x)), n, mode));
            } else {
              const int64_t i0 = int64_t(std::floor(x - 0.5));
              const double a = x - 0.5 - double(i0);
              const Rgba t0 = value(wrapped(i0, n, mode)), t1 = value(wrapped(i0 + 1, n, mode));
              for (size_t ch = 0; ch < 4; ++ch) want[ch] = (1 - a) * t0[ch] + a * t1[ch];
            }
            failures.expect(tex, s, q, sample(tex, s, q), want, tolerance);
          }
        }
      }
    }
  }
  return failures.result();
}

::testing::AssertionResult lod_monotone_in_scale(const SampleFunc& sample, double tolerance, uint64_t seed) {
  Failures failures("LOD monotone in the footprint's scale");
  failures.seed(seed);
  Rng rng(seed);
  constexpr uint32_t kSize = 64;
  RefTexture tex = ref_make_texture(TextureType::k2D, Format::kRGBA32_FLOAT, kSize, kSize, 1, 0);
  const double last = tex.levels - 1;
  for (uint32_t d = 0; d < tex.levels; ++d) fill_constant(tex, d, 0, {double(d), double(d), double(d), 1});

  // A run of samples whose footprint (or bias) only grows.
  auto check_run = [&](const SamplerDesc& s, const std::vector<RefQuery>& run) {
    double previous = -1;
    const RefQuery* previous_q = nullptr;
    for (const RefQuery& q : run) {
      const double v = sample(tex, s, q)[0];
      if (previous_q && v < previous - tolerance * std::max(1.0, previous)) {
        std::ostringstream o;
        o << describe(tex, s, q) << ": level value " << v << " after " << previous << " at "
          << describe(tex, s, *previous_q);
        failures.add(o.str());
      }
      previous = v;
      previous_q = &q;
    }
    const double first = sample(tex, s, run.front())[0], end = sample(tex, s, run.back())[0];
    const double want_end = s.mipmap_mode == MipmapMode::kNone ? 0 : last;
    if (!close(first, 0, tolerance)) failures.add(describe(tex, s, run.front()) + ": does not start at level 0");
    if (!close(end, want_end, tolerance)) {
      failures.add(describe(tex, s, run.back()) + ": ends at " + std::to_string(end) + ", not " +
                   std::to_string(want_end));
    }
  };

  for (MipmapMode mip : {MipmapMode::kNone, MipmapMode::kNearest, MipmapMode::kLinear}) {
    for (Filter filter : {Filter::kNearest, Filter::kLinear}) {
      for (float aniso : {1.0f, 4.0f}) {
        SamplerDesc s;
        s.mag_filter = s.min_filter = filter;
        s.mipmap_mode = mip;
        s.max_anisotropy = aniso;
        for (double ratio : {1.0, 3.0}) {
          for (int trial = 0; trial < 3; ++trial) {
            const double angle = rng.uniform(0, 2 * 3.14159265358979323846);
            const double cs = std::cos(angle), sn = std::sin(angle);
            const double u = rng.uniform(0, 1), v = rng.uniform(0, 1);
            // Scale 1.1^k texels per pixel, k = -20 .. 80: lambda from
            // about -2.8 to 11, past the last level (6).
            std::vector<RefQuery> run;
            for (int k = -20; k <= 80; ++k) {
              const double texels = std::pow(1.1, k) / kSize;
              RefQuery q;
              q.coord[0] = u;
              q.coord[1] = v;
              q.ddx[0] = texels * cs;
              q.ddx[1] = texels * sn;
              q.ddy[0] = -texels * ratio * sn;
              q.ddy[1] = texels * ratio * cs;
              run.push_back(q);
            }
            check_run(s, run);
            // The shader's bias from -4 to 10 on a one-texel footprint.
            std::vector<RefQuery> biased;
            for (int k = 0; k <= 56; ++k) {
              RefQuery q = run[20];
              q.op = RefOp::kBias;
              q.lod = -4 + 0.25 * k;
              biased.push_back(q);
            }
            check_run(s, biased);
          }
        }
      }
    }
  }
  return failures.result();
}

::testing::AssertionResult odd_mip_levels_exact(const SampleFunc& sample, double tolerance) {
  Failures failures("odd mip level sizes");
  RefTexture tex = ref_make_texture(TextureType::k2D, Format::kRGBA32_FLOAT, 7, 5, 1, 0);
  if (tex.levels != 3) failures.add("a 7x5 texture's full chain has " + std::to_string(tex.levels) + " levels");
  Rng rng(75);
  fill_random(tex, rng);
  for (Filter filter : {Filter::kNearest, Filter::kLinear}) {
    for (MipmapMode mip : {MipmapMode::kNearest, MipmapMode::kLinear}) {
      SamplerDesc s;
      s.mag_filter = s.min_filter = filter;
      s.mipmap_mode = mip;
      for (uint32_t d = 0; d < tex.levels + 2; ++d) {
        const uint32_t level = std::min(d, tex.levels - 1);  // beyond the chain: the last level
        const uint32_t w = mip_extent(tex.width, level), h = mip_extent(tex.height, level);
        for (uint32_t y = 0; y < h; ++y) {
          for (uint32_t x = 0; x < w; ++x) {
            RefQuery q;
            q.coord[0] = (x + 0.5) / w;
            q.coord[1] = (y + 0.5) / h;
            const Rgba want = ref_texel(tex, level, 0, int32_t(x), int32_t(y));
            q.op = RefOp::kLod;
            q.lod = d;
            failures.expect(tex, s, q, sample(tex, s, q), want, tolerance);
            // The same LOD from a footprint 2^d level-0 texels wide.
            q.op = RefOp::kGrad;
            q.ddx[0] = std::ldexp(1.0, int(d)) / tex.width;
            q.ddy[1] = std::ldexp(1.0, int(d)) / tex.height;
            failures.expect(tex, s, q, sample(tex, s, q), want, tolerance);
          }
        }
      }
    }
  }
  return failures.result();
}

::testing::AssertionResult cube_edges_and_corners_blend(const SampleFunc& sample, double tolerance) {
  Failures failures("cube edges and corners blend the faces");
  auto face_color = [](uint32_t f) -> Rgba { return {double(f + 1), double((3 * f) % 6), 7.0 - f, 0.5 * f}; };
  // The face a unit axis direction (axis a, sign sg) looks at: +X, -X, ...
  auto face_of = [](int a, double sg) { return uint32_t(2 * a + (sg < 0 ? 1 : 0)); };
  for (uint32_t n : {4u, 3u, 1u}) {
    RefTexture tex = ref_make_texture(TextureType::kCube, Format::kRGBA32_FLOAT, n, n, 6, 0);
    for (uint32_t d = 0; d < tex.levels; ++d) {
      for (uint32_t f = 0; f < 6; ++f) fill_constant(tex, d, f, face_color(f));
    }
    for (Filter filter : {Filter::kNearest, Filter::kLinear}) {
      SamplerDesc s;
      s.mag_filter = s.min_filter = filter;
      s.mipmap_mode = MipmapMode::kNearest;
      for (uint32_t level = 0; level < tex.levels; ++level) {
        RefQuery q;
        q.op = RefOp::kLod;
        q.lod = level;
        auto check = [&](double x, double y, double z, const Rgba& want) {
          q.coord[0] = x;
          q.coord[1] = y;
          q.coord[2] = z;
          failures.expect(tex, s, q, sample(tex, s, q), want, tolerance);
        };
        auto mean = [](std::initializer_list<Rgba> colors) {
          Rgba m{};
          for (const Rgba& c : colors) {
            for (size_t ch = 0; ch < 4; ++ch) m[ch] += c[ch] / double(colors.size());
          }
          return m;
        };
        for (int a = 0; a < 3; ++a) {
          for (double sg : {1.0, -1.0}) {
            double dir[3] = {};
            dir[a] = sg;
            check(dir[0], dir[1], dir[2], face_color(face_of(a, sg)));
          }
        }
        // Edges and corners: the nearest filter's face there is a tie the
        // specification leaves open, so only LINEAR is checked.
        if (filter == Filter::kNearest) continue;
        const double e = 1 / std::sqrt(2.0), c = 1 / std::sqrt(3.0);
        for (int a = 0; a < 3; ++a) {
          for (int b = a + 1; b < 3; ++b) {
            for (double sa : {1.0, -1.0}) {
              for (double sb : {1.0, -1.0}) {
                double dir[3] = {};
                dir[a] = sa * e;
                dir[b] = sb * e;
                check(dir[0], dir[1], dir[2], mean({face_color(face_of(a, sa)), face_color(face_of(b, sb))}));
              }
            }
          }
        }
        for (double sx : {1.0, -1.0}) {
          for (double sy : {1.0, -1.0}) {
            for (double sz : {1.0, -1.0}) {
              check(sx * c, sy * c, sz * c,
                    mean({face_color(face_of(0, sx)), face_color(face_of(1, sy)), face_color(face_of(2, sz))}));
            }
          }
        }
      }
    }
  }
  return failures.result();
}

::testing::AssertionResult compare_gives_fraction_passing(const SampleFunc& sample, double tolerance,
                                                          uint64_t seed) {
  Failures failures("compare sampling gives the fraction passing");
  failures.seed(seed);
  Rng rng(seed);
  auto passes = [](Compare op, double r, double d) {
    switch (op) {
      case Compare::kNever: return false;
      case Compare::kLess: return r < d;
      case Compare::kEqual: return r == d;
      case Compare::kLessEqual: return r <= d;
      case Compare::kGreater: return r > d;
      case Compare::kNotEqual: return r != d;
      case Compare::kGreaterEqual: return r >= d;
      case Compare::kAlways: return true;
    }
    return false;
  };
  for (Format format : kDepthFormats) {
    const bool unorm = format == Format::kD16_UNORM || format == Format::kD24_UNORM_S8_UINT;
    for (uint32_t w : {4u, 5u}) {
      const uint32_t h = w == 4 ? 4 : 3;
      RefTexture tex = ref_make_texture(TextureType::k2D, format, w, h, 1, 1);
      fill_random(tex, rng);
      // The range's ends, exact in every format, for the clamp checks.
      ref_store_texel(tex, 0, 0, 0, 0, {1, 0, 0, 1});
      ref_store_texel(tex, 0, 0, 1, 0, {0, 0, 0, 1});
      auto depth = [&](uint32_t x, uint32_t y) { return ref_texel(tex, 0, 0, int32_t(x), int32_t(y))[0]; };
      for (Compare op : kCompares) {
        for (Filter filter : {Filter::kNearest, Filter::kLinear}) {
          SamplerDesc s;
          s.mag_filter = s.min_filter = filter;
          s.address_u = s.address_v = AddressMode::kClampToEdge;
          s.compare_enable = true;
          s.compare = op;
          for (uint32_t j = 0; j + 1 < h; ++j) {
            for (uint32_t i = 0; i + 1 < w; ++i) {
              // The texels a sample sees: NEAREST at texel (i, j)'s centre,
              // LINEAR at the corner it shares with (i + 1, j + 1).
              std::vector<double> seen = {depth(i, j)};
              if (filter == Filter::kLinear) seen = {depth(i, j), depth(i + 1, j), depth(i, j + 1), depth(i + 1, j + 1)};
              // References: random ones clear of every depth seen, the
              // out-of-range ones, and (D32F, exact there) a tie.
              std::vector<double> refs = {-0.5, 1.5};
              for (int k = 0; k < 4; ++k) {
                const double r = rng.uniform(0, 1);
                bool clear = true;
                for (double dv : seen) clear = clear && std::abs(dv - r) > 1e-3;
                if (clear) refs.push_back(r);
              }
              if (!unorm) refs.push_back(seen.back());
              for (double r : refs) {
                RefQuery q;
                q.op = RefOp::kLod;
                q.compare = true;
                q.reference = r;
                const double off = filter == Filter::kLinear ? 1.0 : 0.5;
                q.coord[0] = (i + off) / w;
                q.coord[1] = (j + off) / h;
                const double rc = unorm ? std::clamp(r, 0.0, 1.0) : r;
                double pass = 0;
                for (double dv : seen) pass += passes(op, rc, dv) ? 1.0 / double(seen.size()) : 0.0;
                failures.expect(tex, s, q, sample(tex, s, q), {pass, 0, 0, 1}, tolerance);
              }
            }
          }
        }
      }
    }
  }
  return failures.result();
}

}  // namespace tessera::test
