// Stage 13, blit: texels copied between a texture's planes and the caller's
// bytes in read_texture's layout (types.hpp), for whole textures and
// regions, and level 0 of an 8-bit texture read back as an Image. Called by
// Device::read_texture, write_texture and read_image (src/device/device.cpp).
#include <cstring>
#include <string>

#include "blit/blitter.hpp"
#include "core/errors.hpp"

namespace tessera::detail {

namespace {

// Pixels [first, first + count) of a texture's planes to read_texture's
// layout and back (depth with stencil interleaved, as types.hpp gives it).
void read_pixels(const TextureStorage& t, size_t first, size_t count, std::byte* out) {
  const uint8_t* plane = t.plane.data();
  if (t.desc.format == Format::kD24_UNORM_S8_UINT) {
    for (size_t i = 0; i < count; ++i) {
      uint32_t d;
      std::memcpy(&d, plane + 4 * (first + i), 4);
      const uint32_t v = (d << 8) | t.stencil[first + i];
      std::memcpy(out + 4 * i, &v, 4);
    }
  } else if (t.desc.format == Format::kD32_FLOAT_S8_UINT) {
    // Float depth, then the stencil in the low byte of a uint32 (OpenGL's
    // FLOAT_32_UNSIGNED_INT_24_8_REV): a whole number of bytes per pixel.
    for (size_t i = 0; i < count; ++i) {
      const uint32_t v = t.stencil[first + i];
      std::memcpy(out + 8 * i, plane + 4 * (first + i), 4);
      std::memcpy(out + 8 * i + 4, &v, 4);
    }
  } else {
    const size_t bpp = bytes_per_pixel(t.desc.format);
    std::memcpy(out, plane + first * bpp, count * bpp);
  }
}

// Fails, writing nothing, where a float depth is outside [0, 1]: depth
// tests read stored values as they are.
Status check_depth_values(Format f, const std::byte* data, size_t count, const char* what) {
  if (f != Format::kD32_FLOAT && f != Format::kD32_FLOAT_S8_UINT) return {};
  const uint32_t stride = bytes_per_pixel(f);
  for (size_t i = 0; i < count; ++i) {
    float v;
    std::memcpy(&v, data + stride * i, 4);
    if (!(v >= 0.0f && v <= 1.0f))
      return invalid(ErrorCode::kInvalidArgument, std::string(what) + ": " + to_string(f) + " depth " +
                                                      std::to_string(v) + " at pixel " + std::to_string(i) +
                                                      " is outside [0, 1]");
  }
  return {};
}

void write_pixels(TextureStorage& t, size_t first, size_t count, const std::byte* data) {
  uint8_t* plane = t.plane.data();
  if (t.desc.format == Format::kD24_UNORM_S8_UINT) {
    for (size_t i = 0; i < count; ++i) {
      uint32_t v;
      std::memcpy(&v, data + 4 * i, 4);
      const uint32_t depth = v >> 8;
      std::memcpy(plane + 4 * (first + i), &depth, 4);
      t.stencil[first + i] = uint8_t(v & 0xFF);
    }
  } else if (t.desc.format == Format::kD32_FLOAT_S8_UINT) {
    for (size_t i = 0; i < count; ++i) {
      std::memcpy(plane + 4 * (first + i), data + 8 * i, 4);
      t.stencil[first + i] = uint8_t(data[8 * i + 4]);  // the low byte of the little-endian uint32
    }
  } else {
    // Every bit pattern is a value of the other formats.
    const size_t bpp = bytes_per_pixel(t.desc.format);
    std::memcpy(plane + first * bpp, data, count * bpp);
  }
}

// The rectangle a region names, checked against its level and layer, and
// its bytes in read_texture's layout against the `bytes` given.
Status resolve_region(const TextureStorage& t, const TextureRegion& r, const char* what, size_t bytes, uint32_t* w,
                      uint32_t* h) {
  if (t.desc.samples != 1)
    return invalid(ErrorCode::kInvalidArgument, std::string(what) + ": regions of multisampled textures are not "
                                                                    "addressable; use the whole-texture call");
  if (r.level >= t.desc.mip_levels || r.layer >= t.desc.layers)
    return invalid(ErrorCode::kInvalidArgument, std::string(what) + ": level " + std::to_string(r.level) +
                                                    " layer " + std::to_string(r.layer) + " of a texture with " +
                                                    std::to_string(t.desc.mip_levels) + " levels and " +
                                                    std::to_string(t.desc.layers) + " layers");
  const uint32_t lw = t.level_width(r.level), lh = t.level_height(r.level);
  if (r.x >= lw || r.y >= lh)
    return invalid(ErrorCode::kInvalidSize, std::string(what) + ": origin " + std::to_string(r.x) + "," +
                                                std::to_string(r.y) + " is outside level " + std::to_string(r.level) +
                                                " (" + size_text(lw, lh) + ")");
  *w = r.width == 0 ? lw - r.x : r.width;
  *h = r.height == 0 ? lh - r.y : r.height;
  if (*w > lw - r.x || *h > lh - r.y)
    return invalid(ErrorCode::kInvalidSize, std::string(what) + ": a " + size_text(*w, *h) + " region at " +
                                                std::to_string(r.x) + "," + std::to_string(r.y) +
                                                " reaches past level " + std::to_string(r.level) + " (" +
                                                size_text(lw, lh) + ")");
  const size_t need = size_t(*w) * *h * bytes_per_pixel(t.desc.format);
  if (bytes != need)
    return invalid(ErrorCode::kInvalidSize, std::string(what) + ": a " + size_text(*w, *h) + " region needs " +
                                                std::to_string(need) + " bytes, got " + std::to_string(bytes));
  return {};
}

}  // namespace

Status read_texels(const TextureStorage& t, std::span<std::byte> out) {
  const size_t pixels = size_t(t.desc.width) * t.desc.height * t.desc.samples;
  const size_t need = pixels * bytes_per_pixel(t.desc.format);
  if (out.size() != need)
    return invalid(ErrorCode::kInvalidSize, "read_texture: needs " + std::to_string(need) + " bytes, got " +
                                                std::to_string(out.size()));
  read_pixels(t, 0, pixels, out.data());
  return {};
}

Status read_texels(const TextureStorage& t, const TextureRegion& region, std::span<std::byte> out) {
  uint32_t w = 0, h = 0;
  if (Status s = resolve_region(t, region, "read_texture", out.size(), &w, &h); !s) return s;
  const size_t bpp = bytes_per_pixel(t.desc.format);
  const size_t base = t.pixel_offset(region.level, region.layer);
  const size_t lw = t.level_width(region.level);
  for (uint32_t y = 0; y < h; ++y)
    read_pixels(t, base + (region.y + y) * lw + region.x, w, out.data() + y * w * bpp);
  return {};
}

Status write_texels(TextureStorage& t, std::span<const std::byte> data) {
  const size_t pixels = size_t(t.desc.width) * t.desc.height * t.desc.samples;
  const size_t need = pixels * bytes_per_pixel(t.desc.format);
  if (data.size() != need)
    return invalid(ErrorCode::kInvalidSize, "write_texture: needs " + std::to_string(need) + " bytes, got " +
                                                std::to_string(data.size()));
  if (Status s = check_depth_values(t.desc.format, data.data(), pixels, "write_texture"); !s) return s;
  write_pixels(t, 0, pixels, data.data());
  return {};
}

Status write_texels(TextureStorage& t, const TextureRegion& region, std::span<const std::byte> data) {
  uint32_t w = 0, h = 0;
  if (Status s = resolve_region(t, region, "write_texture", data.size(), &w, &h); !s) return s;
  const size_t bpp = bytes_per_pixel(t.desc.format);
  if (Status s = check_depth_values(t.desc.format, data.data(), size_t(w) * h, "write_texture"); !s) return s;
  const size_t base = t.pixel_offset(region.level, region.layer);
  const size_t lw = t.level_width(region.level);
  for (uint32_t y = 0; y < h; ++y)
    write_pixels(t, base + (region.y + y) * lw + region.x, w, data.data() + y * w * bpp);
  return {};
}

Result<Image> read_image(const TextureStorage& t) {
  if (t.desc.samples != 1)
    return invalid(ErrorCode::kInvalidArgument, "read_image: the texture is multisampled; resolve it first");
  const Format f = t.desc.format;
  if (!is_color_format(f) || is_float_format(f))
    return invalid(ErrorCode::kInvalidArgument, std::string("read_image: texture has format ") + to_string(f) +
                                                    "; images are 8-bit colour (use read_texture, or "
                                                    "image16_from_texels for float formats)");
  Image img;
  img.width = t.desc.width;
  img.height = t.desc.height;
  img.channels = f == Format::kR8_UNORM ? 1 : 4;
  if (f == Format::kR8_UNORM || f == Format::kRGBA8_UNORM || f == Format::kRGBA8_SRGB) {
    // sRGB bytes are what a PNG holds.
    img.pixels.assign(t.plane.begin(), t.plane.begin() + ptrdiff_t(size_t(img.width) * img.height * img.channels));
    return img;
  }
  // BGRA8 reordered; RGB565 and RG8 expanded to 8 bits (blue 0, alpha 255).
  const size_t pixels = size_t(img.width) * img.height;
  const uint32_t bpp = bytes_per_pixel(f);
  img.pixels.resize(pixels * 4);
  for (size_t i = 0; i < pixels; ++i) {
    const uint8_t* p = t.plane.data() + bpp * i;
    uint8_t* q = img.pixels.data() + 4 * i;
    if (f == Format::kBGRA8_UNORM) {
      q[0] = p[2], q[1] = p[1], q[2] = p[0], q[3] = p[3];
    } else if (f == Format::kRG8_UNORM) {
      q[0] = p[0], q[1] = p[1], q[2] = 0, q[3] = 255;
    } else {
      const uint32_t v = uint32_t(p[0]) | uint32_t(p[1]) << 8, r = v >> 11, g = (v >> 5) & 63, b = v & 31;
      q[0] = uint8_t((r << 3) | (r >> 2)), q[1] = uint8_t((g << 2) | (g >> 4)), q[2] = uint8_t((b << 3) | (b >> 2));
      q[3] = 255;
    }
  }
  return img;
}

}  // namespace tessera::detail
