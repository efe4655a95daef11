// Tests of the PNG files (src/present/png.cpp) and of the image comparison
// helpers the golden tests rely on (tests/support/image_compare.cpp): exact
// round trips, every bad input giving its error code and a message rather
// than a crash, and the diff, PSNR and golden-file logic.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "support/image_compare.hpp"
#include "support/png_bytes.hpp"
#include "tessera/image.hpp"

namespace tessera {
namespace {

namespace fs = std::filesystem;
using test::compare_images;
using test::ImageDiff;
using test::Tolerance;

// A fresh folder per test, removed afterwards; the update-goldens variable
// is cleared so that a run with it set cannot change what these tests see.
class ImageFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "-" + info->name();
    for (char& c : name) {
      if (c == '/') c = '_';
    }
    dir_ = fs::temp_directory_path() /
           ("tessera-image-test-" + std::to_string(long(::getpid())) + "-" + name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    if (const char* v = std::getenv("TESSERA_UPDATE_GOLDENS")) saved_update_ = std::string(v);
    ::unsetenv("TESSERA_UPDATE_GOLDENS");
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
    if (saved_update_) ::setenv("TESSERA_UPDATE_GOLDENS", saved_update_->c_str(), 1);
  }
  std::string path(const std::string& file) const { return (dir_ / file).string(); }

  fs::path dir_;
  std::optional<std::string> saved_update_;
};

// Deterministic bytes covering the whole 0..255 range.
Image make_noise_image(uint32_t width, uint32_t height, uint32_t channels, uint32_t seed) {
  Image image;
  image.width = width;
  image.height = height;
  image.channels = channels;
  image.pixels.resize(size_t(width) * height * channels);
  uint32_t state = seed * 2654435761u + 1u;
  for (uint8_t& b : image.pixels) {
    state = state * 1664525u + 1013904223u;
    b = uint8_t(state >> 24);
  }
  return image;
}

Image make_flat_image(uint32_t width, uint32_t height, uint32_t channels, uint8_t value) {
  Image image;
  image.width = width;
  image.height = height;
  image.channels = channels;
  image.pixels.assign(size_t(width) * height * channels, value);
  return image;
}

std::vector<uint8_t> read_bytes(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::string& file, const std::vector<uint8_t>& bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

using test::crc32;
using test::png_header_only;
using test::put_be32;

template <class T>
void expect_error(const Result<T>& result, ErrorCode code, const std::string& what) {
  ASSERT_FALSE(result.ok()) << what << ": loaded instead of failing";
  EXPECT_EQ(result.error().code, code) << what << ": " << result.error().message;
  EXPECT_FALSE(result.error().message.empty()) << what;
}

void expect_error(const Status& status, ErrorCode code, const std::string& what) {
  ASSERT_FALSE(status.ok()) << what << ": saved instead of failing";
  EXPECT_EQ(status.error().code, code) << what << ": " << status.error().message;
  EXPECT_FALSE(status.error().message.empty()) << what;
}

// ---- PNG round trips ----

struct RoundTripCase {
  uint32_t channels, width, height;
};

class PngRoundTrip : public ImageFiles, public ::testing::WithParamInterface<RoundTripCase> {};

TEST_P(PngRoundTrip, LoadsBackTheSavedPixelsAsRgba) {
  const RoundTripCase c = GetParam();
  const Image saved = make_noise_image(c.width, c.height, c.channels, c.width * 31 + c.channels);
  const std::string file = path("round.png");
  Status status = save_png(saved, file);
  ASSERT_TRUE(status.ok()) << status.error().message;

  Result<Image> loaded = load_png(file);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  ASSERT_EQ(loaded->width, c.width);
  ASSERT_EQ(loaded->height, c.height);
  ASSERT_EQ(loaded->channels, 4u);
  ASSERT_EQ(loaded->pixels.size(), size_t(c.width) * c.height * 4);

  // Grey expands to equal RGB, and images without alpha load opaque.
  for (size_t i = 0; i < size_t(c.width) * c.height; ++i) {
    const uint8_t* src = saved.pixels.data() + i * c.channels;
    const uint8_t* got = loaded->pixels.data() + i * 4;
    const uint8_t want[4] = {src[0], c.channels == 1 ? src[0] : src[1],
                             c.channels == 1 ? src[0] : src[2], c.channels == 4 ? src[3] : uint8_t(255)};
    for (int ch = 0; ch < 4; ++ch) {
      ASSERT_EQ(got[ch], want[ch]) << "pixel " << i << " channel " << ch;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    ChannelsAndSizes, PngRoundTrip,
    ::testing::Values(RoundTripCase{1, 1, 1}, RoundTripCase{3, 1, 1}, RoundTripCase{4, 1, 1},
                      RoundTripCase{1, 37, 5}, RoundTripCase{3, 37, 5}, RoundTripCase{4, 37, 5},
                      RoundTripCase{4, 5, 37}, RoundTripCase{3, 256, 3}),
    [](const ::testing::TestParamInfo<RoundTripCase>& param_info) {
      const RoundTripCase& c = param_info.param;
      return std::to_string(c.width) + "x" + std::to_string(c.height) + "x" +
             std::to_string(c.channels);
    });

// ---- Saving ----

TEST_F(ImageFiles, SaveReplacesAnExistingFileAndLeavesNoTemporary) {
  const std::string file = path("out.png");
  ASSERT_TRUE(save_png(make_flat_image(2, 2, 4, 10), file).ok());
  const Image second = make_noise_image(3, 7, 4, 5);
  Status status = save_png(second, file);
  ASSERT_TRUE(status.ok()) << status.error().message;

  Result<Image> loaded = load_png(file);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_TRUE(test::images_identical(*loaded, second));

  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir_)) names.push_back(entry.path().filename());
  EXPECT_EQ(names, std::vector<std::string>{"out.png"});
}

TEST_F(ImageFiles, FailedSaveKeepsTheExistingFile) {
  const std::string file = path("keep.png");
  const Image original = make_noise_image(4, 4, 4, 9);
  ASSERT_TRUE(save_png(original, file).ok());

  Image bad = make_flat_image(4, 4, 4, 0);
  bad.pixels.pop_back();
  expect_error(save_png(bad, file), ErrorCode::kInvalidSize, "short pixel buffer");

  Result<Image> loaded = load_png(file);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_TRUE(test::images_identical(*loaded, original));
}

TEST_F(ImageFiles, SaveIntoAMissingFolderIsAnIoErrorNamingThePath) {
  const std::string file = path("no/such/folder/out.png");
  Status status = save_png(make_flat_image(1, 1, 3, 0), file);
  expect_error(status, ErrorCode::kIo, "missing folder");
  if (!status.ok()) {
    EXPECT_NE(status.error().message.find("no/such/folder"), std::string::npos);
  }
}

TEST_F(ImageFiles, SaveRejectsBadImagesWithoutWritingAFile) {
  struct Case {
    const char* what;
    Image image;
    ErrorCode code;
  };
  Image mismatched = make_flat_image(5, 3, 3, 1);
  mismatched.pixels.resize(5 * 3 * 4);
  Image no_pixels = make_flat_image(2, 2, 4, 0);
  no_pixels.pixels.clear();
  Image too_wide = make_flat_image(1, 1, 1, 0);
  too_wide.width = 16385;
  const std::vector<Case> cases = {
      {"zero width", make_flat_image(0, 4, 4, 0), ErrorCode::kInvalidSize},
      {"zero height", make_flat_image(4, 0, 4, 0), ErrorCode::kInvalidSize},
      {"pixels for 4 channels in a 3-channel image", mismatched, ErrorCode::kInvalidSize},
      {"no pixels", no_pixels, ErrorCode::kInvalidSize},
      {"2 channels", make_flat_image(2, 2, 2, 0), ErrorCode::kInvalidArgument},
      {"0 channels", make_flat_image(2, 2, 0, 0), ErrorCode::kInvalidArgument},
      {"16385 wide", too_wide, ErrorCode::kInvalidSize},
  };
  for (const Case& c : cases) {
    const std::string file = path("bad.png");
    expect_error(save_png(c.image, file), c.code, c.what);
    EXPECT_FALSE(fs::exists(file)) << c.what;
  }
  EXPECT_TRUE(fs::is_empty(dir_)) << "a temporary file was left behind";
}

// ---- 16-bit files ----

// Every sample value, with distinct high and low bytes, survives a save
// and a load exactly, in 1, 3 and 4 channels; the file holds the samples
// big-endian, as PNG requires (read here from the raw IDAT-free header
// and from an 8-bit load, which keeps the high byte).
TEST_F(ImageFiles, SixteenBitRoundTripIsExact) {
  for (uint32_t channels : {4u, 3u, 1u}) {
    Image16 image;
    image.width = 256, image.height = 257;
    image.channels = channels;
    image.pixels.resize(size_t(image.width) * image.height * channels);
    for (size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = uint16_t(i * 40503u);  // all 65536 values
    const std::string file = path("wide.png");
    ASSERT_TRUE(save_png16(image, file).ok());
    std::ifstream in(file, std::ios::binary);
    std::vector<char> head(26);
    in.read(head.data(), 26);
    EXPECT_EQ(head[24], 16) << "IHDR bit depth";
    Result<Image16> back = load_png16(file);
    ASSERT_TRUE(back.ok()) << back.error().message;
    ASSERT_EQ(back->channels, 4u);
    ASSERT_EQ(back->width, image.width);
    for (size_t p = 0; p < size_t(image.width) * image.height; ++p) {
      for (uint32_t c = 0; c < 4; ++c) {
        const uint16_t want = c < channels ? image.pixels[p * channels + c]
                              : c == 3     ? uint16_t(0xFFFF)
                                           : image.pixels[p * channels];  // grey spreads to RGB
        ASSERT_EQ(back->pixels[p * 4 + c], want) << channels << " channels, pixel " << p << " channel " << c;
      }
    }
    Result<Image> narrow = load_png(file);
    ASSERT_TRUE(narrow.ok()) << narrow.error().message;
    EXPECT_EQ(narrow->pixels[4 * 1], uint8_t(image.pixels[channels] >> 8)) << "the high byte comes first";
  }
  // An 8-bit file loads into 16 bits scaled by 257.
  const std::string file = path("narrow.png");
  ASSERT_TRUE(save_png(make_noise_image(5, 4, 4, 3), file).ok());
  Result<Image16> wide = load_png16(file);
  ASSERT_TRUE(wide.ok()) << wide.error().message;
  const Image narrow = make_noise_image(5, 4, 4, 3);
  for (size_t i = 0; i < narrow.pixels.size(); ++i) ASSERT_EQ(wide->pixels[i], narrow.pixels[i] * 257u);
}

TEST_F(ImageFiles, SixteenBitSaveRejectsBadImages) {
  Image16 image;
  image.width = 3, image.height = 2, image.channels = 4;
  image.pixels.resize(23);
  expect_error(save_png16(image, path("bad.png")), ErrorCode::kInvalidSize, "short samples");
  image.pixels.resize(24);
  image.channels = 2;
  expect_error(save_png16(image, path("bad.png")), ErrorCode::kInvalidArgument, "2 channels");
  EXPECT_TRUE(fs::is_empty(dir_));
  expect_error(load_png16(path("absent.png")), ErrorCode::kIo, "missing file");
}

// Float texels to 16 bits: clamped to [0, 1] (NaN to 0), round(x * 65535)
// half up; half-float texels decoded first.
TEST(Image16FromTexels, ClampsAndRounds) {
  const float values[8] = {0.0f, 1.0f, 0.5f, -3.0f, 7.0f, std::numeric_limits<float>::quiet_NaN(), 3.0f / 65535.0f,
                           0.25f};
  const uint16_t want[8] = {0, 65535, 32768, 0, 65535, 0, 3, 16384};
  auto from32 = image16_from_texels(Format::kRGBA32_FLOAT, 2, 1, std::as_bytes(std::span(values)));
  ASSERT_TRUE(from32.ok()) << from32.error().message;
  for (int i = 0; i < 8; ++i) EXPECT_EQ(from32->pixels[size_t(i)], want[i]) << values[i];
  // Halves of 0, 1, 0.5, -2, 65504, NaN, 2^-24 and 0.25.
  const uint16_t halves[8] = {0x0000, 0x3C00, 0x3800, 0xC000, 0x7BFF, 0x7E00, 0x0001, 0x3400};
  const uint16_t want16[8] = {0, 65535, 32768, 0, 65535, 0, 0, 16384};
  auto from16 = image16_from_texels(Format::kRGBA16_FLOAT, 2, 1, std::as_bytes(std::span(halves)));
  ASSERT_TRUE(from16.ok()) << from16.error().message;
  for (int i = 0; i < 8; ++i) EXPECT_EQ(from16->pixels[size_t(i)], want16[i]) << i;
  EXPECT_FALSE(image16_from_texels(Format::kRGBA16_FLOAT, 3, 1, std::as_bytes(std::span(halves))).ok());
  EXPECT_FALSE(image16_from_texels(Format::kRGBA8_UNORM, 2, 1, std::as_bytes(std::span(halves))).ok());
  EXPECT_FALSE(image16_from_texels(Format::kRGBA16_FLOAT, 0, 1, {}).ok());
}

// ---- Loading bad input ----

TEST_F(ImageFiles, LoadOfAMissingFileIsAnIoErrorNamingThePath) {
  const std::string file = path("absent.png");
  Result<Image> result = load_png(file);
  expect_error(result, ErrorCode::kIo, "missing file");
  if (!result.ok()) {
    EXPECT_NE(result.error().message.find(file), std::string::npos);
  }
}

TEST_F(ImageFiles, LoadOfAFolderIsAnIoError) {
  expect_error(load_png(dir_.string()), ErrorCode::kIo, "folder");
}

TEST_F(ImageFiles, LoadOfEmptyOrTextFilesIsMalformed) {
  write_bytes(path("empty.png"), {});
  expect_error(load_png(path("empty.png")), ErrorCode::kMalformed, "empty file");

  const std::string text = "This is not a PNG file, just some text.\n";
  write_bytes(path("text.png"), std::vector<uint8_t>(text.begin(), text.end()));
  expect_error(load_png(path("text.png")), ErrorCode::kMalformed, "text file");
}

TEST_F(ImageFiles, LoadOfATruncatedPngIsMalformedAtEveryCut) {
  ASSERT_TRUE(save_png(make_noise_image(37, 5, 4, 3), path("full.png")).ok());
  const std::vector<uint8_t> full = read_bytes(path("full.png"));
  ASSERT_GT(full.size(), 100u);

  // Every length from empty up to the start of IEND's CRC: the last 4 bytes
  // are the one part libspng never reads (a constant after IEND's empty
  // data), so a file missing only those still loads, with all its pixels.
  for (size_t cut = 0; cut + 4 < full.size(); ++cut) {
    std::vector<uint8_t> part(full.begin(), full.begin() + std::ptrdiff_t(cut));
    write_bytes(path("cut.png"), part);
    expect_error(load_png(path("cut.png")), ErrorCode::kMalformed,
                 "cut at " + std::to_string(cut) + " of " + std::to_string(full.size()));
  }
}

TEST_F(ImageFiles, LoadOfACorruptedPngIsMalformed) {
  ASSERT_TRUE(save_png(make_noise_image(37, 5, 4, 4), path("full.png")).ok());
  std::vector<uint8_t> bytes = read_bytes(path("full.png"));
  ASSERT_GT(bytes.size(), 100u);
  // The middle of the file is IDAT data, so its CRC no longer matches.
  bytes[bytes.size() / 2] ^= 0x5A;
  write_bytes(path("corrupt.png"), bytes);
  expect_error(load_png(path("corrupt.png")), ErrorCode::kMalformed, "flipped IDAT byte");

  std::vector<uint8_t> bad_signature = read_bytes(path("full.png"));
  bad_signature[1] = 'Q';
  write_bytes(path("signature.png"), bad_signature);
  expect_error(load_png(path("signature.png")), ErrorCode::kMalformed, "bad signature");
}

TEST_F(ImageFiles, LoadOfAPngWithAnyByteFlippedIsMalformed) {
  ASSERT_TRUE(save_png(make_noise_image(9, 4, 3, 8), path("full.png")).ok());
  const std::vector<uint8_t> full = read_bytes(path("full.png"));

  // Every chunk carries a CRC and the pixels zlib's Adler-32, so no single
  // damaged byte goes unnoticed. A damaged width or height in particular is
  // reported as corruption, not as an oversized image.
  for (size_t at = 0; at < full.size(); ++at) {
    std::vector<uint8_t> bytes = full;
    bytes[at] ^= 0xFF;
    write_bytes(path("flip.png"), bytes);
    expect_error(load_png(path("flip.png")), ErrorCode::kMalformed,
                 "byte " + std::to_string(at) + " of " + std::to_string(full.size()) + " flipped");
  }
}

TEST_F(ImageFiles, LoadOfAPngWithGarbageImageDataIsMalformed) {
  std::vector<uint8_t> png = png_header_only(8, 8);
  const Image garbage = make_noise_image(100, 1, 1, 11);
  put_be32(png, uint32_t(garbage.pixels.size()));
  const size_t type_at = png.size();
  for (char c : {'I', 'D', 'A', 'T'}) png.push_back(uint8_t(c));
  png.insert(png.end(), garbage.pixels.begin(), garbage.pixels.end());
  put_be32(png, crc32(png.data() + type_at, png.size() - type_at));
  put_be32(png, 0);
  const uint8_t iend[] = {'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};  // CRC of "IEND"
  png.insert(png.end(), std::begin(iend), std::end(iend));
  write_bytes(path("garbage.png"), png);
  expect_error(load_png(path("garbage.png")), ErrorCode::kMalformed, "random IDAT data");
}

TEST_F(ImageFiles, LoadRefusesAbsurdDimensionsBeforeDecoding) {
  write_bytes(path("huge.png"), png_header_only(20000, 20000));
  expect_error(load_png(path("huge.png")), ErrorCode::kInvalidSize, "20000 x 20000");

  write_bytes(path("wide.png"), png_header_only(16385, 1));
  expect_error(load_png(path("wide.png")), ErrorCode::kInvalidSize, "16385 x 1");

  write_bytes(path("tall.png"), png_header_only(1, 0x7FFFFFFF));
  expect_error(load_png(path("tall.png")), ErrorCode::kInvalidSize, "1 x 2^31-1");

  // Within the limits the header passes, and the missing image data is
  // what fails: the size check did not reject a legitimate size.
  write_bytes(path("fine.png"), png_header_only(64, 64));
  expect_error(load_png(path("fine.png")), ErrorCode::kMalformed, "64 x 64 without IDAT");
}

// ---- compare_images ----

TEST(CompareImages, IdenticalImagesHaveInfinitePsnrAndNoDifference) {
  const Image a = make_noise_image(16, 8, 4, 1);
  const ImageDiff diff = compare_images(a, a);
  ASSERT_TRUE(diff.comparable) << diff.mismatch;
  EXPECT_TRUE(std::isinf(diff.psnr) && diff.psnr > 0);
  EXPECT_EQ(diff.max_channel_diff, 0);
  EXPECT_EQ(diff.share_over(0), 0.0);
  EXPECT_TRUE(test::within_tolerance(diff, Tolerance{}));
}

TEST(CompareImages, OnePixelChangedByTen) {
  const uint32_t w = 16, h = 8;
  const Image a = make_flat_image(w, h, 4, 100);
  Image b = a;
  b.row(2)[3 * 4 + 1] = 110;  // green of pixel (3, 2)

  const ImageDiff diff = compare_images(a, b);
  ASSERT_TRUE(diff.comparable) << diff.mismatch;
  const double n = double(w) * h;
  EXPECT_EQ(diff.max_channel_diff, 10);
  EXPECT_DOUBLE_EQ(diff.share_over(8), 1.0 / n);
  EXPECT_EQ(diff.count_over(9), 1u);
  EXPECT_EQ(diff.share_over(10), 0.0);
  EXPECT_EQ(diff.pixel_max_diff[2 * w + 3], 10);
  // MSE over the 3 * n colour samples: one squared error of 100.
  EXPECT_NEAR(diff.psnr, 10.0 * std::log10(255.0 * 255.0 / (100.0 / (3.0 * n))), 1e-9);

  EXPECT_FALSE(test::within_tolerance(diff, Tolerance{.max_channel_diff = 9}));
  EXPECT_TRUE(test::within_tolerance(diff, Tolerance{.max_channel_diff = 10}));
  EXPECT_TRUE(test::within_tolerance(diff, Tolerance{.max_channel_diff = 0, .max_share_over = 1.0 / n}));
  EXPECT_FALSE(test::within_tolerance(diff, Tolerance{.max_channel_diff = 0, .max_share_over = 0.5 / n}));
}

TEST(CompareImages, AlphaCountsInMaxDiffButNotPsnr) {
  const Image a = make_flat_image(4, 4, 4, 200);
  Image b = a;
  b.pixels[3] = 0;
  const ImageDiff diff = compare_images(a, b);
  ASSERT_TRUE(diff.comparable);
  EXPECT_EQ(diff.max_channel_diff, 200);
  EXPECT_TRUE(std::isinf(diff.psnr));
}

TEST(CompareImages, GreyAndRgbCompareAsRgba) {
  const Image grey = make_flat_image(3, 2, 1, 77);
  const Image rgba = make_flat_image(3, 2, 4, 77);
  Image rgb = make_flat_image(3, 2, 3, 77);
  EXPECT_EQ(compare_images(grey, rgb).max_channel_diff, 0);
  // Grey and RGB have an implicit alpha of 255, RGBA here has 77.
  EXPECT_EQ(compare_images(rgb, rgba).max_channel_diff, 255 - 77);
  rgb.pixels[0] = 80;
  EXPECT_EQ(compare_images(grey, rgb).max_channel_diff, 3);
}

TEST(CompareImages, SizeMismatchIsReportedNotCompared) {
  const ImageDiff diff = compare_images(make_flat_image(4, 4, 4, 0), make_flat_image(4, 5, 4, 0));
  EXPECT_FALSE(diff.comparable);
  EXPECT_NE(diff.mismatch.find("4 x 4"), std::string::npos) << diff.mismatch;
  EXPECT_NE(diff.mismatch.find("4 x 5"), std::string::npos) << diff.mismatch;
  EXPECT_EQ(diff.share_over(255), 1.0);
  EXPECT_FALSE(test::within_tolerance(diff, Tolerance{.max_channel_diff = 255, .max_share_over = 1}));

  Image broken = make_flat_image(4, 4, 4, 0);
  broken.pixels.resize(10);
  const ImageDiff bad = compare_images(broken, make_flat_image(4, 4, 4, 0));
  EXPECT_FALSE(bad.comparable);
  EXPECT_FALSE(bad.mismatch.empty());
}

TEST(ImagesIdentical, ReportsTheFirstDifferingPixel) {
  const Image a = make_noise_image(9, 6, 3, 2);
  EXPECT_TRUE(test::images_identical(a, a));
  Image b = a;
  b.row(4)[5 * 3 + 2] ^= 1;
  b.row(5)[0] ^= 1;
  const ::testing::AssertionResult result = test::images_identical(a, b);
  EXPECT_FALSE(result);
  const std::string message = result.message();
  EXPECT_NE(message.find("(5, 4)"), std::string::npos) << message;
  EXPECT_NE(message.find("2 of 54"), std::string::npos) << message;

  EXPECT_FALSE(test::images_identical(a, make_noise_image(9, 6, 4, 2)));
}

TEST(DiffImage, AmplifiesDifferencesAndMarksThoseOverToleranceRed) {
  const Image a = make_flat_image(3, 1, 4, 100);
  Image b = a;
  b.pixels[4] = 102;   // pixel 1: difference 2, within tolerance 3
  b.pixels[8] = 150;   // pixel 2: difference 50, over it
  const Image d = test::make_diff_image(compare_images(a, b), Tolerance{.max_channel_diff = 3});
  ASSERT_EQ(d.width, 3u);
  ASSERT_EQ(d.channels, 3u);
  const std::vector<uint8_t> want = {0, 0, 0, 16, 16, 16, 255, 0, 0};
  EXPECT_EQ(d.pixels, want);
}

// ---- Golden files ----

TEST_F(ImageFiles, GoldenMissingFailsWithInstructionsAndWritesActual) {
  const Image actual = make_noise_image(8, 8, 4, 6);
  const auto result = test::matches_golden_file(actual, dir_ / "golden" / "g.png", dir_ / "out",
                                                "g", Tolerance{});
  EXPECT_FALSE(result);
  const std::string message = result.message();
  EXPECT_NE(message.find("TESSERA_UPDATE_GOLDENS=1"), std::string::npos) << message;
  EXPECT_TRUE(fs::exists(dir_ / "out" / "g.actual.png")) << message;
  EXPECT_FALSE(fs::exists(dir_ / "golden" / "g.png"));
}

TEST_F(ImageFiles, GoldenUpdateWritesThenMatchesThenCatchesAChange) {
  const Image actual = make_noise_image(20, 10, 4, 7);
  const fs::path golden = dir_ / "golden" / "scene" / "a.png";
  ::setenv("TESSERA_UPDATE_GOLDENS", "1", 1);
  const auto written = test::matches_golden_file(actual, golden, dir_ / "out", "scene/a", {});
  ::unsetenv("TESSERA_UPDATE_GOLDENS");
  ASSERT_TRUE(written) << written.message();
  ASSERT_TRUE(fs::exists(golden));

  EXPECT_TRUE(test::matches_golden_file(actual, golden, dir_ / "out", "scene/a", {}));
  EXPECT_FALSE(fs::exists(dir_ / "out")) << "a passing check wrote output";

  Image changed = actual;
  changed.row(3)[4 * 4] ^= 0x40;  // one pixel off by 64 in red
  const Tolerance loose{.max_channel_diff = 64};
  EXPECT_TRUE(test::matches_golden_file(changed, golden, dir_ / "out", "scene/a", loose));
  const Tolerance one_pixel{.max_channel_diff = 2, .max_share_over = 1.0 / 200};
  EXPECT_TRUE(test::matches_golden_file(changed, golden, dir_ / "out", "scene/a", one_pixel));

  const auto failed = test::matches_golden_file(changed, golden, dir_ / "out", "scene/a", {});
  EXPECT_FALSE(failed);
  const std::string message = failed.message();
  EXPECT_NE(message.find("PSNR"), std::string::npos) << message;
  EXPECT_NE(message.find("max channel diff 64"), std::string::npos) << message;
  EXPECT_NE(message.find("1 of 200 pixels"), std::string::npos) << message;
  const fs::path actual_out = dir_ / "out" / "scene" / "a.actual.png";
  const fs::path diff_out = dir_ / "out" / "scene" / "a.diff.png";
  EXPECT_NE(message.find(actual_out.string()), std::string::npos) << message;
  EXPECT_NE(message.find(diff_out.string()), std::string::npos) << message;

  Result<Image> saved_actual = load_png(actual_out.string());
  ASSERT_TRUE(saved_actual.ok()) << saved_actual.error().message;
  EXPECT_TRUE(test::images_identical(*saved_actual, changed));
  Result<Image> diff = load_png(diff_out.string());
  ASSERT_TRUE(diff.ok()) << diff.error().message;
  const uint8_t* marked = diff->row(3) + 4 * 4;
  EXPECT_EQ(marked[0], 255);
  EXPECT_EQ(marked[1], 0);
  EXPECT_EQ(diff->row(0)[0], 0);
}

TEST_F(ImageFiles, GoldenOfTheWrongSizeFails) {
  const fs::path golden = dir_ / "g.png";
  ASSERT_TRUE(save_png(make_flat_image(4, 4, 4, 0), golden.string()).ok());
  const auto result =
      test::matches_golden_file(make_flat_image(4, 3, 4, 0), golden, dir_ / "out", "g", {});
  EXPECT_FALSE(result);
  EXPECT_NE(std::string(result.message()).find("sizes differ"), std::string::npos)
      << result.message();
}

TEST_F(ImageFiles, MatchesGoldenLooksInTheGoldenFolder) {
  const std::string name = "image_test-no-such-golden";
  const auto result = test::matches_golden(make_flat_image(2, 2, 4, 0), name, {});
  EXPECT_FALSE(result);
  const std::string expected_path = std::string(TESSERA_GOLDEN_DIR) + "/" + name + ".png";
  EXPECT_NE(std::string(result.message()).find(expected_path), std::string::npos)
      << result.message();
}

}  // namespace
}  // namespace tessera
