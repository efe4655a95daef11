// The environment image decoders (environment.hpp): .hdr files written here
// (flat and run-length scanlines) decode to their known values and every
// broken one is an Error, and likewise EXR files written here with
// tinyexr's writer; corrupted bytes never crash.
#include <tinyexr.h>

#include "environment_fixture.hpp"

namespace tessera::scene::environment_fixture {
namespace {

// ---- Radiance .hdr ------------------------------------------------------

using Rgbe = std::array<uint8_t, 4>;

std::vector<uint8_t> rle_scanline(const std::vector<Rgbe>& row) {
  const size_t w = row.size();
  std::vector<uint8_t> out = {2, 2, uint8_t(w >> 8), uint8_t(w & 0xFF)};
  for (int c = 0; c < 4; ++c) {
    size_t i = 0;
    while (i < w) {
      size_t run = 1;
      while (i + run < w && run < 127 && row[i + run][c] == row[i][c]) ++run;
      if (run >= 3) {
        out.push_back(uint8_t(128 + run));
        out.push_back(row[i][c]);
        i += run;
        continue;
      }
      size_t lit = 0;
      while (i + lit < w && lit < 128) {
        if (i + lit + 2 < w && row[i + lit][c] == row[i + lit + 1][c] && row[i + lit][c] == row[i + lit + 2][c]) break;
        ++lit;
      }
      out.push_back(uint8_t(lit));
      for (size_t k = 0; k < lit; ++k) out.push_back(row[i + k][c]);
      i += lit;
    }
  }
  return out;
}

std::vector<uint8_t> hdr_file(uint32_t w, uint32_t h, const std::vector<Rgbe>& px, bool rle,
                              const std::string& header = "#?RADIANCE\n# made by environment_test\nFORMAT=32-bit_rle_rgbe\nEXPOSURE=1.0\n\n") {
  const std::string res = "-Y " + std::to_string(h) + " +X " + std::to_string(w) + "\n";
  std::vector<uint8_t> out(header.begin(), header.end());
  out.insert(out.end(), res.begin(), res.end());
  for (uint32_t y = 0; y < h; ++y) {
    const std::vector<Rgbe> row(px.begin() + size_t(y) * w, px.begin() + size_t(y + 1) * w);
    if (rle) {
      const std::vector<uint8_t> enc = rle_scanline(row);
      out.insert(out.end(), enc.begin(), enc.end());
    } else {
      for (const Rgbe& p : row) out.insert(out.end(), p.begin(), p.end());
    }
  }
  return out;
}

Result<ImageF> decode(const std::vector<uint8_t>& bytes, const std::string& name = "test.hdr") {
  return decode_hdr_image(std::as_bytes(std::span<const uint8_t>(bytes)), name);
}

float rgbe_value(uint8_t c, uint8_t e) { return e == 0 ? 0.0f : float((c + 0.5) * std::ldexp(1.0, e - 136)); }

void expect_pixels(const ImageF& img, uint32_t w, uint32_t h, const std::vector<Rgbe>& px) {
  ASSERT_EQ(img.width, w);
  ASSERT_EQ(img.height, h);
  ASSERT_EQ(img.pixels.size(), size_t(w) * h * 4);
  for (size_t i = 0; i < px.size(); ++i) {
    for (int c = 0; c < 3; ++c) ASSERT_EQ(img.pixels[4 * i + c], rgbe_value(px[i][c], px[i][3])) << i << " " << c;
    ASSERT_EQ(img.pixels[4 * i + 3], 1.0f);
  }
}

TEST(HdrDecode, FlatScanlinesGiveTheirValues) {
  const std::vector<Rgbe> px = {{128, 64, 32, 129}, {255, 255, 255, 136}, {0, 0, 0, 0}, {10, 20, 30, 1},
                                {1, 2, 3, 255},     {200, 100, 50, 128}};
  Result<ImageF> img = decode(hdr_file(3, 2, px, false));
  ASSERT_TRUE(img.ok()) << img.error().message;
  expect_pixels(*img, 3, 2, px);
  EXPECT_EQ(img->pixels[0], 1.00390625f);   // 128.5 * 2^(129 - 136)
  EXPECT_EQ(img->pixels[4 * 1], 255.5f);    // 255.5 * 2^0
  EXPECT_EQ(img->pixels[4 * 2 + 1], 0.0f);  // e = 0
}

TEST(HdrDecode, RunLengthScanlinesGiveTheirValues) {
  const uint32_t w = 300, h = 5;  // runs longer than 127, literals longer than 128
  std::vector<Rgbe> px;
  for (uint32_t y = 0; y < h; ++y) {
    for (uint32_t x = 0; x < w; ++x) {
      if (x < 140) px.push_back({100, 50, 25, uint8_t(130 + y)});
      else px.push_back({uint8_t(x * 7 + y), uint8_t(x * 13), uint8_t(x), 128});
    }
  }
  const std::vector<uint8_t> file = hdr_file(w, h, px, true);
  EXPECT_LT(file.size(), size_t(w) * h * 4);
  Result<ImageF> img = decode(file);
  ASSERT_TRUE(img.ok()) << img.error().message;
  expect_pixels(*img, w, h, px);
  // The same pixels flat, and a file mixing flat and run-length rows.
  Result<ImageF> flat = decode(hdr_file(w, h, px, false));
  ASSERT_TRUE(flat.ok()) << flat.error().message;
  EXPECT_EQ(flat->pixels, img->pixels);
}

TEST(HdrDecode, HeaderVariantsAndFiles) {
  const std::vector<Rgbe> px(8 * 2, Rgbe{64, 128, 255, 130});
  for (const std::string header : {"#?RGBE\n\n", "#?RADIANCE\r\nGAMMA=1\r\n\r\n", "#?RADIANCE\nSOFTWARE=x\n\n"}) {
    Result<ImageF> img = decode(hdr_file(8, 2, px, true, header));
    ASSERT_TRUE(img.ok()) << header << ": " << img.error().message;
    expect_pixels(*img, 8, 2, px);
  }
  const fs::path path = fs::path(::testing::TempDir()) / "environment_test_file.hdr";
  const std::vector<uint8_t> bytes = hdr_file(8, 2, px, true);
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  Result<ImageF> img = load_hdr_image(path.string());
  ASSERT_TRUE(img.ok()) << img.error().message;
  expect_pixels(*img, 8, 2, px);
  fs::remove(path);
  Result<ImageF> missing = load_hdr_image(path.string());
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::kIo);
  EXPECT_NE(missing.error().message.find(path.string()), std::string::npos);
  Result<ImageF> dir = load_hdr_image(::testing::TempDir());
  EXPECT_FALSE(dir.ok());
}

void expect_error(const std::vector<uint8_t>& bytes, const std::string& fragment) {
  Result<ImageF> img = decode(bytes, "bad.hdr");
  ASSERT_FALSE(img.ok()) << "expected an error with '" << fragment << "'";
  EXPECT_NE(img.error().message.find("bad.hdr"), std::string::npos) << img.error().message;
  EXPECT_NE(img.error().message.find(fragment), std::string::npos) << img.error().message;
}

std::vector<uint8_t> text(const std::string& s) { return {s.begin(), s.end()}; }

TEST(HdrDecode, MalformedFilesAreErrors) {
  expect_error({}, "empty");
  expect_error(text("P6\n3 2\n255\n"), "not a Radiance");
  expect_error(text("#?RADIANCE"), "truncated Radiance header");
  expect_error(text("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n"), "truncated Radiance header");
  expect_error(text("#?RADIANCE\n\n"), "no resolution line");
  expect_error(text("#?RADIANCE\n\nhello there\n"), "missing the resolution line");
  expect_error(text("#?RADIANCE\n\n-Y 2 +X\n"), "missing the resolution line");
  expect_error(text("#?RADIANCE\n\n-Y 2 +X 3x\n"), "missing the resolution line");
  expect_error(text("#?RADIANCE\n\n-Y -2 +X 3\n"), "missing the resolution line");
  expect_error(text("#?RADIANCE\n\n+Y 2 +X 3\n"), "orientation");
  expect_error(text("#?RADIANCE\n\n-Y 2 -X 3\n"), "orientation");
  expect_error(text("#?RADIANCE\n\n+X 3 -Y 2\n"), "orientation");
  expect_error(text("#?RADIANCE\nFORMAT=32-bit_rle_xyze\n\n-Y 2 +X 3\n"), "XYZE");
  expect_error(text("#?RADIANCE\n\n-Y 0 +X 3\n"), "0 pixels");
  expect_error(text("#?RADIANCE\n\n-Y 100000 +X 100000\n"), "over the limit");
  expect_error(text("#?RADIANCE\n\n-Y 999999999 +X 999999999\n"), "over the limit");
  expect_error(text("#?RADIANCE\n\n-Y 16384 +X 16384\n"), "over the limit");  // 2^28 pixels
  // Within the limits but far more pixels than bytes: refused before allocating.
  expect_error(text("#?RADIANCE\n\n-Y 8192 +X 16384\n\x02\x02\x40\x00"), "truncated");
  std::string long_header = "#?RADIANCE\n";
  long_header += std::string(70000, 'x');
  long_header += "\n\n-Y 1 +X 1\n";
  expect_error(text(long_header), "truncated Radiance header");

  const uint32_t w = 16;
  std::vector<Rgbe> px(w * 2);
  for (uint32_t i = 0; i < px.size(); ++i) px[i] = {uint8_t(i), uint8_t(3 * i), 7, 128};
  const std::vector<uint8_t> good = hdr_file(w, 2, px, true);
  ASSERT_TRUE(decode(good).ok());
  const size_t data_start = good.size() - (good.size() - std::string("#?RADIANCE\n# made by environment_test\nFORMAT=32-bit_rle_rgbe\nEXPOSURE=1.0\n\n-Y 2 +X 16\n").size());
  // Every cut of the file is an error, never a partial image.
  for (size_t cut = 0; cut < good.size(); ++cut) {
    Result<ImageF> img = decode(std::vector<uint8_t>(good.begin(), good.begin() + cut), "cut.hdr");
    EXPECT_FALSE(img.ok()) << "cut at " << cut;
    if (!img.ok()) {
      EXPECT_NE(img.error().message.find("cut.hdr"), std::string::npos);
    }
  }
  // Bad run lengths: a run past the row, a literal run of 0, a literal past the row.
  std::vector<uint8_t> bad = good;
  bad[data_start + 4] = 128 + 17;
  bad[data_start + 5] = 1;
  expect_error(bad, "bad run length");
  bad = good;
  bad[data_start + 4] = 0;
  expect_error(bad, "bad run length");
  bad = good;
  bad[data_start + 4] = 17;
  expect_error(bad, "bad run length");
  bad = good;
  bad[data_start + 3] = 15;  // marked 15 wide
  expect_error(bad, "marked 15 pixels wide");
}

TEST(HdrDecode, CorruptedBytesNeverCrash) {
  const uint32_t w = 40, h = 6;
  std::vector<Rgbe> px(w * h);
  for (uint32_t i = 0; i < px.size(); ++i) px[i] = {uint8_t(i % 7 * 30), uint8_t(i / 9), uint8_t(i & 0xF0), uint8_t(120 + i % 9)};
  const std::vector<uint8_t> good = hdr_file(w, h, px, true);
  const uint32_t seed = 20240607;
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937 rng(seed);
  int errors = 0;
  for (int iter = 0; iter < 400; ++iter) {
    std::vector<uint8_t> bytes = good;
    const int flips = 1 + int(rng() % 4);
    for (int f = 0; f < flips; ++f) bytes[rng() % bytes.size()] = uint8_t(rng());
    Result<ImageF> img = decode(bytes);
    if (img.ok()) {
      EXPECT_EQ(img->pixels.size(), size_t(img->width) * img->height * 4);
      for (float v : img->pixels) ASSERT_TRUE(std::isfinite(v) && v >= 0.0f);
    } else {
      ++errors;
    }
  }
  EXPECT_GT(errors, 0);
}

// ---- OpenEXR ------------------------------------------------------------

// An EXR in memory through tinyexr's writer: channels named in `names`
// (stored in that order), float input, stored as `stored` (HALF or FLOAT).
std::vector<uint8_t> exr_file(uint32_t w, uint32_t h, const std::vector<std::string>& names,
                              const std::vector<std::vector<float>>& planes, int stored, int compression) {
  const int n = int(names.size());
  std::vector<EXRChannelInfo> channels(static_cast<size_t>(n));
  std::vector<int> pixel_types(static_cast<size_t>(n), TINYEXR_PIXELTYPE_FLOAT);
  std::vector<int> requested(static_cast<size_t>(n), stored);
  std::vector<unsigned char*> ptrs(static_cast<size_t>(n));
  for (int c = 0; c < n; ++c) {
    std::memset(&channels[size_t(c)], 0, sizeof(EXRChannelInfo));
    std::strncpy(channels[size_t(c)].name, names[size_t(c)].c_str(), 255);
    ptrs[size_t(c)] = reinterpret_cast<unsigned char*>(const_cast<float*>(planes[size_t(c)].data()));
  }
  EXRHeader header;
  InitEXRHeader(&header);
  header.num_channels = n;
  header.channels = channels.data();
  header.pixel_types = pixel_types.data();
  header.requested_pixel_types = requested.data();
  header.compression_type = compression;
  EXRImage image;
  InitEXRImage(&image);
  image.num_channels = n;
  image.images = ptrs.data();
  image.width = int(w);
  image.height = int(h);
  unsigned char* mem = nullptr;
  const char* err = nullptr;
  const size_t size = SaveEXRImageToMemory(&image, &header, &mem, &err);
  if (err) FreeEXRErrorMessage(err);
  std::vector<uint8_t> out(mem, mem + size);
  std::free(mem);
  return out;
}

TEST(ExrDecode, HalfAndFloatRgbAndRgba) {
  const uint32_t w = 5, h = 3;
  std::vector<float> r(w * h), g(w * h), b(w * h), a(w * h);
  for (uint32_t i = 0; i < w * h; ++i) {
    r[i] = 0.25f * i;
    g[i] = 1000.0f + i;  // over 1: HDR
    b[i] = 1.0f / (i + 1);
    a[i] = 0.5f;
  }
  r[3] = std::nanf("");
  g[4] = -2.0f;
  b[5] = INFINITY;
  for (int stored : {TINYEXR_PIXELTYPE_FLOAT, TINYEXR_PIXELTYPE_HALF}) {
    for (int compression : {TINYEXR_COMPRESSIONTYPE_NONE, TINYEXR_COMPRESSIONTYPE_ZIP, TINYEXR_COMPRESSIONTYPE_PIZ}) {
      SCOPED_TRACE("stored " + std::to_string(stored) + " compression " + std::to_string(compression));
      const std::vector<uint8_t> rgba = exr_file(w, h, {"A", "B", "G", "R"}, {a, b, g, r}, stored, compression);
      ASSERT_FALSE(rgba.empty());
      Result<ImageF> img = decode(rgba, "test.exr");
      ASSERT_TRUE(img.ok()) << img.error().message;
      ASSERT_EQ(img->width, w);
      ASSERT_EQ(img->height, h);
      auto stored_value = [&](float v) {
        return stored == TINYEXR_PIXELTYPE_HALF ? half_to_float(float_to_half(v)) : v;
      };
      auto clean = [](float v) { return std::isfinite(v) && v > 0 ? v : 0.0f; };
      for (uint32_t i = 0; i < w * h; ++i) {
        EXPECT_EQ(img->pixels[4 * i + 0], clean(stored_value(r[i]))) << i;
        EXPECT_EQ(img->pixels[4 * i + 1], clean(stored_value(g[i]))) << i;
        EXPECT_EQ(img->pixels[4 * i + 2], clean(stored_value(b[i]))) << i;
        EXPECT_EQ(img->pixels[4 * i + 3], 0.5f) << i;
      }
      const std::vector<uint8_t> rgb = exr_file(w, h, {"B", "G", "R"}, {b, g, r}, stored, compression);
      Result<ImageF> img3 = decode(rgb, "test.exr");
      ASSERT_TRUE(img3.ok()) << img3.error().message;
      for (uint32_t i = 0; i < w * h; ++i) {
        EXPECT_EQ(img3->pixels[4 * i + 1], clean(stored_value(g[i])));
        EXPECT_EQ(img3->pixels[4 * i + 3], 1.0f);
      }
    }
  }
  // A lone Y channel is grey.
  const std::vector<uint8_t> grey = exr_file(w, h, {"Y"}, {b}, TINYEXR_PIXELTYPE_FLOAT, TINYEXR_COMPRESSIONTYPE_NONE);
  Result<ImageF> img = decode(grey, "grey.exr");
  ASSERT_TRUE(img.ok()) << img.error().message;
  EXPECT_EQ(img->pixels[4 * 1 + 0], b[1]);
  EXPECT_EQ(img->pixels[4 * 1 + 2], b[1]);
}

TEST(ExrDecode, BrokenFilesAreErrors) {
  const uint32_t w = 7, h = 9;
  std::vector<float> plane(w * h);
  for (uint32_t i = 0; i < w * h; ++i) plane[i] = float(i) * 0.1f;
  for (int compression : {TINYEXR_COMPRESSIONTYPE_NONE, TINYEXR_COMPRESSIONTYPE_ZIP}) {
    const std::vector<uint8_t> good =
        exr_file(w, h, {"B", "G", "R"}, {plane, plane, plane}, TINYEXR_PIXELTYPE_HALF, compression);
    ASSERT_TRUE(decode(good, "good.exr").ok());
    for (size_t cut = 0; cut < good.size(); ++cut) {
      Result<ImageF> img = decode(std::vector<uint8_t>(good.begin(), good.begin() + cut), "cut.exr");
      EXPECT_FALSE(img.ok()) << "cut at " << cut << " of " << good.size();
      if (!img.ok()) {
        EXPECT_NE(img.error().message.find("cut.exr"), std::string::npos) << img.error().message;
      }
    }
    const uint32_t seed = 777 + uint32_t(compression);
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937 rng(seed);
    for (int iter = 0; iter < 300; ++iter) {
      std::vector<uint8_t> bytes = good;
      const int flips = 1 + int(rng() % 3);
      for (int f = 0; f < flips; ++f) bytes[4 + rng() % (bytes.size() - 4)] = uint8_t(rng());
      Result<ImageF> img = decode(bytes, "mutated.exr");
      if (img.ok()) {
        ASSERT_EQ(img->pixels.size(), size_t(img->width) * img->height * 4);
        for (float v : img->pixels) ASSERT_TRUE(std::isfinite(v) && v >= 0.0f);
      }
    }
  }
  // A huge data window, patched into a good file's header.
  std::vector<uint8_t> huge =
      exr_file(w, h, {"B", "G", "R"}, {plane, plane, plane}, TINYEXR_PIXELTYPE_FLOAT, TINYEXR_COMPRESSIONTYPE_NONE);
  const std::string key = std::string("dataWindow") + '\0' + "box2i" + '\0';
  auto it = std::search(huge.begin(), huge.end(), key.begin(), key.end());
  ASSERT_NE(it, huge.end());
  const size_t box = size_t(it - huge.begin()) + key.size() + 4;  // after the attribute's size
  const int32_t big = 100000;
  std::memcpy(&huge[box + 8], &big, 4);  // max_x
  Result<ImageF> img = decode(huge, "huge.exr");
  ASSERT_FALSE(img.ok());
  EXPECT_NE(img.error().message.find("huge.exr"), std::string::npos);
  // No colour channels.
  const std::vector<uint8_t> depth = exr_file(w, h, {"Z"}, {plane}, TINYEXR_PIXELTYPE_FLOAT, TINYEXR_COMPRESSIONTYPE_NONE);
  img = decode(depth, "depth.exr");
  ASSERT_FALSE(img.ok());
  EXPECT_NE(img.error().message.find("no R, G, B"), std::string::npos) << img.error().message;
  // The magic alone.
  img = decode({0x76, 0x2F, 0x31, 0x01}, "magic.exr");
  EXPECT_FALSE(img.ok());
}

}  // namespace
}  // namespace tessera::scene::environment_fixture
