// Environment lighting for image-based lighting (IBL): high-dynamic-range
// images from .hdr and .exr files, a procedural daylight sky with its sun,
// and what a PBR shader reads from them, computed on the CPU: a GGX
// prefiltered specular map (octahedral, one level per roughness), the
// diffuse irradiance as order-2 spherical harmonics, and the split-sum
// environment BRDF table. The image loaders live in the present library
// (src/present/hdr_image.cpp), the rest in the scene library
// (src/scene/environment.cpp, the sky in src/scene/sky.cpp); the scene
// renderer calls prefilter_sky or prefilter_equirect once at start-up and
// upload() for its shaders.
//
// Every result is the same bits on every machine and every run: the sample
// points are Hammersley's, and the only transcendental functions are the
// project's own (tessera::sin/cos, scene::acos/atan2, and exp and log2
// built from + - * / inside environment.cpp and sky.cpp).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "tessera/math.hpp"
#include "tessera/result.hpp"
#include "tessera/types.hpp"

namespace tessera {

class Device;

// A linear-light float image, RGBA, rows top to bottom, tightly packed
// (4 floats a pixel).
struct ImageF {
  uint32_t width = 0, height = 0;
  std::vector<float> pixels;
};

// Reads a high-dynamic-range image, chosen by its first bytes, not its name:
// - Radiance .hdr ("#?" then the program name, e.g. "#?RADIANCE" or
//   "#?RGBE"): FORMAT=32-bit_rle_rgbe (or no FORMAT line), scanlines flat or
//   in the adaptive run-length encoding, decoded by our own code. Only the
//   standard "-Y N +X M" orientation (rows top to bottom, N rows of M
//   pixels) is taken; every other one, XYZE pixels and the 1991 "old"
//   run-length pixels (read as the flat pixels they look like, as stb_image
//   does) are not supported. A texel (r, g, b, e) is (c + 0.5) * 2^(e - 136)
//   for each of r, g, b, and 0 for e = 0 (Radiance's colr_color). EXPOSURE
//   lines are ignored: the texels are the file's values.
// - OpenEXR (magic 76 2F 31 01) through Debian's tinyexr: single-part
//   scanline images, any compression tinyexr decodes (none, RLE, ZIPS, ZIP,
//   PIZ), half, float or uint channels R, G, B and optionally A, or a lone
//   Y (grey), without subsampling. Tiled, multi-part and deep files are
//   refused. The data window is the image.
// RGB images get alpha 1. NaN, infinite and negative texels (EXR can hold
// them) are replaced by 0, in every channel, alpha included. At most
// kMaxTextureSize pixels a side and 2^27 pixels in all (16384 x 8192: 2 GiB
// as floats); an .hdr whose bytes could not hold its scanlines is refused
// before its pixels are allocated. A truncated or corrupt file is an Error
// naming the file (kMalformed, kUnsupported or kIo), never a partial image.
Result<ImageF> load_hdr_image(const std::string& path);
// The same from bytes in memory; `name` stands for them in messages.
Result<ImageF> decode_hdr_image(std::span<const std::byte> bytes, const std::string& name);

}  // namespace tessera

namespace tessera::scene {

// Directions to 2D texture coordinates: the octahedral map (Engelhardt and
// Dachsbacher 2008, Cigolle et al. 2014), with +Y (glTF's up) at the centre
// of the square. For dir = (x, y, z) of any length > 0, s = |x| + |y| + |z|:
//   (px, pz) = (x / s, z / s)                                   if y >= 0
//   (px, pz) = ((1 - |z| / s) sgn(x), (1 - |x| / s) sgn(z))     if y < 0
//   uv = (0.5 px + 0.5, 0.5 pz + 0.5)
// where sgn(t) = +1 for t >= 0 (-0.0 included), else -1. So u grows with
// +X and v (rows top to bottom) with +Z; the upper hemisphere is the
// diamond |px| + |pz| <= 1, the horizon its edges, +-X at the middles of
// the left and right sides, +-Z at the top and bottom middles, and -Y all
// four corners. Decoding: (px, pz) = 2 uv - 1, y = 1 - |px| - |pz|, and for
// y < 0, (px, pz) = ((1 - |pz|) sgn(px), (1 - |px|) sgn(pz)); the result
// is (px, y, pz) normalized. Only abs, +, -, *, / and selects.
//
// The map is continuous inside the square; its outer edges fold: (0, v)
// and (0, 1 - v) are the same direction, and likewise (1, v), (u, 0), (u, 1)
// (they are the four half-meridians of the lower hemisphere in the planes
// x = 0 and z = 0). A texel just outside column 0 is column 0 of the
// mirrored row (n - 1 - j), and so on: prefiltering reads across the folds
// that way. A shader sampling these maps with clamp-to-edge reads, within
// half a texel of the square's outer edge (directions within half a texel
// of those half-meridians, all below the horizon), the edge texel instead
// of its mirror across the fold; what remains is that much blur error there.
// Inside the square the map is continuous but not smooth across the axes
// px = 0 and pz = 0 (the meridians x = 0 and z = 0, where |x| and |z| of
// s change sign): bilinear filtering, which is linear between texel
// centres half a texel either side, cannot follow the crease there and
// leaves a ridge about a texel wide along those meridians, as large as
// the radiance's gradient across them is steep. Lighting, which reads the
// map blurred by roughness, hardly shows it; the scene renderer draws the
// built-in sky's background from its closed form instead.
Vec2f octahedral_encode(Vec3f dir);
Vec3f octahedral_decode(Vec2f uv);  // a unit vector

// A built-in procedural daylight sky, so glTF models look right with no
// environment file: a zenith-to-horizon gradient, a bright band at the
// horizon, a glow around the sun (two lobes, the aureole and a wider haze),
// and below the horizon a ground of fixed albedo lit by the sky and the sun.
// The sun's disk is not in the sky's radiance: the renderer adds it as a
// directional light (sky_sun), so it casts shadows.
struct SkyDesc {
  // Towards the sun; normalized where used (a zero vector means straight
  // up). The default is 40 degrees above the horizon, from the front-right
  // of glTF's default view: azimuth halfway between +X and +Z.
  Vec3f sun_direction{0.5416752f, 0.6427876f, 0.5416752f};
  // Haze, as in Preetham's model: 2 is a very clear sky, 3 a clear one, 6
  // hazy, 10 the most it takes (clamped to [1.5, 10]). Haze whitens the sky,
  // widens the sun's glow and reddens and dims the sun.
  float turbidity = 3.0f;
  float ground_albedo = 0.2f;  // of the ground below the horizon, clamped to [0, 1]
  // Scales the sky and the sun alike; NaN or negative is taken as 0.
  float intensity = 1.0f;
};

// Units: with the defaults, a white Lambert surface facing up under the sky
// and the sun has an outgoing radiance of about 1.2 (luminance; 1.0-1.5),
// so exposure 1 with an ACES tone map gives a well-exposed image. About
// three quarters of that is the sun's. The sky falls off as the sun nears
// the horizon, and the sun's light reddens and fades with its air mass.

// Sky radiance (linear RGB) towards dir (normalized here; zero: up).
// Continuous everywhere: the horizon blends into the ground over 2 degrees.
Vec3f sky_radiance(const SkyDesc& sky, Vec3f dir);

struct SunLight {
  Vec3f direction;  // unit, towards the sun
  // Irradiance on a plane facing the sun (lux-like units): color *
  // max(n.l, 0) / pi is the outgoing radiance of a white Lambert surface.
  // 0 once the sun is below the horizon.
  Vec3f color;
};
SunLight sky_sun(const SkyDesc& sky);

struct EnvironmentDesc {
  uint32_t size = 128;    // level 0 of the specular map: size x size, a power of two in 8..1024
  uint32_t levels = 6;    // 1..log2(size)+1; level l is for roughness l / (levels - 1), (size >> l) square
  uint32_t samples = 64;  // GGX importance samples per texel, 1..4096
};

// The order-2 spherical harmonics basis, in this order, for a unit
// direction (x, y, z) in Tessera's world axes (the real SH basis as three.js
// and Ramamoorthi-Hanrahan write it):
//   Y0 = 0.282095 (1 / (2 sqrt(pi)))
//   Y1 = 0.488603 y,  Y2 = 0.488603 z,  Y3 = 0.488603 x   (sqrt(3 / (4 pi)))
//   Y4 = 1.092548 xy, Y5 = 1.092548 yz                   (sqrt(15 / (4 pi)))
//   Y6 = 0.315392 (3 z^2 - 1)                             (sqrt(5 / (16 pi)))
//   Y7 = 1.092548 xz, Y8 = 0.546274 (x^2 - y^2)          (sqrt(15 / (16 pi)))
inline constexpr std::array<float, 9> kShConstants = {0.282094791773878f, 0.488602511902920f,
                                                      0.488602511902920f, 0.488602511902920f,
                                                      1.092548430592079f, 1.092548430592079f,
                                                      0.315391565252520f, 1.092548430592079f,
                                                      0.546274215296040f};

// The split-sum BRDF table's side (Environment::lut_size).
inline constexpr uint32_t kBrdfLutSize = 64;

// CPU-side prefiltered environment.
struct Environment {
  uint32_t size = 0, levels = 0;
  // Per level, RGBA floats (alpha 1), (size >> l)^2 texels, rows top to
  // bottom, octahedral; texel (i, j) holds the direction of its centre,
  // uv = ((i + 0.5) / n, (j + 0.5) / n). Level 0 is the source itself
  // (roughness 0), box filtered to this resolution; level l > 0 is the
  // source convolved with the GGX lobe of roughness r = l / (levels - 1)
  // (alpha = r^2, as brdf.hpp) for n = v = r (the split-sum assumption),
  // weighted by n.l as Karis does.
  std::vector<std::vector<float>> specular;
  // E(n) / pi = sum_i irradiance_sh[i] * Y_i(n), Y_i as kShConstants above:
  // the diffuse radiance of a white Lambert surface with normal n. Already
  // convolved with the clamped cosine (Ramamoorthi-Hanrahan: the radiance's
  // coefficients times 1, 2/3, 2/3, 2/3, 1/4, ... for bands 0, 1, 2).
  std::array<Vec3f, 9> irradiance_sh{};
  // The split-sum environment BRDF (Karis 2013), lut_size^2 texels of RGBA
  // floats (B = 0, A = 1): texel (i, j) is n.v = (i + 0.5) / lut_size
  // (column) and roughness (j + 0.5) / lut_size (row, 0 at the top), so
  // specular = prefiltered * (f0 * R + G). GGX with glTF's Smith visibility
  // (brdf.hpp), importance sampled (integrate_brdf, 512 samples a texel:
  // within 0.009 of the converged integral), the same table for every
  // Environment: computed once per process.
  uint32_t lut_size = 0;
  std::vector<float> brdf_lut;
};

// From an equirectangular image: longitude along x, u = 0.5 towards -Z
// (what glTF's default camera faces), u = 0.75 towards +X, u = 0.25 towards
// -X, u = 0 and 1 towards +Z; latitude along y, row 0 = +Y, the last row
// -Y. So a direction d gives u = 0.5 + atan2(d.x, -d.z) / (2 pi), v =
// acos(d.y) / pi. Pixels are areas (pixel (x, y) spans u in [x, x + 1] /
// width). The SH are the image's own: every pixel, by its exact solid
// angle. The map: an image finer than the map's source (at least two
// pixels a texel of a (2 size)^2 map) is splatted into it, every pixel
// counted by its solid angle; a coarser one is read bilinearly (wrapping
// in u). Fails for an empty or inconsistent image or a bad desc.
Result<Environment> prefilter_equirect(const ImageF& equirect, const EnvironmentDesc& desc = {});
Result<Environment> prefilter_sky(const SkyDesc& sky, const EnvironmentDesc& desc = {});
// Any radiance function of a unit direction, read at the centres of a
// (2 size)^2 octahedral map. It must return finite non-negative values
// (others are taken as 0) and give the same value for the same direction.
Result<Environment> prefilter(const std::function<Vec3f(Vec3f)>& radiance, const EnvironmentDesc& desc = {});

// E(n) / pi from irradiance_sh, for a unit normal: what a shader computes.
Vec3f evaluate_sh(const std::array<Vec3f, 9>& sh, Vec3f n);
// One level of the specular map towards dir, bilinear, reading across the
// square's folds (not clamp-to-edge): the CPU reference of the map.
Vec3f sample_specular(const Environment& env, uint32_t level, Vec3f dir);
// One texel of the BRDF table: (R, G) = (scale, bias) for n.v in (0, 1] and
// roughness in [0, 1] (alpha = roughness^2), from `samples` Hammersley
// points (at most 2^20); roughness 0 gives (1 - Fc, Fc) with Fc = (1 -
// n.v)^5 (to within rounding).
Vec2f integrate_brdf(float n_dot_v, float roughness, uint32_t samples);

// GPU side, for the shaders: the specular map as an RGBA16_FLOAT 2D texture
// of size x size with `levels` mip levels, each level the prefiltered one
// (sample it with clamp-to-edge, linear filters and linear mipmapping at
// lod = roughness * (levels - 1)); the BRDF table as an RGBA32_FLOAT
// lut_size^2 texture, one level. The caller owns both textures (destroy
// them with Device::destroy). Fails for an inconsistent Environment, or
// when the device does.
struct EnvironmentTextures {
  Texture specular;
  Texture brdf_lut;
  uint32_t levels = 0;
  std::array<Vec3f, 9> irradiance_sh{};
};
Result<EnvironmentTextures> upload(Device& device, const Environment& env);

}  // namespace tessera::scene
