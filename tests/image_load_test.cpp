// Tests of reading image files (src/present/jpeg.cpp, image_load.cpp):
// JPEGs made here with libjpeg's compressor (colour, greyscale, progressive,
// CMYK) decode to the size and, within JPEG's loss, the colours encoded;
// load_image tells PNG from JPEG by content and round-trips a PNG exactly;
// every bad file (missing, a directory, empty, random, truncated, oversized,
// mutated) gives an Error, never a crash or a partial image.
#include <cstdio>  // before jpeglib.h, which uses FILE and size_t

#include <gtest/gtest.h>
#include <jpeglib.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <span>
#include <string>
#include <vector>

#include "tessera/image.hpp"

namespace tessera {
namespace {

namespace fs = std::filesystem;

struct JpegSpec {
  uint32_t width = 0;
  uint32_t height = 0;
  int components = 3;                  // 1, 3 or 4, matching in_color_space
  J_COLOR_SPACE in_color_space = JCS_RGB;
  J_COLOR_SPACE jpeg_color_space = JCS_UNKNOWN;  // JCS_UNKNOWN: libjpeg's default for the input
  bool progressive = false;
  bool full_chroma = false;            // 4:4:4 instead of libjpeg's default 4:2:0
  int quality = 95;
};

// Encodes `samples` (spec.components per pixel, rows top first) into JPEG
// bytes in memory. The compressor keeps libjpeg's default error handler,
// which exits: these inputs are valid, so an exit here is a bug in the test
// and still fails it.
std::vector<uint8_t> encode_jpeg(const JpegSpec& spec, const std::vector<uint8_t>& samples) {
  jpeg_compress_struct cinfo{};
  jpeg_error_mgr err{};
  cinfo.err = jpeg_std_error(&err);
  jpeg_create_compress(&cinfo);
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  jpeg_mem_dest(&cinfo, &buffer, &size);
  cinfo.image_width = spec.width;
  cinfo.image_height = spec.height;
  cinfo.input_components = spec.components;
  cinfo.in_color_space = spec.in_color_space;
  jpeg_set_defaults(&cinfo);
  if (spec.jpeg_color_space != JCS_UNKNOWN) jpeg_set_colorspace(&cinfo, spec.jpeg_color_space);
  jpeg_set_quality(&cinfo, spec.quality, TRUE);
  if (spec.full_chroma) {
    for (int c = 0; c < cinfo.num_components; ++c) {
      cinfo.comp_info[c].h_samp_factor = 1;
      cinfo.comp_info[c].v_samp_factor = 1;
    }
  }
  if (spec.progressive) jpeg_simple_progression(&cinfo);
  jpeg_start_compress(&cinfo, TRUE);
  const size_t stride = size_t(spec.width) * spec.components;
  while (cinfo.next_scanline < cinfo.image_height) {
    JSAMPROW row = const_cast<uint8_t*>(samples.data()) + cinfo.next_scanline * stride;
    jpeg_write_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_compress(&cinfo);
  jpeg_destroy_compress(&cinfo);
  std::vector<uint8_t> bytes(buffer, buffer + size);
  std::free(buffer);
  return bytes;
}

std::vector<uint8_t> flat_samples(uint32_t width, uint32_t height, std::vector<uint8_t> pixel) {
  std::vector<uint8_t> samples;
  samples.reserve(size_t(width) * height * pixel.size());
  for (size_t i = 0; i < size_t(width) * height; ++i) samples.insert(samples.end(), pixel.begin(), pixel.end());
  return samples;
}

// A smooth RGB gradient: red across, green down, blue constant. Smooth so
// that JPEG's loss stays small and a fixed tolerance holds.
std::vector<uint8_t> gradient_samples(uint32_t width, uint32_t height) {
  std::vector<uint8_t> samples;
  for (uint32_t y = 0; y < height; ++y) {
    for (uint32_t x = 0; x < width; ++x) {
      samples.push_back(uint8_t(x * 255 / (width - 1)));
      samples.push_back(uint8_t(y * 255 / (height - 1)));
      samples.push_back(128);
    }
  }
  return samples;
}

bool has_marker(const std::vector<uint8_t>& bytes, uint8_t marker) {
  for (size_t i = 0; i + 1 < bytes.size(); ++i) {
    if (bytes[i] == 0xFF && bytes[i + 1] == marker) return true;
  }
  return false;
}

// The largest difference between a decoded RGBA image and RGB (or grey)
// samples, over the colour channels; -1 if any alpha is not 255.
int max_rgb_difference(const Image& image, const std::vector<uint8_t>& samples, int components) {
  int worst = 0;
  for (size_t i = 0; i < size_t(image.width) * image.height; ++i) {
    if (image.pixels[4 * i + 3] != 255) return -1;
    for (int c = 0; c < 3; ++c) {
      const int expected = samples[i * components + (components == 1 ? 0 : c)];
      worst = std::max(worst, std::abs(int(image.pixels[4 * i + c]) - expected));
    }
  }
  return worst;
}

// A fresh folder under GoogleTest's temporary directory per test, removed
// afterwards.
class ImageLoad : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "-" + info->name();
    std::replace(name.begin(), name.end(), '/', '_');
    dir_ = fs::path(::testing::TempDir()) /
           ("tessera-image-load-" + std::to_string(long(::getpid())) + "-" + name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string path(const std::string& file) const { return (dir_ / file).string(); }

  std::string write(const std::string& file, const std::vector<uint8_t>& bytes) const {
    const std::string p = path(file);
    std::ofstream out(p, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    EXPECT_TRUE(out.good()) << p;
    return p;
  }

  fs::path dir_;
};

// Expects `result` to be an error of `code` whose message contains every
// string in `parts`.
void expect_error(const Result<Image>& result, ErrorCode code, const std::vector<std::string>& parts) {
  ASSERT_FALSE(result.ok()) << "decoded a " << result.value().width << " x " << result.value().height
                            << " image";
  EXPECT_EQ(result.error().code, code) << result.error().message;
  for (const std::string& part : parts) {
    EXPECT_NE(result.error().message.find(part), std::string::npos)
        << "'" << result.error().message << "' lacks '" << part << "'";
  }
}

// Flat colours: JPEG's DC terms are quantized, so a flat image decodes
// within a few steps; 3 of 255 at quality 95.
TEST_F(ImageLoad, FlatColourJpegDecodesToItsColour) {
  // 37 x 23: not a whole number of 16 x 16 MCUs, so the edge blocks count.
  const JpegSpec spec{.width = 37, .height = 23};
  const std::vector<uint8_t> samples = flat_samples(37, 23, {200, 60, 30});
  const std::string p = write("flat.jpg", encode_jpeg(spec, samples));
  Result<Image> image = load_jpeg(p);
  ASSERT_TRUE(image.ok()) << image.error().message;
  EXPECT_EQ(image->width, 37u);
  EXPECT_EQ(image->height, 23u);
  EXPECT_EQ(image->channels, 4u);
  ASSERT_EQ(image->pixels.size(), size_t(37) * 23 * 4);
  const int diff = max_rgb_difference(*image, samples, 3);
  EXPECT_GE(diff, 0) << "alpha is not 255 everywhere";
  EXPECT_LE(diff, 3);
}

TEST_F(ImageLoad, GreyscaleJpegDecodesToGreyRgba) {
  const JpegSpec spec{.width = 20, .height = 9, .components = 1, .in_color_space = JCS_GRAYSCALE};
  const std::vector<uint8_t> samples = flat_samples(20, 9, {77});
  const std::string p = write("grey.jpg", encode_jpeg(spec, samples));
  Result<Image> image = load_jpeg(p);
  ASSERT_TRUE(image.ok()) << image.error().message;
  EXPECT_EQ(image->width, 20u);
  EXPECT_EQ(image->height, 9u);
  const int diff = max_rgb_difference(*image, samples, 1);
  EXPECT_GE(diff, 0) << "alpha is not 255 everywhere";
  EXPECT_LE(diff, 2);
  for (size_t i = 0; i < size_t(20) * 9; ++i) {
    ASSERT_EQ(image->pixels[4 * i], image->pixels[4 * i + 1]) << "pixel " << i;
    ASSERT_EQ(image->pixels[4 * i], image->pixels[4 * i + 2]) << "pixel " << i;
  }
}

// Progressive files are decoded whole before the first row comes out, a
// different path through libjpeg from baseline ones. A smooth gradient at
// quality 95 without chroma subsampling stays within 6 of its samples.
TEST_F(ImageLoad, ProgressiveJpegsDecode) {
  for (const bool grey : {false, true}) {
    SCOPED_TRACE(grey ? "greyscale" : "colour");
    JpegSpec spec{.width = 64, .height = 48, .progressive = true, .full_chroma = true};
    std::vector<uint8_t> samples = gradient_samples(64, 48);
    if (grey) {
      spec.components = 1;
      spec.in_color_space = JCS_GRAYSCALE;
      std::vector<uint8_t> luma;
      for (size_t i = 0; i < samples.size(); i += 3) luma.push_back(samples[i]);
      samples = luma;
    }
    const std::vector<uint8_t> bytes = encode_jpeg(spec, samples);
    ASSERT_TRUE(has_marker(bytes, 0xC2)) << "the encoder did not write a progressive SOF2";
    const std::string p = write("progressive.jpg", bytes);
    Result<Image> image = load_jpeg(p);
    ASSERT_TRUE(image.ok()) << image.error().message;
    EXPECT_EQ(image->width, 64u);
    EXPECT_EQ(image->height, 48u);
    const int diff = max_rgb_difference(*image, samples, spec.components);
    EXPECT_GE(diff, 0) << "alpha is not 255 everywhere";
    EXPECT_LE(diff, 6);
  }
}

// Row 0 is the top and column 0 the left: quadrants of four colours, each
// 16 x 16 so that no 4:2:0 block straddles two, come back where they were.
TEST_F(ImageLoad, JpegKeepsOrientation) {
  const uint8_t colours[4][3] = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {255, 255, 255}};
  std::vector<uint8_t> samples;
  for (uint32_t y = 0; y < 32; ++y) {
    for (uint32_t x = 0; x < 32; ++x) {
      const uint8_t* c = colours[(y / 16) * 2 + x / 16];
      samples.insert(samples.end(), c, c + 3);
    }
  }
  const std::string p = write("quadrants.jpg", encode_jpeg({.width = 32, .height = 32}, samples));
  Result<Image> image = load_jpeg(p);
  ASSERT_TRUE(image.ok()) << image.error().message;
  // Sampled away from the edges, where JPEG's ringing is small.
  const int probes[4][2] = {{4, 4}, {27, 4}, {4, 27}, {27, 27}};
  for (const auto& [x, y] : probes) {
    const uint8_t* c = colours[(y / 16) * 2 + x / 16];
    const uint8_t* got = image->row(uint32_t(y)) + 4 * x;
    for (int ch = 0; ch < 3; ++ch) {
      EXPECT_NEAR(int(got[ch]), int(c[ch]), 24) << "pixel (" << x << ", " << y << ") channel " << ch;
    }
  }
}

// CMYK as Photoshop writes it (Adobe marker, channels stored inverted):
// stored (255 - C, 255 - M, 255 - Y, 255 - K). Cyan 0.2, magenta 0.6,
// yellow 0, black 0.25 is RGB (0.8, 0.4, 1.0) x 0.75 = (153, 77, 191). The
// same through YCCK, which libjpeg turns back into CMYK.
TEST_F(ImageLoad, CmykAndYcckJpegsDecodeToRgb) {
  const std::vector<uint8_t> samples = flat_samples(16, 16, {204, 102, 255, 191});
  for (const J_COLOR_SPACE space : {JCS_CMYK, JCS_YCCK}) {
    SCOPED_TRACE(space == JCS_CMYK ? "CMYK" : "YCCK");
    const JpegSpec spec{.width = 16, .height = 16, .components = 4, .in_color_space = JCS_CMYK,
                        .jpeg_color_space = space, .full_chroma = true};
    const std::vector<uint8_t> bytes = encode_jpeg(spec, samples);
    ASSERT_TRUE(has_marker(bytes, 0xEE)) << "no Adobe APP14 marker";
    const std::string p = write("cmyk.jpg", bytes);
    Result<Image> image = load_jpeg(p);
    ASSERT_TRUE(image.ok()) << image.error().message;
    const std::vector<uint8_t> rgb = flat_samples(16, 16, {153, 77, 191});
    const int diff = max_rgb_difference(*image, rgb, 3);
    EXPECT_GE(diff, 0) << "alpha is not 255 everywhere";
    EXPECT_LE(diff, 4);
  }
}

TEST_F(ImageLoad, LoadImageReadsJpegsByContent) {
  const std::vector<uint8_t> samples = gradient_samples(24, 16);
  // Named .png on purpose: the bytes decide, not the name.
  const std::string p = write("really-a-jpeg.png", encode_jpeg({.width = 24, .height = 16}, samples));
  Result<Image> via_image = load_image(p);
  Result<Image> via_jpeg = load_jpeg(p);
  ASSERT_TRUE(via_image.ok()) << via_image.error().message;
  ASSERT_TRUE(via_jpeg.ok()) << via_jpeg.error().message;
  EXPECT_EQ(via_image->width, 24u);
  EXPECT_EQ(via_image->height, 16u);
  EXPECT_EQ(via_image->pixels, via_jpeg->pixels);
}

// PNG is lossless: an RGBA image saved by save_png comes back bit for bit,
// and an RGB one with alpha 255 added.
TEST_F(ImageLoad, LoadImageRoundTripsPngExactly) {
  Image rgba{.width = 19, .height = 7, .channels = 4};
  uint32_t state = 12345;
  for (size_t i = 0; i < size_t(19) * 7 * 4; ++i) {
    state = state * 1664525u + 1013904223u;
    rgba.pixels.push_back(uint8_t(state >> 24));
  }
  const std::string p = path("noise.png");
  ASSERT_TRUE(save_png(rgba, p).ok());
  Result<Image> loaded = load_image(p);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->width, rgba.width);
  EXPECT_EQ(loaded->height, rgba.height);
  EXPECT_EQ(loaded->channels, 4u);
  EXPECT_EQ(loaded->pixels, rgba.pixels);

  Image rgb{.width = 3, .height = 2, .channels = 3, .pixels = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18}};
  const std::string p3 = path("rgb.png");
  ASSERT_TRUE(save_png(rgb, p3).ok());
  Result<Image> loaded3 = load_image(p3);
  ASSERT_TRUE(loaded3.ok()) << loaded3.error().message;
  const std::vector<uint8_t> expected = {1, 2, 3, 255, 4, 5, 6, 255, 7, 8, 9, 255,
                                         10, 11, 12, 255, 13, 14, 15, 255, 16, 17, 18, 255};
  EXPECT_EQ(loaded3->pixels, expected);
}

TEST_F(ImageLoad, MissingFileNamesPathAndReason) {
  const std::string p = path("no-such-file.jpg");
  expect_error(load_jpeg(p), ErrorCode::kIo, {p, "No such file or directory"});
  expect_error(load_image(p), ErrorCode::kIo, {p, "No such file or directory"});
}

TEST_F(ImageLoad, DirectoryIsRefused) {
  const std::string p = path("a-directory.jpg");
  fs::create_directories(p);
  expect_error(load_jpeg(p), ErrorCode::kIo, {p, "Is a directory"});
  expect_error(load_image(p), ErrorCode::kIo, {p, "Is a directory"});
}

TEST_F(ImageLoad, UnreadableFileNamesPathAndReason) {
  if (::geteuid() == 0) GTEST_SKIP() << "root reads files whatever their permissions";
  const std::string p = write("locked.jpg", encode_jpeg({.width = 8, .height = 8}, flat_samples(8, 8, {1, 2, 3})));
  fs::permissions(p, fs::perms::none);
  expect_error(load_jpeg(p), ErrorCode::kIo, {p, "Permission denied"});
  expect_error(load_image(p), ErrorCode::kIo, {p, "Permission denied"});
}

TEST_F(ImageLoad, EmptyFileIsAnError) {
  const std::string p = write("empty.jpg", {});
  expect_error(load_image(p), ErrorCode::kMalformed, {p, "empty"});
  expect_error(load_jpeg(p), ErrorCode::kMalformed, {p, "empty"});
}

TEST_F(ImageLoad, RandomBytesAreNotAnImage) {
  std::vector<uint8_t> bytes;
  uint32_t state = 99;
  for (int i = 0; i < 4096; ++i) {
    state = state * 1664525u + 1013904223u;
    bytes.push_back(uint8_t(state >> 24));
  }
  bytes[0] = 0x42;  // neither signature, whatever the generator gives
  const std::string p = write("random.bin", bytes);
  expect_error(load_image(p), ErrorCode::kMalformed, {p, "not a PNG or JPEG file"});
  expect_error(load_jpeg(p), ErrorCode::kMalformed, {p, "not a valid JPEG"});
  // Shorter than either signature.
  const std::string two = write("two.bin", {0xFF, 0xD8});
  expect_error(load_image(two), ErrorCode::kMalformed, {two, "not a PNG or JPEG file"});
}

TEST_F(ImageLoad, PngSignatureThenGarbageIsAnError) {
  std::vector<uint8_t> bytes = {0x89, 0x50, 0x4E, 0x47, 0x0D, 0x0A, 0x1A, 0x0A};
  for (int i = 0; i < 200; ++i) bytes.push_back(uint8_t(i * 37 + 11));
  const std::string p = write("garbage.png", bytes);
  expect_error(load_image(p), ErrorCode::kMalformed, {p, "not a valid PNG"});
}

// libjpeg only warns about a truncated file and fills the rest with grey;
// here every cut, in the header, in the scans or just before EOI, must be
// an error.
TEST_F(ImageLoad, TruncatedJpegIsAnError) {
  for (const bool progressive : {false, true}) {
    SCOPED_TRACE(progressive ? "progressive" : "baseline");
    const std::vector<uint8_t> full =
        encode_jpeg({.width = 48, .height = 40, .progressive = progressive}, gradient_samples(48, 40));
    ASSERT_GT(full.size(), 400u);
    ASSERT_TRUE(load_jpeg(write("full.jpg", full)).ok());
    const size_t n = full.size();
    for (const size_t length : {size_t(1), size_t(2), size_t(3), size_t(4), size_t(20), size_t(100),
                                size_t(300), n / 2, n - 100, n - 10, n - 3, n - 2, n - 1}) {
      SCOPED_TRACE("cut at " + std::to_string(length) + " of " + std::to_string(n));
      const std::string p =
          write("cut.jpg", std::vector<uint8_t>(full.begin(), full.begin() + std::ptrdiff_t(length)));
      const Result<Image> via_jpeg = load_jpeg(p);
      ASSERT_FALSE(via_jpeg.ok());
      EXPECT_EQ(via_jpeg.error().code, ErrorCode::kMalformed) << via_jpeg.error().message;
      EXPECT_NE(via_jpeg.error().message.find(p), std::string::npos) << via_jpeg.error().message;
      EXPECT_FALSE(load_image(p).ok());
    }
  }
}

// The offset of the first SOF0 or SOF2 marker.
size_t sof_offset(const std::vector<uint8_t>& bytes) {
  for (size_t i = 0; i + 8 < bytes.size(); ++i) {
    if (bytes[i] == 0xFF && (bytes[i + 1] == 0xC0 || bytes[i + 1] == 0xC2)) return i;
  }
  ADD_FAILURE() << "no SOF0 or SOF2 marker";
  return 0;
}

// Rewrites the height and width in the SOF (after FF Cn: length, precision,
// then height and width, 16 bits big-endian each).
std::vector<uint8_t> with_size(std::vector<uint8_t> bytes, uint16_t width, uint16_t height) {
  const size_t i = sof_offset(bytes);
  bytes[i + 5] = uint8_t(height >> 8);
  bytes[i + 6] = uint8_t(height);
  bytes[i + 7] = uint8_t(width >> 8);
  bytes[i + 8] = uint8_t(width);
  return bytes;
}

// The size cap is checked on the header, before anything is allocated. A
// SOF stores each dimension in 16 bits, so 65535 is the most a file can
// claim (70000 cannot be written); libjpeg itself refuses past 65500, and
// Tessera past 16384, with kInvalidSize either way.
TEST_F(ImageLoad, OversizedJpegIsRefusedByTheSizeCap) {
  const std::vector<uint8_t> small = encode_jpeg({.width = 16, .height = 16}, flat_samples(16, 16, {9, 9, 9}));
  const struct {
    uint16_t width, height;
  } sizes[] = {{20000, 20000}, {65535, 65535}, {16385, 16}, {16, 16385}, {65000, 8}};
  for (const auto& size : sizes) {
    SCOPED_TRACE(std::to_string(size.width) + " x " + std::to_string(size.height));
    const std::string p = write("huge.jpg", with_size(small, size.width, size.height));
    expect_error(load_jpeg(p), ErrorCode::kInvalidSize, {p, "16384"});
    expect_error(load_image(p), ErrorCode::kInvalidSize, {p, "16384"});
  }
  // At the cap in one direction is accepted as far as the size goes; the
  // data then runs out, which is a different error.
  const std::string p = write("wide.jpg", with_size(small, 16384, 16));
  expect_error(load_jpeg(p), ErrorCode::kMalformed, {p});
}

// Seeded random byte changes to a valid file: each decode must end in an
// image of the header's size or an Error, never a crash (the sanitizer
// build runs this too). The SOF's four size bytes are left alone: a changed
// size is tested above, and a file claiming 16000 x 16000 would make each
// trial allocate and clear a gigabyte.
TEST_F(ImageLoad, MutatedJpegsNeverCrash) {
  const uint32_t seed = 20240611;
  SCOPED_TRACE("seed " + std::to_string(seed));
  for (const bool progressive : {false, true}) {
    const std::vector<uint8_t> valid =
        encode_jpeg({.width = 40, .height = 24, .progressive = progressive}, gradient_samples(40, 24));
    const size_t size_bytes = sof_offset(valid) + 5;
    uint32_t state = seed + (progressive ? 1u : 0u);
    auto next = [&] {
      state = state * 1664525u + 1013904223u;
      return state >> 8;
    };
    for (int trial = 0; trial < 150; ++trial) {
      std::vector<uint8_t> bytes = valid;
      const int changes = 1 + int(next() % 4);
      for (int c = 0; c < changes; ++c) {
        const size_t at = 2 + next() % (bytes.size() - 2);
        if (at < size_bytes || at >= size_bytes + 4) bytes[at] = uint8_t(next());
      }
      const Result<Image> image = load_jpeg(write("mutated.jpg", bytes));
      if (image.ok()) {
        EXPECT_EQ(image->pixels.size(), size_t(image->width) * image->height * 4) << "trial " << trial;
      } else {
        EXPECT_FALSE(image.error().message.empty()) << "trial " << trial;
      }
    }
  }
}


std::span<const std::byte> byte_span(const std::vector<uint8_t>& v) {
  return {reinterpret_cast<const std::byte*>(v.data()), v.size()};
}

// decode_image reads the same bytes as the file functions, to the same
// pixels: a JPEG and a PNG, each compared bit for bit with load_image of
// the same bytes written to a file.
TEST_F(ImageLoad, DecodeImageFromMemoryMatchesTheFileReaders) {
  const std::vector<uint8_t> jpeg = encode_jpeg({.width = 37, .height = 23}, gradient_samples(37, 23));
  const Result<Image> from_memory = decode_image(byte_span(jpeg), "gradient.jpg");
  ASSERT_TRUE(from_memory.ok()) << from_memory.error().message;
  const Result<Image> from_file = load_image(write("gradient.jpg", jpeg));
  ASSERT_TRUE(from_file.ok()) << from_file.error().message;
  EXPECT_EQ(from_memory->width, 37u);
  EXPECT_EQ(from_memory->height, 23u);
  EXPECT_EQ(from_memory->channels, 4u);
  EXPECT_EQ(from_memory->pixels, from_file->pixels);

  Image rgba{.width = 5, .height = 3, .channels = 4};
  for (uint32_t i = 0; i < 5 * 3 * 4; ++i) rgba.pixels.push_back(uint8_t(i * 17 + 3));
  const std::string png_path = path("pattern.png");
  ASSERT_TRUE(save_png(rgba, png_path).ok());
  std::ifstream in(png_path, std::ios::binary);
  const std::vector<uint8_t> png{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const Result<Image> png_image = decode_image(byte_span(png), "pattern.png");
  ASSERT_TRUE(png_image.ok()) << png_image.error().message;
  EXPECT_EQ(png_image->width, 5u);
  EXPECT_EQ(png_image->height, 3u);
  EXPECT_EQ(png_image->pixels, rgba.pixels);
}

TEST_F(ImageLoad, DecodeImageErrorsNameTheImage) {
  expect_error(decode_image({}, "empty.png"), ErrorCode::kMalformed, {"empty.png", "empty"});
  const std::vector<uint8_t> text = {'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd'};
  expect_error(decode_image(byte_span(text), "image 3"), ErrorCode::kMalformed, {"image 3", "not a PNG or JPEG"});

  const std::vector<uint8_t> jpeg = encode_jpeg({.width = 16, .height = 16}, flat_samples(16, 16, {1, 2, 3}));
  for (size_t cut : {size_t(3), size_t(20), jpeg.size() / 2, jpeg.size() - 1}) {
    SCOPED_TRACE(cut);
    const std::vector<uint8_t> part(jpeg.begin(), jpeg.begin() + long(cut));
    expect_error(decode_image(byte_span(part), "cut.jpg"), ErrorCode::kMalformed, {"cut.jpg"});
  }
  Image grey{.width = 4, .height = 4, .channels = 1, .pixels = std::vector<uint8_t>(16, 7)};
  ASSERT_TRUE(save_png(grey, path("grey.png")).ok());
  std::ifstream in(path("grey.png"), std::ios::binary);
  const std::vector<uint8_t> png{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  for (size_t cut : {size_t(8), size_t(30), png.size() - 5}) {
    SCOPED_TRACE(cut);
    const std::vector<uint8_t> part(png.begin(), png.begin() + long(cut));
    expect_error(decode_image(byte_span(part), "cut.png"), ErrorCode::kMalformed, {"cut.png"});
  }
}

// The caller's size limit is checked on the header, below the 16384 cap.
TEST_F(ImageLoad, DecodeImageRefusesImagesOverTheCallersLimit) {
  const std::vector<uint8_t> jpeg = encode_jpeg({.width = 40, .height = 24}, gradient_samples(40, 24));
  expect_error(decode_image(byte_span(jpeg), "wide.jpg", 32), ErrorCode::kInvalidSize, {"wide.jpg", "32"});
  EXPECT_TRUE(decode_image(byte_span(jpeg), "wide.jpg", 40).ok());
  Image rgba{.width = 40, .height = 3, .channels = 4, .pixels = std::vector<uint8_t>(40 * 3 * 4, 200)};
  ASSERT_TRUE(save_png(rgba, path("wide.png")).ok());
  std::ifstream in(path("wide.png"), std::ios::binary);
  const std::vector<uint8_t> png{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  expect_error(decode_image(byte_span(png), "wide.png", 39), ErrorCode::kInvalidSize, {"wide.png", "39"});
  EXPECT_TRUE(decode_image(byte_span(png), "wide.png", 40).ok());
  // A huge JPEG header from memory: refused before allocating, as from a file.
  expect_error(decode_image(byte_span(with_size(jpeg, 60000, 60000)), "huge.jpg"), ErrorCode::kInvalidSize,
               {"huge.jpg", "16384"});
}

}  // namespace
}  // namespace tessera
