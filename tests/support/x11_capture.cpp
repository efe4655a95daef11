// x11_drive's capture command: reads a window's pixels with XGetImage and
// writes them as an RGBA PNG, decoding each 8-bit field through the visual's
// masks (TrueColor) or the window's colormap (DirectColor, as SDL2 picks
// where the server has one). Called from main in x11_drive.cpp.
#include <tessera/image.hpp>

// After tessera's headers: Xlib defines `Status`, `None` and `Bool` as macros.
#include "x11_drive.hpp"

#include <X11/Xutil.h>

#include <array>
#include <bit>
#include <optional>
#include <string>
#include <vector>

namespace x11_drive {

Channel channel_of(unsigned long mask) {
  if (mask == 0) return {};
  return {std::countr_zero(mask), std::popcount(mask)};
}

namespace {

// What each 8-bit red, green and blue field of a pixel shows. TrueColor's
// fields are the intensities; DirectColor's index the window's colormap, one
// ramp per channel: SDL2 picks a DirectColor visual where the server has one
// (Xvfb has, at depth 24) so that it can set gamma ramps.
using ChannelTables = std::array<std::array<uint8_t, 256>, 3>;
std::optional<ChannelTables> channel_tables(Display* display, const XWindowAttributes& attributes, Channel red,
                                            Channel green, Channel blue, bool direct) {
  ChannelTables tables{};
  if (!direct) {
    for (auto& table : tables) {
      for (int i = 0; i < 256; ++i) table[size_t(i)] = uint8_t(i);
    }
    return tables;
  }
  if (attributes.colormap == 0) return std::nullopt;
  std::vector<XColor> colors(256);
  for (unsigned long i = 0; i < 256; ++i) {
    colors[i].pixel = (i << red.shift) | (i << green.shift) | (i << blue.shift);
  }
  g_x_error = 0;
  XQueryColors(display, attributes.colormap, colors.data(), 256);
  XSync(display, False);
  if (g_x_error) return std::nullopt;
  // 16-bit colormap values to 8 bits, rounded: v * 257 comes back as v.
  auto to8 = [](unsigned short v) { return uint8_t((unsigned(v) * 255 + 32767) / 65535); };
  for (size_t i = 0; i < 256; ++i) {
    tables[0][i] = to8(colors[i].red);
    tables[1][i] = to8(colors[i].green);
    tables[2][i] = to8(colors[i].blue);
  }
  return tables;
}

}  // namespace

int run_capture(int argc, char** argv) {
  if (argc != 4) return fail("capture takes TITLE OUT.png");
  std::string title = argv[2], path = argv[3];
  Connection x(open_display());
  if (!x.display) return fail("cannot open display " + display_name());
  auto target = find_window(x.display, title);
  if (!target) return fail(not_found(title));
  XWindowAttributes attributes{};
  g_x_error = 0;
  if (!XGetWindowAttributes(x.display, target->id, &attributes) || g_x_error) {
    return fail("window " + hex_id(target->id) + " went away");
  }
  const Visual* visual = attributes.visual;
  Channel red = channel_of(visual->red_mask), green = channel_of(visual->green_mask),
          blue = channel_of(visual->blue_mask);
  bool direct = visual->c_class == DirectColor;
  if ((visual->c_class != TrueColor && !direct) || (attributes.depth != 24 && attributes.depth != 32) ||
      red.bits != 8 || green.bits != 8 || blue.bits != 8) {
    static constexpr const char* kClasses[] = {"StaticGray", "GrayScale", "StaticColor",
                                               "PseudoColor", "TrueColor", "DirectColor"};
    std::string kind = visual->c_class >= 0 && visual->c_class < 6 ? kClasses[visual->c_class] : "unknown";
    return fail("window " + hex_id(target->id) + " has a depth-" + std::to_string(attributes.depth) + " " + kind +
                " visual; capture reads only 24- and 32-bit TrueColor or DirectColor with 8 bits per channel");
  }
  auto lut = channel_tables(x.display, attributes, red, green, blue, direct);
  if (!lut) return fail("window " + hex_id(target->id) + " has a DirectColor visual but no colormap to read");
  // Without backing store, parts hidden under other windows read back as
  // whatever covers them, and a window not wholly on screen is a BadMatch.
  g_x_error = 0;
  XImage* image = XGetImage(x.display, target->id, 0, 0, unsigned(attributes.width), unsigned(attributes.height),
                            AllPlanes, ZPixmap);
  XSync(x.display, False);
  if (!image || g_x_error) {
    if (image) XDestroyImage(image);
    return fail("cannot read window " + hex_id(target->id) + " (" + std::to_string(attributes.width) + "x" +
                std::to_string(attributes.height) + "): it must lie wholly on screen");
  }
  tessera::Image out{.width = uint32_t(attributes.width), .height = uint32_t(attributes.height), .channels = 4};
  out.pixels.resize(size_t(out.width) * out.height * 4);
  for (uint32_t y = 0; y < out.height; ++y) {
    uint8_t* row = out.row(y);
    for (uint32_t xp = 0; xp < out.width; ++xp) {
      // XGetPixel undoes the image's byte order and bits per pixel.
      unsigned long pixel = XGetPixel(image, int(xp), int(y));
      row[xp * 4 + 0] = (*lut)[0][uint8_t(pixel >> red.shift)];
      row[xp * 4 + 1] = (*lut)[1][uint8_t(pixel >> green.shift)];
      row[xp * 4 + 2] = (*lut)[2][uint8_t(pixel >> blue.shift)];
      row[xp * 4 + 3] = 255;
    }
  }
  XDestroyImage(image);
  auto saved = tessera::save_png(out, path);
  if (!saved) return fail(saved.error().message);
  std::printf("%s %ux%u -> %s\n", hex_id(target->id).c_str(), out.width, out.height, path.c_str());
  return 0;
}

}  // namespace x11_drive
