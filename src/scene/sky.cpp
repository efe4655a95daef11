// The built-in procedural daylight sky (environment.hpp's SkyDesc,
// sky_radiance, sky_sun; its model in sky_model.hpp): a zenith-to-horizon
// gradient, a band at the horizon, the sun's glow, and the ground below,
// in double with the project's own exp. prefilter_sky (environment.cpp)
// reads it into its map; the sky shader evaluates the same form in float.
#include "scene/sky_model.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>

namespace tessera::scene {
namespace {

constexpr double kLn2 = 0.693147180559945309417;

// e^x: x = k ln 2 + r with |r| <= ln 2 / 2 (ln 2 split so k ln 2 is exact),
// then Taylor to r^13 (truncation below 5e-18 relative) and an exact
// scaling by 2^k.
double exp_d(double x) {
  if (!(x > -700.0)) return 0.0;  // NaN too
  if (x > 700.0) x = 700.0;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  const double k = std::floor(x / kLn2 + 0.5);
  const double r = (x - k * kLn2Hi) - k * kLn2Lo;
  double term = 1.0, sum = 1.0;
  for (int i = 1; i <= 13; ++i) {
    term = term * r / double(i);
    sum += term;
  }
  return std::ldexp(sum, int(k));
}

double clamp01(double v) { return v < 0.0 ? 0.0 : v > 1.0 ? 1.0 : v; }
double smoothstep_d(double e0, double e1, double x) {
  const double t = clamp01((x - e0) / (e1 - e0));
  return t * t * (3.0 - 2.0 * t);
}

// The aureole: t^256 for a clear sky, t^64 for the haziest (wider).
double aureole(double t, double haze) {
  const double t2 = t * t, t4 = t2 * t2, t8 = t4 * t4, t16 = t8 * t8, t32 = t16 * t16, t64 = t32 * t32;
  const double t256 = (t64 * t64) * (t64 * t64);
  return t256 + (t64 - t256) * haze;
}

}  // namespace

namespace detail {

Vec3f sun_direction_of(const SkyDesc& sky) {
  const Vec3f s = sky.sun_direction;
  const double len2 = double(s.x) * s.x + double(s.y) * s.y + double(s.z) * s.z;
  if (!(len2 > 1e-30) || !(len2 < 1e30)) return {0, 1, 0};
  const double inv = 1.0 / std::sqrt(len2);
  return {float(s.x * inv), float(s.y * inv), float(s.z * inv)};
}

// The scales: zenith about 0.2 and the horizon about 0.5 (luminance) for
// the default sun, whose light of about 4.4 on a plane facing it gives the
// white up-facing surface 0.88 of its 1.2. Sun transmittance exp(-tau m):
// tau is a Rayleigh-like term (blue scattered most) plus aerosols growing
// with turbidity, m a simple air mass, 1 / (sin(elevation) + 0.025
// e^(-11 sin(elevation))), 40 at the horizon.
SkyModel make_sky_model(const SkyDesc& sky) {
  SkyModel m{};
  const Vec3f s = sun_direction_of(sky);
  m.sun[0] = s.x;
  m.sun[1] = s.y;
  m.sun[2] = s.z;
  const double turbidity = std::isnan(sky.turbidity) ? 3.0 : std::clamp(double(sky.turbidity), 1.5, 10.0);
  const double haze = (turbidity - 1.5) / 8.5;
  m.haze = haze;
  const double albedo = std::isnan(sky.ground_albedo) ? 0.2 : clamp01(sky.ground_albedo);
  const double intensity = sky.intensity > 0.0f && sky.intensity <= FLT_MAX ? double(sky.intensity) : 0.0;

  const double sy = s.y;
  const double up = std::max(sy, 0.0);
  const double air_mass = 1.0 / (up + 0.025 * exp_d(-11.0 * up));
  constexpr double kRayleigh[3] = {0.03, 0.06, 0.13};
  constexpr double kAerosol[3] = {0.017, 0.02, 0.025};
  double transmit[3];
  for (int c = 0; c < 3; ++c) transmit[c] = exp_d(-(kRayleigh[c] + kAerosol[c] * (turbidity - 1.0)) * air_mass);
  const double brightest = std::max({transmit[0], transmit[1], transmit[2], 1e-30});
  // The disk sets over its own diameter (0.53 degrees).
  const double above = clamp01(sy / 0.0093 + 0.5);
  constexpr double kSunIrradiance = 5.0;
  for (int c = 0; c < 3; ++c) m.sun_irradiance[c] = kSunIrradiance * transmit[c] * above * intensity;

  // The sky dims as the sun goes down, to 10 % at sunset and 0 when it is
  // 7 degrees below.
  const double day = smoothstep_d(-0.12, 0.5, sy) * intensity;
  constexpr double kZenithClear[3] = {0.090, 0.180, 0.400};
  constexpr double kZenithHazy[3] = {0.243, 0.267, 0.308};
  constexpr double kHorizonClear[3] = {0.40, 0.45, 0.52};
  constexpr double kHorizonHazy[3] = {0.55, 0.56, 0.58};
  const double wide = 0.25 + 0.75 * haze;
  const double tight = 1.2 + 2.0 * haze;
  for (int c = 0; c < 3; ++c) {
    const double tint = transmit[c] / brightest;  // the sun's colour, its brightest channel 1
    m.zenith[c] = day * (kZenithClear[c] + (kZenithHazy[c] - kZenithClear[c]) * 0.8 * haze);
    m.horizon[c] = day * (kHorizonClear[c] + (kHorizonHazy[c] - kHorizonClear[c]) * haze);
    m.band[c] = m.horizon[c] * (0.35 + 0.4 * haze);
    m.glow_wide[c] = day * wide * tint;
    m.glow_tight[c] = day * tight * tint;
  }

  // The ground: albedo / pi times the irradiance on a plane facing up, the
  // sun's plus the sky's in closed form, from the integral of each term
  // times cos(theta) over the upper hemisphere: 2 pi int_0^1 L(mu) mu dmu
  // for the terms in mu = cos(theta) ((1 - mu)^n gives 2 pi / ((n + 1)
  // (n + 2))), and for a lobe t^n about the sun, s_y 4 pi n / ((n + 1)
  // (n + 2)), its integral over the whole sphere (the part of the lobe that
  // the horizon cuts off is ignored).
  const double lobe8 = 4.0 * kPi * 8.0 / (9.0 * 10.0);
  const double lobe64 = 4.0 * kPi * 64.0 / (65.0 * 66.0);
  const double lobe256 = 4.0 * kPi * 256.0 / (257.0 * 258.0);
  const double aureole_integral = lobe256 + (lobe64 - lobe256) * haze;
  for (int c = 0; c < 3; ++c) {
    const double sky_e = kPi * m.zenith[c] + 2.0 * kPi * (m.horizon[c] - m.zenith[c]) / 20.0 +
                         2.0 * kPi * m.band[c] / (13.0 * 14.0) +
                         up * (m.glow_wide[c] * lobe8 + m.glow_tight[c] * aureole_integral);
    m.ground[c] = albedo / kPi * (sky_e + m.sun_irradiance[c] * up);
  }
  return m;
}

// Above the horizon (mu = y >= 0), with g = 1 - mu and t = (1 + d.s) / 2:
//   zenith + (horizon - zenith) g^3 + band g^12 + wide t^8 + tight aureole(t).
// Below it, the ground, reached over 2 degrees (y from 0 to -0.035) from
// the sky's value at the horizon.
Vec3f sky_model_radiance(const SkyModel& m, Vec3f dir) {
  double x = dir.x, y = dir.y, z = dir.z;
  const double len2 = x * x + y * y + z * z;
  if (!(len2 > 1e-30) || !(len2 < 1e30)) {
    x = 0;
    y = 1;
    z = 0;
  } else {
    const double inv = 1.0 / std::sqrt(len2);
    x *= inv;
    y *= inv;
    z *= inv;
  }
  const double mu = std::max(y, 0.0);
  const double g = 1.0 - mu;
  const double g3 = g * g * g;
  const double g12 = (g3 * g3) * (g3 * g3);
  const double t = std::clamp((1.0 + x * m.sun[0] + y * m.sun[1] + z * m.sun[2]) * 0.5, 0.0, 1.0);
  const double t2 = t * t, t8 = (t2 * t2) * (t2 * t2);
  const double lobe = aureole(t, m.haze);
  const double blend = y < 0.0 ? smoothstep_d(0.0, 0.035, -y) : 0.0;
  double out[3];
  for (int c = 0; c < 3; ++c) {
    const double sky = m.zenith[c] + (m.horizon[c] - m.zenith[c]) * g3 + m.band[c] * g12 + m.glow_wide[c] * t8 +
                       m.glow_tight[c] * lobe;
    out[c] = sky + (m.ground[c] - sky) * blend;
  }
  return {float(out[0]), float(out[1]), float(out[2])};
}

}  // namespace detail

Vec3f sky_radiance(const SkyDesc& sky, Vec3f dir) {
  return detail::sky_model_radiance(detail::make_sky_model(sky), dir);
}

SunLight sky_sun(const SkyDesc& sky) {
  const detail::SkyModel m = detail::make_sky_model(sky);
  return {detail::sun_direction_of(sky),
          {float(m.sun_irradiance[0]), float(m.sun_irradiance[1]), float(m.sun_irradiance[2])}};
}

}  // namespace tessera::scene
