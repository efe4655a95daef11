// Tests of the built-in font and text drawing (text.hpp, src/present/
// bitmap_font.cpp and text.cpp): every glyph distinct and inside its box,
// text measured and drawn exactly as a pixel-by-pixel reference built on
// glyph_bit says, blending against double-precision maths (0 tolerance: the
// drawing is documented as exact), clipping at any position, and images with
// inconsistent pixels left alone. With TESSERA_FONT_SHEET=path set, it also
// writes a sheet of every glyph to that PNG for a person to look at.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tessera/image.hpp"
#include "tessera/text.hpp"

namespace tessera {
namespace {

using Rgba = std::array<uint8_t, 4>;
constexpr int32_t kMin32 = std::numeric_limits<int32_t>::min();
constexpr int32_t kMax32 = std::numeric_limits<int32_t>::max();
constexpr uint32_t kMaxU32 = std::numeric_limits<uint32_t>::max();

// A background with a different value in every channel of nearby pixels, so
// a pixel written in the wrong place or channel shows.
Image make_image(uint32_t width, uint32_t height, uint32_t channels) {
  Image image;
  image.width = width;
  image.height = height;
  image.channels = channels;
  image.pixels.resize(size_t(width) * height * channels);
  for (uint32_t y = 0; y < height; ++y)
    for (uint32_t x = 0; x < width; ++x)
      for (uint32_t c = 0; c < channels; ++c)
        image.row(y)[x * channels + c] = uint8_t(x * 37 + y * 101 + c * 59 + 11);
  return image;
}

// The documented blend in doubles: round((s * a + d * (255 - a)) / 255).
uint8_t blend_reference(double src, double dst, double alpha) {
  return uint8_t(std::lround((src * alpha + dst * (255.0 - alpha)) / 255.0));
}

void blend_pixel_reference(uint8_t* pixel, uint32_t channels, Rgba rgba) {
  const double alpha = rgba[3];
  if (channels == 1) {
    const uint32_t luma = (54u * rgba[0] + 183u * rgba[1] + 19u * rgba[2] + 128u) >> 8;
    pixel[0] = blend_reference(luma, pixel[0], alpha);
    return;
  }
  for (uint32_t c = 0; c < 3; ++c) pixel[c] = blend_reference(rgba[c], pixel[c], alpha);
  if (channels == 4) pixel[3] = blend_reference(255.0, pixel[3], alpha);
}

std::vector<std::string> split_lines(std::string_view text) {
  std::vector<std::string> lines(1);
  for (char c : text) {
    if (c == '\n')
      lines.emplace_back();
    else
      lines.back() += c;
  }
  return lines;
}

// What draw_text should make of `image`, found pixel by pixel (ASCII text
// only): which character's cell the pixel is in, which font pixel of that
// cell, and whether glyph_bit gives ink there, or shadow from up-left.
Image reference_draw(Image image, int64_t x, int64_t y, std::string_view text, const TextStyle& style) {
  if (style.scale == 0) return image;
  const auto lines = split_lines(text);
  const int64_t scale = style.scale;
  const int64_t advance = kGlyphAdvance * scale, line_height = kLineHeight * scale;
  for (uint32_t py = 0; py < image.height; ++py) {
    for (uint32_t px = 0; px < image.width; ++px) {
      const int64_t dx = int64_t(px) - x, dy = int64_t(py) - y;
      if (dx < 0 || dy < 0) continue;
      const int64_t line = dy / line_height, column = dx / advance;
      if (line >= int64_t(lines.size()) || column >= int64_t(lines[size_t(line)].size())) continue;
      const char c = lines[size_t(line)][size_t(column)];
      const auto fx = uint32_t((dx % advance) / scale), fy = uint32_t((dy % line_height) / scale);
      const bool ink = glyph_bit(c, fx, fy);
      const bool shade = style.shadow && !ink && fx > 0 && fy > 0 && glyph_bit(c, fx - 1, fy - 1);
      uint8_t* pixel = image.row(py) + size_t(px) * image.channels;
      if (ink) blend_pixel_reference(pixel, image.channels, style.color);
      if (shade) blend_pixel_reference(pixel, image.channels, {0, 0, 0, style.color[3]});
    }
  }
  return image;
}

Image reference_fill(Image image, int64_t x, int64_t y, int64_t width, int64_t height, Rgba rgba) {
  for (uint32_t py = 0; py < image.height; ++py)
    for (uint32_t px = 0; px < image.width; ++px)
      if (px >= x && px < x + width && py >= y && py < y + height)
        blend_pixel_reference(image.row(py) + size_t(px) * image.channels, image.channels, rgba);
  return image;
}

// The first pixel where two images differ, for a message that says where.
std::string first_difference(const Image& actual, const Image& expected) {
  if (actual.pixels.size() != expected.pixels.size()) return "sizes differ";
  for (size_t i = 0; i < actual.pixels.size(); ++i) {
    if (actual.pixels[i] != expected.pixels[i]) {
      const size_t pixel = i / actual.channels;
      return "pixel (" + std::to_string(pixel % actual.width) + ", " + std::to_string(pixel / actual.width) +
             ") channel " + std::to_string(i % actual.channels) + ": " + std::to_string(actual.pixels[i]) +
             ", expected " + std::to_string(expected.pixels[i]);
    }
  }
  return "";
}

void expect_draw_matches(Image image, int32_t x, int32_t y, std::string_view text, const TextStyle& style) {
  const Image expected = reference_draw(image, x, y, text, style);
  draw_text(image, x, y, text, style);
  EXPECT_EQ(first_difference(image, expected), "")
      << "text \"" << text << "\" at (" << x << ", " << y << "), scale " << style.scale << ", "
      << image.width << " x " << image.height << " x " << image.channels;
}

uint64_t glyph_mask(char c) {
  uint64_t mask = 0;
  for (uint32_t y = 0; y < kGlyphHeight; ++y)
    for (uint32_t x = 0; x < kGlyphWidth; ++x)
      if (glyph_bit(c, x, y)) mask |= uint64_t(1) << (y * kGlyphWidth + x);
  return mask;
}

constexpr std::string_view kSample = "Ag|{0}\n%y_ Wq;\n\n@j'\"~";

TEST(Font, EveryPrintableGlyphHasInkAndNoTwoAreAlike) {
  EXPECT_EQ(glyph_mask(' '), 0u);
  for (int c = 33; c <= 126; ++c) EXPECT_NE(glyph_mask(char(c)), 0u) << "'" << char(c) << "' has no ink";
  for (int a = 32; a <= 126; ++a)
    for (int b = a + 1; b <= 126; ++b)
      EXPECT_NE(glyph_mask(char(a)), glyph_mask(char(b))) << "'" << char(a) << "' and '" << char(b) << "'";
}

// Control bytes, DEL and bytes past 127 all show one box, with ink and
// unlike any printable glyph.
TEST(Font, OtherBytesShowOneBox) {
  const uint64_t box = glyph_mask('\x01');
  EXPECT_NE(box, 0u);
  for (int c = 32; c <= 126; ++c) EXPECT_NE(glyph_mask(char(c)), box) << "'" << char(c) << "'";
  for (int c = 0; c < 256; ++c) {
    if (c >= 32 && c <= 126) continue;
    EXPECT_EQ(glyph_mask(char(c)), box) << "byte " << c;
  }
}

TEST(Font, OutsideTheGlyphIsNoInk) {
  for (int c = 0; c < 256; ++c) {
    for (uint32_t y : {0u, 3u, kGlyphHeight - 1, kGlyphHeight, kLineHeight, kMaxU32}) {
      EXPECT_FALSE(glyph_bit(char(c), kGlyphWidth, y)) << c;
      EXPECT_FALSE(glyph_bit(char(c), kGlyphAdvance, y)) << c;
      EXPECT_FALSE(glyph_bit(char(c), kMaxU32, y)) << c;
    }
    for (uint32_t x = 0; x < kGlyphWidth; ++x) {
      EXPECT_FALSE(glyph_bit(char(c), x, kGlyphHeight)) << c;
      EXPECT_FALSE(glyph_bit(char(c), x, kMaxU32)) << c;
    }
  }
}

// The metrics the header states: capitals and digits end on the baseline,
// g j p q y descend below it, and ',' ';' '_' are the only other glyphs
// that reach there.
TEST(Font, DescendersAreBelowTheBaseline) {
  const auto below_baseline = [](char c) {
    for (uint32_t y = kGlyphBaseline; y < kGlyphHeight; ++y)
      for (uint32_t x = 0; x < kGlyphWidth; ++x)
        if (glyph_bit(c, x, y)) return true;
    return false;
  };
  const std::string_view descending = "gjpqy,;_|";
  for (int c = 32; c <= 126; ++c)
    EXPECT_EQ(below_baseline(char(c)), descending.find(char(c)) != std::string_view::npos) << "'" << char(c) << "'";
  for (char c : std::string_view("AHTZ0189")) {
    EXPECT_TRUE(glyph_bit(c, 0, 0) || glyph_bit(c, 1, 0) || glyph_bit(c, 2, 0)) << c << " starts at row 0";
    EXPECT_NE(glyph_mask(c) >> ((kGlyphBaseline - 1) * kGlyphWidth), 0u) << c << " reaches the baseline";
  }
}

TEST(MeasureText, OneLine) {
  const TextExtent extent = measure_text("fps 60");
  EXPECT_EQ(extent.width, 6 * kGlyphAdvance);
  EXPECT_EQ(extent.height, kLineHeight);
}

TEST(MeasureText, SeveralLinesTakeTheLongest) {
  const TextExtent extent = measure_text("ab\nabcde\nabc");
  EXPECT_EQ(extent.width, 5 * kGlyphAdvance);
  EXPECT_EQ(extent.height, 3 * kLineHeight);
  // A trailing newline is one more (empty) line, as draw_text moves down.
  EXPECT_EQ(measure_text("abc\n").height, 2 * kLineHeight);
  EXPECT_EQ(measure_text("\n\n").width, 0u);
  EXPECT_EQ(measure_text("\n\n").height, 3 * kLineHeight);
}

TEST(MeasureText, EmptyAndScaleZeroAreNothing) {
  EXPECT_EQ(measure_text("").width, 0u);
  EXPECT_EQ(measure_text("").height, 0u);
  EXPECT_EQ(measure_text("abc", 0).width, 0u);
  EXPECT_EQ(measure_text("abc", 0).height, 0u);
}

TEST(MeasureText, ScaleMultiplies) {
  const TextExtent extent = measure_text("ab\nc", 2);
  EXPECT_EQ(extent.width, 2 * kGlyphAdvance * 2);
  EXPECT_EQ(extent.height, 2 * kLineHeight * 2);
  const TextExtent huge = measure_text("ab", kMaxU32);
  EXPECT_EQ(huge.width, kMaxU32);
  EXPECT_EQ(huge.height, kMaxU32);
}

// A UTF-8 character is one cell, however many bytes it has.
TEST(MeasureText, Utf8CharacterIsOneCell) {
  EXPECT_EQ(measure_text("\xC2\xB5s").width, 2 * kGlyphAdvance);             // "µs"
  EXPECT_EQ(measure_text("\xE2\x80\xA6").width, kGlyphAdvance);              // "…"
  EXPECT_EQ(measure_text("\xF0\x9F\x99\x82!").width, 2 * kGlyphAdvance);     // an emoji and '!'
  EXPECT_EQ(measure_text("\x80\x80").width, 2 * kGlyphAdvance);              // stray continuation bytes
}

TEST(DrawText, PutsExactlyTheGlyphBits) {
  for (uint32_t scale : {1u, 3u}) {
    const TextExtent extent = measure_text(kSample, scale);
    expect_draw_matches(make_image(extent.width + 9, extent.height + 7, 4), 4, 3, kSample,
                        {.color = {250, 20, 130, 255}, .scale = scale});
  }
}

// Checked directly too, not only against the reference: at scale 3 each
// font pixel is a 3 x 3 block of the colour, and no other pixel changes.
TEST(DrawText, ScaledFontPixelsAreBlocks) {
  const Rgba color{10, 200, 30, 255};
  Image image = make_image(kGlyphAdvance * 3 + 4, kLineHeight * 3 + 4, 4);
  const Image before = image;
  draw_text(image, 2, 1, "R", {.color = color, .scale = 3});
  for (uint32_t y = 0; y < image.height; ++y) {
    for (uint32_t x = 0; x < image.width; ++x) {
      const bool inside = x >= 2 && y >= 1;
      const bool ink = inside && glyph_bit('R', (x - 2) / 3, (y - 1) / 3);
      for (uint32_t c = 0; c < 4; ++c) {
        const uint8_t want = ink ? (c < 3 ? color[c] : 255) : before.row(y)[x * 4 + c];
        ASSERT_EQ(image.row(y)[x * 4 + c], want) << x << ", " << y << " channel " << c;
      }
    }
  }
}

TEST(DrawText, NewlineReturnsToTheStartColumn) {
  Image image = make_image(40, 40, 3);
  Image separate = image;
  draw_text(image, 5, 2, "ab\ncd");
  draw_text(separate, 5, 2, "ab");
  draw_text(separate, 5, 2 + int32_t(kLineHeight), "cd");
  EXPECT_EQ(first_difference(image, separate), "");
}

TEST(DrawText, BlendsAtHalfAlphaRounded) {
  Image image;
  image.width = kGlyphAdvance;
  image.height = kLineHeight;
  image.channels = 3;
  image.pixels.assign(size_t(image.width) * image.height * 3, 0);
  for (size_t i = 0; i < image.pixels.size(); i += 3) {
    image.pixels[i] = 50;
    image.pixels[i + 1] = 150;
    image.pixels[i + 2] = 255;
  }
  draw_text(image, 0, 0, "#", {.color = {200, 100, 0, 128}});
  // '#' has ink at column 1, row 0.
  ASSERT_TRUE(glyph_bit('#', 1, 0));
  const uint8_t* ink = image.row(0) + 3;
  // (200 * 128 + 50 * 127) / 255 = 125.29..., (100 * 128 + 150 * 127) / 255 = 124.90...,
  // (0 * 128 + 255 * 127) / 255 = 127.
  EXPECT_EQ(ink[0], 125);
  EXPECT_EQ(ink[1], 125);
  EXPECT_EQ(ink[2], 127);
  ASSERT_FALSE(glyph_bit('#', 0, 0));
  EXPECT_EQ(image.row(0)[0], 50);
  for (uint32_t a : {1u, 127u, 128u, 129u, 254u}) {
    const TextStyle style{.color = {255, 7, 90, uint8_t(a)}, .shadow = true};
    expect_draw_matches(make_image(60, 30, 3), 1, 1, kSample, style);
    expect_draw_matches(make_image(60, 30, 4), 1, 1, kSample, style);
  }
}

// A 4-channel image's alpha follows the over operator: opaque stays
// opaque, transparent takes the text's alpha.
TEST(DrawText, AlphaChannelIsOver) {
  for (uint8_t dst_alpha : {uint8_t(0), uint8_t(100), uint8_t(255)}) {
    Image image;
    image.width = 1;
    image.height = 1;
    image.channels = 4;
    image.pixels = {10, 20, 30, dst_alpha};
    draw_text(image, -1, 0, "#", {.color = {255, 255, 255, 128}});  // column 1, row 0 of '#' is ink
    EXPECT_EQ(image.pixels[3], std::lround(128 + dst_alpha * 127 / 255.0)) << int(dst_alpha);
    EXPECT_EQ(image.pixels[0], blend_reference(255, 10, 128));
  }
}

TEST(DrawText, GreyImageTakesLuminance) {
  Image image = make_image(1, 1, 1);
  draw_text(image, -1, 0, "#", {.color = {0, 255, 0, 255}});
  EXPECT_EQ(image.pixels[0], (183 * 255 + 128) >> 8);
  image.pixels[0] = 0;
  draw_text(image, -1, 0, "#", {.color = {255, 255, 255, 255}});
  EXPECT_EQ(image.pixels[0], 255);
  expect_draw_matches(make_image(50, 25, 1), 2, 2, kSample, {.color = {90, 200, 40, 180}, .shadow = true});
}

TEST(DrawText, ShadowIsOneFontPixelDownRight) {
  for (uint32_t scale : {1u, 2u}) {
    Image image = make_image(70, 50, 4);
    for (size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = 200;
    expect_draw_matches(image, 3, 3, kSample, {.scale = scale, .shadow = true});
    // The pixel right of and below an ink pixel with no ink itself is black.
    Image drawn = image;
    draw_text(drawn, 0, 0, "-", {.scale = scale, .shadow = true});
    ASSERT_TRUE(glyph_bit('-', 4, 3) && !glyph_bit('-', 4, 4) && !glyph_bit('-', 5, 4));
    EXPECT_EQ(drawn.row(4 * scale)[5 * scale * 4], 0);
    EXPECT_EQ(drawn.row(3 * scale)[4 * scale * 4], 255);
  }
}

TEST(DrawText, Utf8CharacterIsOneBox) {
  Image utf8 = make_image(30, 12, 3);
  Image box = utf8;
  draw_text(utf8, 1, 1, "\xC2\xB5s\xE2\x80\xA6!");
  draw_text(box, 1, 1, "\x01s\x01!");
  EXPECT_EQ(first_difference(utf8, box), "");
}

// Text partly off every side, and each corner, matches the reference's
// visible part; under the sanitizer build, a write past the vector fails.
TEST(DrawText, ClipsAtEverySide) {
  const std::string_view text = "Clip@Me\nyes#2";
  const TextExtent extent = measure_text(text, 2);
  for (uint32_t channels : {3u, 4u}) {
    const Image image = make_image(23, 17, channels);
    const auto w = int32_t(image.width), h = int32_t(image.height);
    const auto tw = int32_t(extent.width), th = int32_t(extent.height);
    const std::pair<int32_t, int32_t> positions[] = {
        {-5, 3},       {3, -7},      {w - 6, 2},   {2, h - 5},          {-tw + 3, -th + 4},
        {w - 2, h - 2}, {-tw + 1, 5}, {5, -th + 1}, {-tw, 0},            {0, -th},
        {w, 0},        {0, h},       {-3, -4},     {w - tw / 2, -th / 2}};
    for (const auto& [x, y] : positions) expect_draw_matches(image, x, y, text, {.scale = 2, .shadow = true});
  }
}

TEST(DrawText, FarOutsideIsSafe) {
  const Image image = make_image(16, 12, 4);
  const std::string_view text = "far\naway";
  for (int32_t x : {kMin32, kMin32 + 1, -100000, kMax32 - 1, kMax32})
    for (int32_t y : {kMin32, -50, 0, 5, kMax32})
      for (uint32_t scale : {1u, 7u, 1u << 20, kMaxU32}) expect_draw_matches(image, x, y, text, {.scale = scale});
}

// At a huge scale one font pixel covers the whole image: x and y chosen so
// the image lies in font column 2, row 3 of the first glyph (ink for 'A').
TEST(DrawText, HugeScaleCoversWithOneFontPixel) {
  const uint32_t scale = 1u << 28;
  ASSERT_TRUE(glyph_bit('A', 2, 3));
  Image image = make_image(16, 12, 4);
  const Image before = image;
  const int32_t x = -2 * int32_t(scale) - 5, y = -3 * int32_t(scale) - 1;
  draw_text(image, x, y, "A", {.color = {1, 2, 3, 255}, .scale = scale});
  for (size_t i = 0; i < image.pixels.size(); ++i) ASSERT_EQ(image.pixels[i], uint8_t(i % 4 == 3 ? 255 : i % 4 + 1)) << i;
  expect_draw_matches(before, x, y, "A", {.color = {1, 2, 3, 255}, .scale = scale});
  // And the second glyph of a line starting far left comes into view.
  expect_draw_matches(before, -int32_t(kGlyphAdvance * scale) + 3, 0, "WM", {.scale = scale});
}

TEST(DrawText, NothingForZeroScaleAlphaOrText) {
  const Image before = make_image(20, 12, 4);
  Image image = before;
  draw_text(image, 0, 0, "abc", {.scale = 0});
  draw_text(image, 0, 0, "abc", {.color = {255, 255, 255, 0}, .shadow = true});
  draw_text(image, 0, 0, "");
  EXPECT_EQ(first_difference(image, before), "");
}

// Images whose pixels do not match their header, or with an unsupported
// channel count, are left exactly as they are by both calls.
TEST(DrawText, InconsistentImageIsUntouched) {
  std::vector<Image> images;
  Image small = make_image(20, 12, 4);
  small.pixels.resize(small.pixels.size() - 1);
  images.push_back(small);
  Image tiny = make_image(20, 12, 4);
  tiny.pixels.resize(3);
  images.push_back(tiny);
  Image large = make_image(20, 12, 3);
  large.pixels.push_back(7);
  images.push_back(large);
  Image two = make_image(20, 12, 2);
  images.push_back(two);
  Image zero = make_image(20, 12, 4);
  zero.channels = 0;
  images.push_back(zero);
  Image no_width = make_image(20, 12, 4);
  no_width.width = 0;
  images.push_back(no_width);
  Image huge = make_image(4, 4, 4);
  huge.width = kMaxU32;
  huge.height = kMaxU32;
  images.push_back(huge);
  for (Image& image : images) {
    const std::vector<uint8_t> before = image.pixels;
    draw_text(image, 0, 0, "overwrite?", {.scale = 2, .shadow = true});
    fill_rect(image, -10, -10, 1000, 1000, {255, 0, 0, 200});
    EXPECT_EQ(image.pixels, before) << image.width << " x " << image.height << " x " << image.channels;
  }
}

TEST(FillRect, BlendsInsideTheRectangle) {
  for (uint32_t channels : {1u, 3u, 4u}) {
    for (uint8_t alpha : {uint8_t(255), uint8_t(128), uint8_t(1)}) {
      const Rgba rgba{20, 40, 200, alpha};
      Image image = make_image(19, 13, channels);
      const Image expected = reference_fill(image, 3, 2, 7, 5, rgba);
      fill_rect(image, 3, 2, 7, 5, rgba);
      EXPECT_EQ(first_difference(image, expected), "") << channels << " channels, alpha " << int(alpha);
    }
  }
  Image image = make_image(2, 1, 3);
  image.pixels = {0, 0, 0, 200, 200, 200};
  fill_rect(image, 1, 0, 1, 1, {0, 0, 0, 128});
  EXPECT_EQ(image.pixels, (std::vector<uint8_t>{0, 0, 0, 100, 100, 100}));  // 200 * 127 / 255 = 99.6
}

TEST(FillRect, ClipsAnywhere) {
  const Image before = make_image(19, 13, 4);
  const Rgba rgba{250, 120, 3, 90};
  const std::array<int64_t, 4> rects[] = {
      {-4, -3, 8, 6},  {15, -2, 10, 5}, {-6, 10, 9, 9},   {16, 11, 9, 9}, {-100, 5, 100, 3},
      {19, 0, 5, 5},   {0, 13, 5, 5},   {-5, -5, 5, 100}, {5, 5, 0, 4},   {5, 5, 4, 0},
      {kMin32, kMin32, kMaxU32, kMaxU32}, {kMax32, kMax32, kMaxU32, kMaxU32}, {kMin32, 0, kMaxU32, 1}};
  for (const auto& r : rects) {
    Image image = before;
    fill_rect(image, int32_t(r[0]), int32_t(r[1]), uint32_t(r[2]), uint32_t(r[3]), rgba);
    EXPECT_EQ(first_difference(image, reference_fill(before, r[0], r[1], r[2], r[3], rgba)), "")
        << r[0] << ", " << r[1] << ", " << r[2] << " x " << r[3];
  }
}

// Not a check: every glyph at scale 2 and an overlay-like sample, for a
// person to judge legibility. Run with TESSERA_FONT_SHEET=/tmp/font_sheet.png.
TEST(FontSheet, WritesWhenAsked) {
  const char* path = std::getenv("TESSERA_FONT_SHEET");
  if (path == nullptr || *path == '\0') GTEST_SKIP() << "TESSERA_FONT_SHEET is not set";
  std::string glyphs;
  for (int c = 32; c <= 126; ++c) {
    glyphs += char(c);
    if (c % 32 == 31) glyphs += '\n';
  }
  glyphs += "\x7f\n";
  const std::string_view sample =
      "The quick brown fox jumps over the lazy dog.\n"
      "THE QUICK BROWN FOX JUMPS OVER THE LAZY DOG!\n"
      "fps 59.9  frame 16.72 ms (raster 9.1 ms, 54%)\n"
      "1920x1080 msaa=4 [tone: aces] threads=2; ok? yes\n"
      "jumpy quiz gypsy: {a_b} <c> ~d^ `e' \"f\" @g #h $i &j *k\n"
      "|l1I 0O 5S 2Z 8B \\ / + - = \xC2\xB5s";
  Image sheet = make_image(720, 300, 3);
  for (uint32_t y = 0; y < sheet.height; ++y)
    for (uint32_t x = 0; x < sheet.width; ++x)
      for (uint32_t c = 0; c < 3; ++c) sheet.row(y)[x * 3 + c] = uint8_t(c == 2 ? 255 - x * 255 / 720 : x * 255 / 720);
  fill_rect(sheet, 4, 4, measure_text(glyphs, 2).width + 8, measure_text(glyphs, 2).height + 8, {0, 0, 0, 255});
  draw_text(sheet, 8, 8, glyphs, {.scale = 2});
  const TextExtent panel = measure_text(sample);
  fill_rect(sheet, 4, 110, panel.width + 8, panel.height + 8, {0, 0, 0, 160});
  draw_text(sheet, 8, 114, sample, {.color = {255, 255, 160, 255}, .shadow = true});
  draw_text(sheet, 360, 114, sample, {.color = {255, 255, 255, 255}, .shadow = true});
  draw_text(sheet, 8, 190, "fps 144.0  3.2 ms\nAaBbGgJjPpQqYy {}[]()", {.scale = 2, .shadow = true});
  draw_text(sheet, 8, 240, "scale 3: g0@&%", {.color = {120, 255, 120, 255}, .scale = 3, .shadow = true});
  const Status status = save_png(sheet, path);
  ASSERT_TRUE(status.ok()) << status.error().message;
}

}  // namespace
}  // namespace tessera
