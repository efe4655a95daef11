// Environment lighting's maps (environment.hpp): the octahedral map's
// round trip and folds, the prefiltered maps of a constant environment,
// the SH irradiance, the GGX levels and the BRDF table against
// double-precision integrals, the sky's ranges and units, the same bits
// from two runs, and the upload of every level and the table.
#include "environment_fixture.hpp"

namespace tessera::scene::environment_fixture {
namespace {

// ---- Octahedral map -----------------------------------------------------

TEST(Octahedral, RoundTripsEveryDirection) {
  std::vector<Vec3f> dirs = sphere_points(20000);
  // Axes, poles, the horizon's diamond, the folds (x = 0 or z = 0 below
  // the horizon), signed zeros, tiny and huge lengths.
  const float s = 0.70710678f;
  for (Vec3f d : std::initializer_list<Vec3f>{{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1},
                                              {0, 0, -1}, {s, 0, s}, {-s, 0, s}, {s, 0, -s}, {-s, 0, -s},
                                              {0, -s, s}, {0, -s, -s}, {s, -s, 0}, {-s, -s, 0},
                                              {-0.0f, -1, -0.0f}, {-0.0f, 1, 0}, {1e-30f, -1e-30f, 3e-30f},
                                              {1e30f, 2e30f, -3e30f}, {0.3f, -0.9f, 0.0f}, {0.0f, -0.9f, -0.3f}}) {
    dirs.push_back(d);
  }
  for (int i = 0; i <= 64; ++i) {  // along the fold lines and the horizon
    const double t = -1.0 + i / 32.0, r = std::sqrt(std::max(0.0, 1.0 - t * t));
    dirs.push_back({0.0f, float(-r), float(t)});
    dirs.push_back({float(t), float(-r), 0.0f});
    dirs.push_back({float(t), 0.0f, float(r)});
  }
  double worst = 0;
  for (Vec3f d : dirs) {
    const Vec2f uv = octahedral_encode(d);
    ASSERT_TRUE(uv.x >= 0.0f && uv.x <= 1.0f && uv.y >= 0.0f && uv.y <= 1.0f) << d.x << " " << d.y << " " << d.z;
    const Vec3f back = octahedral_decode(uv);
    EXPECT_NEAR(length(back), 1.0, 1e-6);
    const Vec3f want = unit(d);
    const double err = length({back.x - want.x, back.y - want.y, back.z - want.z});
    worst = std::max(worst, err);
    EXPECT_LT(err, 2e-6) << d.x << " " << d.y << " " << d.z;
  }
  RecordProperty("worst_round_trip", std::to_string(worst));
}

TEST(Octahedral, ConventionPutsUpAtTheCentre) {
  auto near_uv = [](Vec3f d, float u, float v) {
    const Vec2f uv = octahedral_encode(d);
    EXPECT_FLOAT_EQ(uv.x, u) << d.x << " " << d.y << " " << d.z;
    EXPECT_FLOAT_EQ(uv.y, v) << d.x << " " << d.y << " " << d.z;
  };
  near_uv({0, 1, 0}, 0.5f, 0.5f);
  near_uv({0, 2, 0}, 0.5f, 0.5f);
  near_uv({1, 0, 0}, 1.0f, 0.5f);
  near_uv({-1, 0, 0}, 0.0f, 0.5f);
  near_uv({0, 0, 1}, 0.5f, 1.0f);
  near_uv({0, 0, -1}, 0.5f, 0.0f);
  near_uv({0, -1, 0}, 1.0f, 1.0f);  // sgn(+0) = +1
  near_uv({0.5f, 0.5f, 0}, 0.75f, 0.5f);
  near_uv({0, 0, 0}, 0.5f, 0.5f);   // no direction: up, not NaN
  for (Vec2f corner : {Vec2f{0, 0}, Vec2f{1, 0}, Vec2f{0, 1}, Vec2f{1, 1}}) {
    const Vec3f d = octahedral_decode(corner);
    EXPECT_NEAR(d.y, -1.0f, 1e-7f);
  }
}

TEST(Octahedral, OuterEdgesFoldOntoThemselves) {
  for (int i = 0; i <= 20; ++i) {
    const float t = i / 20.0f;
    auto same = [](Vec2f a, Vec2f b) {
      const Vec3f da = octahedral_decode(a), db = octahedral_decode(b);
      EXPECT_NEAR(da.x, db.x, 1e-6f);
      EXPECT_NEAR(da.y, db.y, 1e-6f);
      EXPECT_NEAR(da.z, db.z, 1e-6f);
      EXPECT_LE(da.y, 1e-6f);  // every edge is below the horizon
    };
    same({0, t}, {0, 1 - t});
    same({1, t}, {1, 1 - t});
    same({t, 0}, {1 - t, 0});
    same({t, 1}, {1 - t, 1});
  }
}

// ---- Prefiltering -------------------------------------------------------

TEST(Prefilter, BadDescriptionsAndImagesAreErrors) {
  auto flat = [](Vec3f) { return Vec3f{1, 1, 1}; };
  for (EnvironmentDesc d : {EnvironmentDesc{.size = 0}, EnvironmentDesc{.size = 4}, EnvironmentDesc{.size = 12},
                            EnvironmentDesc{.size = 2048}, EnvironmentDesc{.levels = 0},
                            EnvironmentDesc{.size = 128, .levels = 9}, EnvironmentDesc{.samples = 0},
                            EnvironmentDesc{.samples = 5000}}) {
    Result<Environment> env = prefilter(flat, d);
    ASSERT_FALSE(env.ok()) << d.size << " " << d.levels << " " << d.samples;
    EXPECT_EQ(env.error().code, ErrorCode::kInvalidArgument);
    EXPECT_FALSE(prefilter_sky({}, d).ok());
  }
  EXPECT_TRUE(prefilter(flat, {.size = 8, .levels = 4, .samples = 1}).ok());
  EXPECT_FALSE(prefilter(nullptr, {}).ok());
  EXPECT_FALSE(prefilter_equirect(ImageF{}, {}).ok());
  EXPECT_FALSE(prefilter_equirect(ImageF{4, 2, std::vector<float>(31)}, {}).ok());
  EXPECT_FALSE(prefilter_equirect(ImageF{20000, 1, std::vector<float>(80000)}, {}).ok());
}

TEST(Prefilter, ConstantEnvironmentIsThatConstantEverywhere) {
  const Vec3f c{0.7f, 1.3f, 2.0f};
  const EnvironmentDesc desc{.size = 32, .levels = 6, .samples = 64};
  std::vector<Environment> envs;
  Result<Environment> from_fn = prefilter([&](Vec3f) { return c; }, desc);
  ASSERT_TRUE(from_fn.ok());
  envs.push_back(*from_fn);
  for (uint32_t w : {32u, 256u}) {  // bilinear reads, and the area average
    Result<Environment> e = prefilter_equirect(make_equirect(w, w / 2, [&](Vec3f) { return c; }), desc);
    ASSERT_TRUE(e.ok()) << e.error().message;
    envs.push_back(*e);
  }
  for (const Environment& env : envs) {
    ASSERT_EQ(env.size, 32u);
    ASSERT_EQ(env.levels, 6u);
    ASSERT_EQ(env.specular.size(), 6u);
    for (uint32_t l = 0; l < env.levels; ++l) {
      const uint32_t n = 32 >> l;
      ASSERT_EQ(env.specular[l].size(), size_t(n) * n * 4);
      for (size_t t = 0; t < size_t(n) * n; ++t) {
        EXPECT_NEAR(env.specular[l][4 * t + 0], c.x, 1e-5f * c.x) << l;
        EXPECT_NEAR(env.specular[l][4 * t + 1], c.y, 1e-5f * c.y) << l;
        EXPECT_NEAR(env.specular[l][4 * t + 2], c.z, 1e-5f * c.z) << l;
        EXPECT_EQ(env.specular[l][4 * t + 3], 1.0f);
      }
    }
    // The map's midpoint quadrature leaves 2e-4 relative in the bands
    // above 0; the image's exact pixel areas leave rounding.
    for (Vec3f n : sphere_points(200)) {
      const Vec3f e = evaluate_sh(env.irradiance_sh, n);
      EXPECT_NEAR(e.x, c.x, 3e-4f * c.x);
      EXPECT_NEAR(e.y, c.y, 3e-4f * c.y);
      EXPECT_NEAR(e.z, c.z, 3e-4f * c.z);
    }
  }
}

TEST(BrdfLut, WhiteFurnaceAndKnownValues) {
  Result<Environment> env = prefilter([](Vec3f) { return Vec3f{1, 1, 1}; }, {.size = 8, .levels = 1, .samples = 1});
  ASSERT_TRUE(env.ok());
  ASSERT_EQ(env->lut_size, kBrdfLutSize);
  ASSERT_EQ(env->brdf_lut.size(), size_t(kBrdfLutSize) * kBrdfLutSize * 4);
  for (uint32_t j = 0; j < kBrdfLutSize; ++j) {
    for (uint32_t i = 0; i < kBrdfLutSize; ++i) {
      const float* t = &env->brdf_lut[(size_t(j) * kBrdfLutSize + i) * 4];
      EXPECT_GE(t[0], 0.0f);
      EXPECT_GE(t[1], 0.0f);
      // F0 = 1 reflects at most everything (256 samples: to 2e-4).
      EXPECT_LE(t[0] + t[1], 1.0f + 2e-4f) << i << " " << j;
      EXPECT_EQ(t[2], 0.0f);
      EXPECT_EQ(t[3], 1.0f);
    }
  }
  // Roughness 0 is the mirror: (1 - Fc, Fc).
  for (float nv : {1.0f, 0.5f, 0.1f}) {
    const Vec2f v = integrate_brdf(nv, 0.0f, 64);
    const double fc = std::pow(1.0 - nv, 5.0);
    EXPECT_NEAR(v.x, 1.0 - fc, 1e-6) << nv;
    EXPECT_NEAR(v.y, fc, 1e-6) << nv;
  }
  // Rough surfaces lose energy to single scattering: well under 1 at grazing.
  const float* rough_grazing = &env->brdf_lut[(size_t(kBrdfLutSize - 1) * kBrdfLutSize + 0) * 4];
  EXPECT_LT(rough_grazing[0] + rough_grazing[1], 0.7f);
  // The table's texels against a brute-force integral over the hemisphere
  // of l in double (no importance sampling), for lobes the grid resolves
  // (roughness from 0.38):
  //   (R, G) = int ((1 - Fc), Fc) D(n.h) V(n.l, n.v) (n.l) d omega_l.
  for (uint32_t j : {24u, 32u, 50u, 63u}) {
    for (uint32_t i : {4u, 16u, 40u, 63u}) {
      const double nv = (i + 0.5) / kBrdfLutSize, r = (j + 0.5) / kBrdfLutSize;
      const double a2 = r * r * r * r;
      const double vx = std::sqrt(1 - nv * nv);
      double sr = 0, sg = 0;
      const int nt = 400, np = 200;  // phi over [0, pi], doubled by symmetry
      for (int it = 0; it < nt; ++it) {
        const double ct0 = double(it) / nt, ct1 = double(it + 1) / nt, ct = 0.5 * (ct0 + ct1);
        const double st = std::sqrt(1 - ct * ct);
        for (int ip = 0; ip < np; ++ip) {
          const double phi = (ip + 0.5) / np * kPiD;
          const double lx = st * std::cos(phi), ly = st * std::sin(phi), lz = ct;
          double hx = lx + vx, hy = ly, hz = lz + nv;
          const double hl = std::sqrt(hx * hx + hy * hy + hz * hz);
          hx /= hl, hy /= hl, hz /= hl;
          const double vh = vx * hx + nv * hz;
          const double dd = hz * hz * (a2 - 1) + 1;
          const double d = a2 / (kPiD * dd * dd);
          const double vis = 1.0 / ((lz + std::sqrt(a2 + (1 - a2) * lz * lz)) * (nv + std::sqrt(a2 + (1 - a2) * nv * nv)));
          const double fc = std::pow(1 - vh, 5);
          const double f = d * vis * lz * (ct1 - ct0) * (kPiD / np) * 2.0;
          sr += (1 - fc) * f;
          sg += fc * f;
        }
      }
      const float* t = &env->brdf_lut[(size_t(j) * kBrdfLutSize + i) * 4];
      EXPECT_NEAR(t[0], sr, 0.01) << "n.v " << nv << " roughness " << r;
      EXPECT_NEAR(t[1], sg, 0.003) << "n.v " << nv << " roughness " << r;
    }
  }
}

TEST(Prefilter, ShIrradianceMatchesBruteForce) {
  // Smooth environments, where order-2 SH is close: R = 1 + x (exact in
  // bands 0-1), G = max(0, y) (a clamped cosine), B = a lobe (max(0, d.s))^4.
  const Vec3f s = unit({0.3f, 0.5f, -0.8f});
  auto radiance = [&](Vec3f d) {
    const double c = std::max(0.0, double(d.x) * s.x + double(d.y) * s.y + double(d.z) * s.z);
    return Vec3f{1.0f + d.x, std::max(0.0f, d.y), float(c * c * c * c)};
  };
  const ImageF img = make_equirect(256, 128, radiance);
  Result<Environment> env = prefilter_equirect(img, {.size = 32, .levels = 1, .samples = 1});
  ASSERT_TRUE(env.ok());
  double worst[3] = {0, 0, 0};
  for (Vec3f n : sphere_points(60)) {
    const Vec3f sh = evaluate_sh(env->irradiance_sh, n);
    const Vec3f ref = brute_irradiance(img, n);
    worst[0] = std::max(worst[0], std::fabs(double(sh.x) - ref.x));
    worst[1] = std::max(worst[1], std::fabs(double(sh.y) - ref.y));
    worst[2] = std::max(worst[2], std::fabs(double(sh.z) - ref.z));
  }
  // 1 + x: only the resampling's error; the others add SH truncation
  // (E / pi spans 0..1 for max(0, y), 0..0.33 for the lobe).
  EXPECT_LT(worst[0], 2e-3);
  EXPECT_LT(worst[1], 0.03);
  EXPECT_LT(worst[2], 0.03);
  RecordProperty("worst_sh_error", std::to_string(worst[0]) + " " + std::to_string(worst[1]) + " " +
                                       std::to_string(worst[2]));
}

TEST(Prefilter, BrightTexelKeepsItsEnergyInTheSh) {
  // One bright pixel in an image finer than the map: averaged into the
  // map by area, so the SH's projections match the image's exactly.
  const uint32_t w = 512, h = 256;
  ImageF img{w, h, std::vector<float>(size_t(w) * h * 4, 0.0f)};
  const uint32_t bx = 300, by = 70;
  float* p = &img.pixels[(size_t(by) * w + bx) * 4];
  p[0] = 5000.0f;
  p[1] = 2500.0f;
  p[2] = 1000.0f;
  Result<Environment> env = prefilter_equirect(img, {.size = 64, .levels = 1, .samples = 1});
  ASSERT_TRUE(env.ok());
  const double omega = 2 * kPiD / w * (std::cos(kPiD * by / h) - std::cos(kPiD * (by + 1.0) / h));
  const Vec3f d = equirect_dir((bx + 0.5) / w, (by + 0.5) / h);
  // Projections: L_i = 5000 omega Y_i(d); sh_i = L_i A_l / pi.
  const double basis[9] = {0.282095, 0.488603 * d.y, 0.488603 * d.z, 0.488603 * d.x, 1.092548 * d.x * d.y,
                           1.092548 * d.y * d.z, 0.315392 * (3 * d.z * d.z - 1), 1.092548 * d.x * d.z,
                           0.546274 * (d.x * d.x - d.y * d.y)};
  const double band[9] = {1, 2.0 / 3, 2.0 / 3, 2.0 / 3, 0.25, 0.25, 0.25, 0.25, 0.25};
  for (int i = 0; i < 9; ++i) {
    const double want = 5000.0 * omega * basis[i] * band[i];
    // The texel the pixel lands in is up to a texel (~2 degrees) from it.
    EXPECT_NEAR(env->irradiance_sh[size_t(i)].x, want, 0.04 * 5000.0 * omega * 0.282095) << i;
  }
  EXPECT_NEAR(env->irradiance_sh[0].x, 5000.0 * omega * 0.282095, 1e-3 * 5000.0 * omega * 0.282095);
  // And so does the irradiance, where the texel is well above the horizon of n.
  const Vec3f ref = brute_irradiance(img, d);
  EXPECT_NEAR(evaluate_sh(env->irradiance_sh, d).x, ref.x, 0.25 * ref.x);
}

// A smooth test environment (no folds or kinks).
Vec3f smooth_radiance(Vec3f d) {
  return {1.0f + 0.5f * d.x + 0.3f * d.y * d.z, 0.8f + 0.4f * d.y * d.y - 0.2f * d.z, 0.5f + 0.25f * d.x * d.y};
}

TEST(Prefilter, LevelZeroReproducesTheSource) {
  const EnvironmentDesc desc{.size = 64, .levels = 3, .samples = 32};
  Result<Environment> from_fn = prefilter(smooth_radiance, desc);
  Result<Environment> from_img = prefilter_equirect(make_equirect(512, 256, smooth_radiance), desc);
  ASSERT_TRUE(from_fn.ok());
  ASSERT_TRUE(from_img.ok());
  double worst_fn = 0, worst_img = 0;
  for (uint32_t j = 0; j < 64; ++j) {
    for (uint32_t i = 0; i < 64; ++i) {
      const Vec3f d = octahedral_decode({(i + 0.5f) / 64, (j + 0.5f) / 64});
      const Vec3f want = smooth_radiance(d);
      const float* a = &from_fn->specular[0][(j * 64 + i) * 4];
      const float* b = &from_img->specular[0][(j * 64 + i) * 4];
      for (int c = 0; c < 3; ++c) {
        const float w = c == 0 ? want.x : c == 1 ? want.y : want.z;
        worst_fn = std::max(worst_fn, std::fabs(double(a[c]) - w));
        worst_img = std::max(worst_img, std::fabs(double(b[c]) - w));
      }
    }
  }
  EXPECT_LT(worst_fn, 2e-3);   // a 2 x 2 box of the function
  EXPECT_LT(worst_img, 1e-2);  // the image's pixels averaged over a texel
  // The CPU reference sampler reads the level back at texel centres and
  // between them.
  for (Vec3f d : sphere_points(100)) {
    const Vec3f got = sample_specular(*from_fn, 0, d), want = smooth_radiance(d);
    EXPECT_NEAR(got.x, want.x, 5e-3);
    EXPECT_NEAR(got.y, want.y, 5e-3);
  }
}

// Texel variance of each level's luminance, weighted by solid angle.
double level_variance(const Environment& env, uint32_t l) {
  const uint32_t n = env.size >> l;
  double sw = 0, s1 = 0, s2 = 0;
  for (uint32_t j = 0; j < n; ++j) {
    for (uint32_t i = 0; i < n; ++i) {
      float px = (i + 0.5f) / n * 2 - 1, pz = (j + 0.5f) / n * 2 - 1;
      const float py = 1 - std::fabs(px) - std::fabs(pz);
      if (py < 0) {
        const float ox = px;
        px = (1 - std::fabs(pz)) * (ox >= 0 ? 1 : -1);
        pz = (1 - std::fabs(ox)) * (pz >= 0 ? 1 : -1);
      }
      const double len = length({px, py, pz});
      const double w = 1.0 / (len * len * len);
      const float* t = &env.specular[l][(size_t(j) * n + i) * 4];
      const double y = luminance({t[0], t[1], t[2]});
      sw += w;
      s1 += w * y;
      s2 += w * y * y;
    }
  }
  const double mean = s1 / sw;
  return s2 / sw - mean * mean;
}

TEST(Prefilter, RougherLevelsAreBlurrier) {
  // A checkerboard of 16 x 8 cells.
  ImageF img{256, 128, std::vector<float>(256 * 128 * 4, 1.0f)};
  for (uint32_t y = 0; y < 128; ++y) {
    for (uint32_t x = 0; x < 256; ++x) {
      const float v = ((x / 16) + (y / 16)) % 2 ? 1.0f : 0.0f;
      for (int c = 0; c < 3; ++c) img.pixels[(y * 256 + x) * 4 + c] = v;
    }
  }
  Result<Environment> env = prefilter_equirect(img, {.size = 64, .levels = 6, .samples = 64});
  ASSERT_TRUE(env.ok());
  double previous = 1e9;
  for (uint32_t l = 0; l < env->levels; ++l) {
    const double v = level_variance(*env, l);
    EXPECT_LT(v, previous) << "level " << l;
    previous = v;
  }
  EXPECT_GT(level_variance(*env, 0), 0.15);  // the checkerboard itself, about 0.25
  EXPECT_LT(previous, 0.02);                 // roughness 1
}

TEST(Prefilter, LevelsMatchBruteForceGgxConvolution) {
  // The reference: int L(l) (n.l) D(h) / 4 d omega / int (n.l) D(h) / 4
  // d omega with h = normalize(n + l), the split-sum lobe for n = v, over a
  // fine grid of l in double, at texel centres. Filtered importance
  // sampling with 64 samples reads a blurred source, so the tolerance is
  // 10 % of the value plus 2 % of the lobe's peak (about 4): measured, the
  // worst texels are 5-9 % off up to roughness 0.6 and 20 % at 1.
  const Vec3f s = unit({-0.4f, 0.6f, 0.7f});
  auto radiance = [&](Vec3f d) {
    const double c = std::max(0.0, double(d.x) * s.x + double(d.y) * s.y + double(d.z) * s.z);
    const float lobe = float(c * c * c * c * c * c * c * c);
    return Vec3f{0.1f + 4.0f * lobe, 0.1f, 0.1f};
  };
  const EnvironmentDesc desc{.size = 64, .levels = 6, .samples = 64};
  Result<Environment> env = prefilter(radiance, desc);
  ASSERT_TRUE(env.ok());
  for (uint32_t l : {1u, 2u, 3u, 5u}) {
    const double r = double(l) / (desc.levels - 1);
    const double a2 = r * r * r * r;
    const uint32_t size = desc.size >> l;
    for (Vec3f toward : {s, unit({s.x + 0.3f, s.y, s.z}), Vec3f{0, 1, 0}, unit({1, -0.2f, 0.3f})}) {
      const Vec2f uv = octahedral_encode(toward);
      const uint32_t i = std::min(uint32_t(uv.x * size), size - 1), j = std::min(uint32_t(uv.y * size), size - 1);
      const Vec3f n = octahedral_decode({(i + 0.5f) / size, (j + 0.5f) / size});
      double num = 0, den = 0;
      const int nt = 300, np = 600;
      for (int it = 0; it < nt; ++it) {
        const double ct0 = 1.0 - 2.0 * it / nt, ct1 = 1.0 - 2.0 * (it + 1) / nt, ct = 0.5 * (ct0 + ct1);
        const double st = std::sqrt(1 - ct * ct);
        for (int ip = 0; ip < np; ++ip) {
          const double phi = (ip + 0.5) / np * 2 * kPiD;
          const Vec3f d{float(st * std::cos(phi)), float(ct), float(st * std::sin(phi))};
          const double nl = double(n.x) * d.x + double(n.y) * d.y + double(n.z) * d.z;
          if (nl <= 0) continue;
          const double nh = std::sqrt((1 + nl) / 2);  // n.h for h halfway between n and l
          const double dd = nh * nh * (a2 - 1) + 1;
          const double w = nl * a2 / (kPiD * dd * dd) * (ct0 - ct1) * (2 * kPiD / np);
          num += w * radiance(d).x;
          den += w;
        }
      }
      const double want = num / den;
      const double got = env->specular[l][(size_t(j) * size + i) * 4];
      EXPECT_NEAR(got, want, 0.08 + 0.1 * want) << "level " << l << " n " << n.x << " " << n.y << " " << n.z;
    }
  }
}

// ---- The sky ------------------------------------------------------------

TEST(Sky, RangesAndHorizon) {
  const SkyDesc sky;
  const SunLight sun = sky_sun(sky);
  EXPECT_NEAR(length(sun.direction), 1.0, 1e-6);
  EXPECT_NEAR(sun.direction.y, std::sin(40.0 * kPiD / 180.0), 1e-4);  // 40 degrees up
  EXPECT_GT(sun.direction.x, 0.0f);
  EXPECT_GT(sun.direction.z, 0.0f);
  EXPECT_GT(sun.color.x, 0.0f);
  EXPECT_GE(sun.color.x, sun.color.z);  // the sun's light is warm, not blue
  double above = 0, below = 0;
  int n_above = 0, n_below = 0;
  for (Vec3f d : sphere_points(4000)) {
    const Vec3f c = sky_radiance(sky, d);
    ASSERT_TRUE(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z));
    ASSERT_TRUE(c.x >= 0 && c.y >= 0 && c.z >= 0);
    if (d.y > 0.05f) {
      above += luminance(c);
      ++n_above;
      EXPECT_GT(c.z, c.x * 0.9f);  // the sky is blueish
    } else if (d.y < -0.05f) {
      below += luminance(c);
      ++n_below;
    }
  }
  EXPECT_GT(above / n_above, 1.2 * below / n_below);
  // Brightest towards the sun, and the horizon brighter than the zenith.
  EXPECT_GT(luminance(sky_radiance(sky, sun.direction)), 2.0 * luminance(sky_radiance(sky, {0, 1, 0})));
  EXPECT_GT(luminance(sky_radiance(sky, {-0.7f, 0.01f, -0.7f})), luminance(sky_radiance(sky, {0, 1, 0})));
  // Continuous through the horizon.
  const Vec3f a = sky_radiance(sky, {-1, 1e-4f, 0}), b = sky_radiance(sky, {-1, -1e-4f, 0});
  EXPECT_NEAR(a.y, b.y, 0.01f);
}

TEST(Sky, EveryDescriptionGivesFiniteLight) {
  const float nan = std::nanf("");
  for (SkyDesc sky : {SkyDesc{}, SkyDesc{.sun_direction = {0, -1, 0}}, SkyDesc{.sun_direction = {0, 0, 0}},
                      SkyDesc{.sun_direction = {nan, 1, 0}}, SkyDesc{.sun_direction = {1, 0.01f, 0}},
                      SkyDesc{.turbidity = 10}, SkyDesc{.turbidity = nan, .ground_albedo = nan, .intensity = nan},
                      SkyDesc{.turbidity = -5, .ground_albedo = 7, .intensity = -1},
                      SkyDesc{.sun_direction = {1e30f, 1e30f, 0}, .intensity = 1e30f}}) {
    const SunLight sun = sky_sun(sky);
    EXPECT_NEAR(length(sun.direction), 1.0, 1e-6);
    EXPECT_TRUE(std::isfinite(sun.color.x) && sun.color.x >= 0);
    for (Vec3f d : sphere_points(200)) {
      const Vec3f c = sky_radiance(sky, d);
      ASSERT_TRUE(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z) && c.x >= 0 && c.y >= 0 && c.z >= 0);
    }
  }
  EXPECT_EQ(sky_sun({.sun_direction = {0, -1, 0}}).color.x, 0.0f);  // set
  // The sun reddens and dims towards the horizon.
  const SunLight high = sky_sun({}), low = sky_sun({.sun_direction = unit({1, 0.09f, 0})});
  EXPECT_LT(low.color.z / low.color.x, 0.7f * high.color.z / high.color.x);
  EXPECT_LT(luminance(low.color), luminance(high.color));
}

TEST(Sky, WhiteSurfaceFacingUpIsWellExposed) {
  const SkyDesc sky;
  Result<Environment> env = prefilter_sky(sky);
  ASSERT_TRUE(env.ok());
  const SunLight sun = sky_sun(sky);
  const Vec3f up{0, 1, 0};
  const Vec3f e_sky = evaluate_sh(env->irradiance_sh, up);
  const float cos_sun = std::max(0.0f, sun.direction.y);
  const Vec3f total = e_sky + sun.color * float(cos_sun / kPiD);
  const double l = luminance(total);
  RecordProperty("white_up_luminance", std::to_string(l));
  EXPECT_GE(l, 1.0);
  EXPECT_LE(l, 1.5);
  EXPECT_GT(luminance(sun.color * float(cos_sun / kPiD)), 0.5 * l);  // mostly the sun's
  // The ground's radiance is albedo / pi times the irradiance on it: the
  // sun's plus the sky's, integrated here numerically.
  double e = 0;
  const int nt = 200, np = 400;
  for (int it = 0; it < nt; ++it) {
    const double ct0 = double(it) / nt, ct1 = double(it + 1) / nt, ct = 0.5 * (ct0 + ct1);
    const double st = std::sqrt(1 - ct * ct);
    for (int ip = 0; ip < np; ++ip) {
      const double phi = (ip + 0.5) / np * 2 * kPiD;
      e += luminance(sky_radiance(sky, {float(st * std::cos(phi)), float(ct), float(st * std::sin(phi))})) * ct *
           (ct1 - ct0) * (2 * kPiD / np);
    }
  }
  e += luminance(sun.color) * cos_sun;
  const double ground = luminance(sky_radiance(sky, {0, -1, 0}));
  EXPECT_NEAR(ground, sky.ground_albedo / kPiD * e, 0.05 * ground);
}

TEST(Environment, SameBitsEveryRun) {
  const EnvironmentDesc desc{.size = 32, .levels = 6, .samples = 32};
  Result<Environment> a = prefilter_sky({}, desc), b = prefilter_sky({}, desc);
  const ImageF img = make_equirect(128, 64, smooth_radiance);
  Result<Environment> c = prefilter_equirect(img, desc), d = prefilter_equirect(img, desc);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok() && d.ok());
  for (auto [x, y] : {std::pair{&*a, &*b}, std::pair{&*c, &*d}}) {
    for (uint32_t l = 0; l < desc.levels; ++l) {
      ASSERT_EQ(x->specular[l].size(), y->specular[l].size());
      EXPECT_EQ(std::memcmp(x->specular[l].data(), y->specular[l].data(), x->specular[l].size() * 4), 0);
    }
    EXPECT_EQ(std::memcmp(x->irradiance_sh.data(), y->irradiance_sh.data(), sizeof x->irradiance_sh), 0);
    EXPECT_EQ(x->brdf_lut, y->brdf_lut);
  }
  EXPECT_NE(a->specular[0], c->specular[0]);
}

TEST(Environment, UploadsEveryLevelAndTheTable) {
  Result<Device> device = Device::create({.threads = 1});
  ASSERT_TRUE(device.ok());
  Result<Environment> env = prefilter_sky({}, {.size = 16, .levels = 5, .samples = 16});
  ASSERT_TRUE(env.ok());
  Result<EnvironmentTextures> tex = upload(*device, *env);
  ASSERT_TRUE(tex.ok()) << tex.error().message;
  EXPECT_EQ(tex->levels, 5u);
  for (uint32_t l = 0; l < 5; ++l) {
    const uint32_t n = 16 >> l;
    std::vector<uint16_t> back(size_t(n) * n * 4);
    ASSERT_TRUE(device->read_texture(tex->specular, TextureRegion{.level = l}, std::as_writable_bytes(std::span(back))).ok());
    for (size_t k = 0; k < back.size(); ++k) ASSERT_EQ(back[k], float_to_half(env->specular[l][k])) << l << " " << k;
  }
  std::vector<float> lut(env->brdf_lut.size());
  ASSERT_TRUE(device->read_texture(tex->brdf_lut, std::as_writable_bytes(std::span(lut))).ok());
  EXPECT_EQ(lut, env->brdf_lut);
  EXPECT_TRUE(device->destroy(tex->specular).ok());
  EXPECT_TRUE(device->destroy(tex->brdf_lut).ok());
  Environment broken = *env;
  broken.specular[3].pop_back();
  EXPECT_FALSE(upload(*device, broken).ok());
  broken = *env;
  broken.brdf_lut.clear();
  EXPECT_FALSE(upload(*device, broken).ok());
}

}  // namespace
}  // namespace tessera::scene::environment_fixture
