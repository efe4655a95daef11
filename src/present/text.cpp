// Text and translucent panels blended into an Image (text.hpp), for the
// real-time viewer's overlay. Takes a string, a style and the glyphs of
// bitmap_font.cpp (through glyph_bit) and blends each font pixel as a
// scale x scale block of image pixels, clipped to the image.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string_view>

#include "tessera/text.hpp"

namespace tessera {
namespace {

// The shadow of a glyph's last ink column and row falls in its cell's
// spacing column and row, so neighbouring cells never touch the same pixel
// and each pixel is blended at most once per draw_text.
static_assert(kGlyphWidth < kGlyphAdvance && kGlyphHeight < kLineHeight);
static_assert(kGlyphBaseline < kGlyphHeight);

// A colour made ready for one image's channel layout: per channel the
// source value times alpha, so a channel costs a multiply-add and a divide.
// A 4-channel image's alpha is the source 255 blended the same way, which is
// exactly the over operator's a + dst_a * (1 - a).
struct Paint {
  uint32_t channels = 4;
  std::array<uint32_t, 4> src_times_alpha{};
  uint32_t inverse_alpha = 255;  // 255 - a
};

Paint make_paint(uint32_t channels, std::array<uint8_t, 4> rgba) {
  const uint32_t alpha = rgba[3];
  Paint paint;
  paint.channels = channels;
  paint.inverse_alpha = 255 - alpha;
  if (channels == 1) {
    // Rec. 709 luma weights in 1/256ths; they sum to 256, so white stays 255.
    const uint32_t luma = (54u * rgba[0] + 183u * rgba[1] + 19u * rgba[2] + 128u) >> 8;
    paint.src_times_alpha[0] = luma * alpha;
  } else {
    for (uint32_t c = 0; c < 3; ++c) paint.src_times_alpha[c] = uint32_t(rgba[c]) * alpha;
    paint.src_times_alpha[3] = 255u * alpha;
  }
  return paint;
}

// Whether the image's pixels are exactly what its header says, so that every
// row(y) + x * channels inside width x height is in the vector.
bool drawable(const Image& image) {
  if (image.channels != 1 && image.channels != 3 && image.channels != 4) return false;
  if (image.width == 0 || image.height == 0) return false;
  const size_t size = image.pixels.size();
  // width * height < 2^64 always; times channels might not be, hence the division.
  return size % image.channels == 0 && size / image.channels == uint64_t(image.width) * image.height;
}

// Positions are int64_t: a rectangle from any int32_t corner with any
// uint32_t size, or a glyph block at most 10 * scale past a pen kept below
// 7 * 2^32 (draw_text), stays far inside its range.
void blend_block(Image& image, const Paint& paint, int64_t x, int64_t y, int64_t width, int64_t height) {
  const int64_t x0 = std::max<int64_t>(x, 0), x1 = std::min<int64_t>(x + width, image.width);
  const int64_t y0 = std::max<int64_t>(y, 0), y1 = std::min<int64_t>(y + height, image.height);
  if (x0 >= x1 || y0 >= y1) return;
  const uint32_t channels = paint.channels;
  for (int64_t row = y0; row < y1; ++row) {
    uint8_t* pixel = image.row(uint32_t(row)) + size_t(x0) * channels;
    for (int64_t column = x0; column < x1; ++column, pixel += channels) {
      // round(v / 255) for v in [0, 255 * 255]; 255 is odd, so there are no ties.
      for (uint32_t c = 0; c < channels; ++c)
        pixel[c] = uint8_t((paint.src_times_alpha[c] + pixel[c] * paint.inverse_alpha + 127u) / 255u);
    }
  }
}

// The byte whose glyph shows the character at text[i], moving i past the
// character: a UTF-8 lead byte takes its continuation bytes with it, so one
// non-ASCII character is one box, not two to four.
char next_character(std::string_view text, size_t& i) {
  const auto lead = uint8_t(text[i++]);
  size_t continuation = lead >= 0xF8 ? 0 : lead >= 0xF0 ? 3 : lead >= 0xE0 ? 2 : lead >= 0xC0 ? 1 : 0;
  while (continuation > 0 && i < text.size() && (uint8_t(text[i]) & 0xC0u) == 0x80u) {
    ++i;
    --continuation;
  }
  return char(lead);
}

uint32_t saturating_product(uint64_t count, uint32_t scale) {
  constexpr uint64_t kMax = std::numeric_limits<uint32_t>::max();
  return count > kMax / scale ? uint32_t(kMax) : uint32_t(count * scale);
}

// One character's cell with its top left at (left, top). The shadow goes
// only where the glyph has no ink, which keeps translucent text from showing
// its own shadow through it.
void draw_glyph(Image& image, const Paint& ink, const Paint* shadow, char c, int64_t left, int64_t top,
                int64_t scale) {
  for (uint32_t fy = 0; fy < kLineHeight; ++fy) {
    for (uint32_t fx = 0; fx < kGlyphAdvance; ++fx) {
      const Paint* paint = nullptr;
      if (glyph_bit(c, fx, fy))
        paint = &ink;
      else if (shadow != nullptr && fx > 0 && fy > 0 && glyph_bit(c, fx - 1, fy - 1))
        paint = shadow;
      if (paint != nullptr) blend_block(image, *paint, left + fx * scale, top + fy * scale, scale, scale);
    }
  }
}

}  // namespace

TextExtent measure_text(std::string_view text, uint32_t scale) {
  if (text.empty() || scale == 0) return {};
  uint64_t lines = 1, longest = 0, current = 0;
  for (size_t i = 0; i < text.size();) {
    if (next_character(text, i) == '\n') {
      ++lines;
      current = 0;
    } else {
      longest = std::max(longest, ++current);
    }
  }
  return {saturating_product(longest * kGlyphAdvance, scale), saturating_product(lines * kLineHeight, scale)};
}

void draw_text(Image& image, int32_t x, int32_t y, std::string_view text, const TextStyle& style) {
  if (!drawable(image) || style.scale == 0 || style.color[3] == 0) return;
  const int64_t scale = style.scale;
  const int64_t advance = kGlyphAdvance * scale, line_height = kLineHeight * scale;
  const Paint ink = make_paint(image.channels, style.color);
  const Paint shadow = make_paint(image.channels, {0, 0, 0, style.color[3]});
  // The pen moves right only while left of the image's right edge and down
  // only while above its bottom, so it stays below 2^32 + kGlyphAdvance * 2^32.
  int64_t pen_x = x, pen_y = y;
  for (size_t i = 0; i < text.size();) {
    if (pen_y >= int64_t(image.height)) return;
    if (pen_x >= int64_t(image.width) || pen_y + line_height <= 0) {
      // Nothing more of this line can show: go straight to the next one.
      i = text.find('\n', i);
      if (i == std::string_view::npos) return;
    }
    const char c = next_character(text, i);
    if (c == '\n') {
      pen_x = x;
      pen_y += line_height;
      continue;
    }
    if (pen_x + advance > 0) draw_glyph(image, ink, style.shadow ? &shadow : nullptr, c, pen_x, pen_y, scale);
    pen_x += advance;
  }
}

void fill_rect(Image& image, int32_t x, int32_t y, uint32_t width, uint32_t height, std::array<uint8_t, 4> rgba) {
  if (!drawable(image) || rgba[3] == 0) return;
  blend_block(image, make_paint(image.channels, rgba), x, y, width, height);
}

}  // namespace tessera
