// A built-in bitmap font and text drawing into an Image, with no font
// library: the real-time viewer draws its overlay (frame rate, timings,
// settings) with it, text over a translucent panel. It takes an Image and a
// string of ASCII text and blends the glyphs (and panels) into the image's
// pixels, clipped to it. The glyphs are in src/present/bitmap_font.cpp, the
// drawing in src/present/text.cpp.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "tessera/image.hpp"

namespace tessera {

// Fixed-width font metrics, in font pixels (a style's scale multiplies them).
// A glyph's ink lies in kGlyphWidth x kGlyphHeight at the top left of a
// kGlyphAdvance x kLineHeight cell: capitals and digits in rows 0-6, on the
// baseline under row 6, lower case x-height rows 2-6, descenders (g j p q y)
// in rows 7-8. The cell's last column and row are always empty: they space
// the glyphs and hold the drop shadow.
inline constexpr uint32_t kGlyphWidth = 5;
inline constexpr uint32_t kGlyphHeight = 9;
inline constexpr uint32_t kGlyphAdvance = 6;
inline constexpr uint32_t kLineHeight = 10;
inline constexpr uint32_t kGlyphBaseline = 7;  // rows above the baseline

// Whether c's glyph has ink at column x, row y of its cell; false outside
// the glyph's kGlyphWidth x kGlyphHeight. Printable ASCII (32-126) has its
// own glyphs; every other byte shows a hollow box, so a missing character
// is visible rather than blank.
bool glyph_bit(char c, uint32_t x, uint32_t y);

struct TextExtent {
  uint32_t width = 0;
  uint32_t height = 0;
};

// The size draw_text covers with `text`, in image pixels: the longest line's
// characters times kGlyphAdvance (the last glyph's spacing column included,
// so pieces measured apart line up when drawn one after another) and the
// number of lines times kLineHeight, both times scale. Lines are split by
// '\n', so "a\n" is two lines; the empty string, or scale 0, is 0 x 0.
// Sizes past 2^32 - 1 saturate.
TextExtent measure_text(std::string_view text, uint32_t scale = 1);

struct TextStyle {
  std::array<uint8_t, 4> color{255, 255, 255, 255};  // RGBA, not premultiplied
  uint32_t scale = 1;   // each font pixel becomes scale x scale image pixels; 0 draws nothing
  bool shadow = false;  // a black drop shadow one font pixel down-right, at color's alpha, for any background
};

// Draws `text` with the top left of its first cell at (x, y); '\n' starts
// the next line at x, kLineHeight * scale lower. A UTF-8 sequence (a lead
// byte and its continuation bytes) is one character, drawn as the box.
// Any position is allowed: what falls outside the image is clipped. An
// image whose channels is not 1, 3 or 4, or whose pixels do not hold
// exactly width * height * channels bytes, is left as it is.
//
// Blending, the same for fill_rect, in exact integer maths so results are
// reproducible: each colour channel becomes round((src * a + dst * (255 - a))
// / 255), a being the colour's alpha. A 4-channel image's alpha follows the
// over operator, round(a + dst_a * (255 - a) / 255); its colour is blended as
// above, as if the image were opaque. A 1-channel image takes the colour's
// luminance, (54 R + 183 G + 19 B + 128) / 256 (Rec. 709 weights). Pixels
// the shadow and the ink would share are ink, so no pixel is blended twice.
void draw_text(Image& image, int32_t x, int32_t y, std::string_view text, const TextStyle& style = {});

// Blends rgba over the width x height rectangle with its top left at (x, y),
// clipped to the image: the overlay's translucent panel behind the text.
void fill_rect(Image& image, int32_t x, int32_t y, uint32_t width, uint32_t height, std::array<uint8_t, 4> rgba);

}  // namespace tessera
