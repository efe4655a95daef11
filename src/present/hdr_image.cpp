// High-dynamic-range images for image-based lighting: load_hdr_image and
// decode_hdr_image read a Radiance .hdr (RGBE, flat or adaptive run-length
// scanlines, decoded here) or an OpenEXR file (through Debian's tinyexr)
// into a float RGBA ImageF, told apart by their first bytes. Called by
// applications and the scene renderer for environment maps; the pipeline
// never calls this. Every check happens before the pixels are allocated or
// written; a file that breaks its format is an Error, never part of an image.
#include <tinyexr.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>

#include "present/whole_file.hpp"
#include "tessera/environment.hpp"

namespace tessera {
namespace {

// 2^27 pixels (16384 x 8192, the largest equirectangular image within
// kMaxTextureSize) is 2 GiB as RGBA floats. The file is read whole, within
// detail::kMaxImageFileBytes.
constexpr uint64_t kMaxPixels = uint64_t(1) << 27;
// Real headers are a few hundred bytes; this bounds the search for the end
// of a garbage one.
constexpr size_t kMaxHeaderBytes = 64 * 1024;

constexpr uint8_t kExrMagic[4] = {0x76, 0x2F, 0x31, 0x01};

Error malformed(const std::string& name, const std::string& what) {
  return make_error(ErrorCode::kMalformed, "'" + name + "': " + what);
}
Error unsupported(const std::string& name, const std::string& what) {
  return make_error(ErrorCode::kUnsupported, "'" + name + "': " + what);
}

// NaN, infinities and negative values become 0 (and -0 becomes +0).
float clean(float v) { return v > 0.0f && v <= FLT_MAX ? v : 0.0f; }

Status check_size(const std::string& name, uint64_t width, uint64_t height) {
  if (width == 0 || height == 0) {
    return malformed(name, "the image is " + std::to_string(width) + " x " + std::to_string(height) + " pixels");
  }
  if (width > kMaxTextureSize || height > kMaxTextureSize || width * height > kMaxPixels) {
    return make_error(ErrorCode::kInvalidSize, "'" + name + "': " + std::to_string(width) + " x " +
                                                   std::to_string(height) + " pixels is over the limit (" +
                                                   std::to_string(kMaxTextureSize) + " a side, " +
                                                   std::to_string(kMaxPixels) + " in all)");
  }
  return {};
}

// ---- Radiance RGBE -------------------------------------------------------

// A decimal in 1..kMaxTextureSize * 10 (larger is still reported as over the
// limit, not misparsed); false for anything but digits.
bool parse_count(std::string_view s, uint64_t* out) {
  if (s.empty() || s.size() > 9) return false;
  uint64_t v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + uint64_t(c - '0');
  }
  *out = v;
  return true;
}

// Splits the resolution line into its four words (single spaces between
// them, as every writer puts; tabs and runs of spaces are accepted too).
bool split4(std::string_view line, std::string_view (&w)[4]) {
  size_t i = 0;
  for (auto& word : w) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i == start) return false;
    word = line.substr(start, i - start);
  }
  while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
  return i == line.size();
}

// (c + 0.5) 2^(e - 136): Radiance's colr_color; 2^(e - 136) is exact in
// double for every e, and so is the product, so the float is correctly
// rounded on every machine.
float rgbe_channel(uint8_t c, uint8_t e) { return float((double(c) + 0.5) * std::ldexp(1.0, int(e) - 136)); }

Result<ImageF> decode_rgbe(std::span<const uint8_t> data, const std::string& name) {
  // Header: "#?PROGRAM", variable lines, an empty line, then the resolution.
  size_t pos = 0;
  auto next_line = [&](std::string_view* line) {
    const size_t limit = std::min(data.size(), kMaxHeaderBytes);
    for (size_t i = pos; i < limit; ++i) {
      if (data[i] == '\n') {
        *line = std::string_view(reinterpret_cast<const char*>(data.data()) + pos, i - pos);
        if (!line->empty() && line->back() == '\r') line->remove_suffix(1);
        pos = i + 1;
        return true;
      }
    }
    return false;
  };
  std::string_view line;
  if (!next_line(&line)) return malformed(name, "truncated Radiance header (no end of its first line)");
  bool blank = false;
  while (!blank) {
    if (!next_line(&line)) {
      return malformed(name, "truncated Radiance header (no empty line before the resolution line within " +
                                 std::to_string(kMaxHeaderBytes) + " bytes)");
    }
    if (line.empty()) {
      blank = true;
    } else if (line.starts_with("FORMAT=")) {
      const std::string_view format = line.substr(7);
      if (format != "32-bit_rle_rgbe") {
        return unsupported(name, "pixel format '" + std::string(format) +
                                     "' is not supported (only 32-bit_rle_rgbe; XYZE is not)");
      }
    }
  }
  if (!next_line(&line)) return malformed(name, "truncated Radiance header (no resolution line)");
  std::string_view words[4];
  uint64_t height = 0, width = 0;
  const bool shaped = split4(line, words);
  auto axis = [](std::string_view w) {
    return w.size() == 2 && (w[0] == '-' || w[0] == '+') && (w[1] == 'X' || w[1] == 'Y');
  };
  if (!shaped || !axis(words[0]) || !axis(words[2]) || !parse_count(words[1], &height) ||
      !parse_count(words[3], &width)) {
    return malformed(name, "missing the resolution line '-Y N +X M' after the header (found '" +
                               std::string(line.substr(0, 64)) + "')");
  }
  if (words[0] != "-Y" || words[2] != "+X") {
    return unsupported(name, "orientation '" + std::string(line) +
                                 "' is not supported (only '-Y N +X M': rows top to bottom, left to right)");
  }
  if (Status s = check_size(name, width, height); !s) return s.error();

  // The fewest bytes a row can take: flat, 4 per pixel; run-length, a 4-byte
  // marker and per component runs of at most 127, 2 bytes each.
  const uint64_t rle_min = (width >= 8 && width < 32768) ? 4 + 8 * ((width + 126) / 127) : UINT64_MAX;
  const uint64_t row_min = std::min<uint64_t>(4 * width, rle_min);
  const uint64_t left = data.size() - pos;
  if (row_min * height > left) {
    return malformed(name, "truncated: " + std::to_string(height) + " rows of " + std::to_string(width) +
                               " pixels need at least " + std::to_string(row_min * height) +
                               " bytes, the file has " + std::to_string(left) + " after its header");
  }

  ImageF image;
  image.width = uint32_t(width);
  image.height = uint32_t(height);
  image.pixels.resize(size_t(width * height * 4));
  std::vector<uint8_t> planes(size_t(width) * 4);  // r..., g..., b..., e... of one row
  const size_t w = size_t(width);
  for (uint32_t y = 0; y < image.height; ++y) {
    const std::string row = "scanline " + std::to_string(y);
    const size_t rest = data.size() - pos;
    const bool rle = width >= 8 && width < 32768 && rest >= 4 && data[pos] == 2 && data[pos + 1] == 2 &&
                     (data[pos + 2] & 0x80) == 0;
    if (rle) {
      const uint32_t marked = uint32_t(data[pos + 2]) << 8 | data[pos + 3];
      if (marked != width) {
        return malformed(name, row + " is marked " + std::to_string(marked) + " pixels wide, the image is " +
                                   std::to_string(width));
      }
      pos += 4;
      for (int c = 0; c < 4; ++c) {
        uint8_t* plane = planes.data() + size_t(c) * w;
        size_t x = 0;
        while (x < w) {
          if (pos >= data.size()) return malformed(name, "truncated in " + row + " (run-length data)");
          const uint32_t count = data[pos++];
          if (count > 128) {
            const size_t run = count - 128;
            if (x + run > w) {
              return malformed(name, "bad run length in " + row + ": a run of " + std::to_string(run) +
                                         " at pixel " + std::to_string(x) + " of " + std::to_string(w));
            }
            if (pos >= data.size()) return malformed(name, "truncated in " + row + " (run-length data)");
            std::memset(plane + x, data[pos++], run);
            x += run;
          } else {
            if (count == 0) return malformed(name, "bad run length in " + row + ": a literal run of 0");
            if (x + count > w) {
              return malformed(name, "bad run length in " + row + ": " + std::to_string(count) +
                                         " literal pixels at pixel " + std::to_string(x) + " of " +
                                         std::to_string(w));
            }
            if (data.size() - pos < count) return malformed(name, "truncated in " + row + " (run-length data)");
            std::memcpy(plane + x, data.data() + pos, count);
            pos += count;
            x += count;
          }
        }
      }
      float* out = image.pixels.data() + size_t(y) * w * 4;
      for (size_t x = 0; x < w; ++x) {
        const uint8_t e = planes[3 * w + x];
        for (int c = 0; c < 3; ++c) out[4 * x + size_t(c)] = e == 0 ? 0.0f : rgbe_channel(planes[size_t(c) * w + x], e);
        out[4 * x + 3] = 1.0f;
      }
    } else {
      if (rest < 4 * w) return malformed(name, "truncated in " + row + " (flat pixels)");
      const uint8_t* in = data.data() + pos;
      float* out = image.pixels.data() + size_t(y) * w * 4;
      for (size_t x = 0; x < w; ++x) {
        const uint8_t e = in[4 * x + 3];
        for (size_t c = 0; c < 3; ++c) out[4 * x + c] = e == 0 ? 0.0f : rgbe_channel(in[4 * x + c], e);
        out[4 * x + 3] = 1.0f;
      }
      pos += 4 * w;
    }
  }
  return image;
}

// ---- OpenEXR -------------------------------------------------------------

struct ExrHeaderFree {
  void operator()(EXRHeader* h) const { FreeEXRHeader(h); }
};
struct ExrImageFree {
  void operator()(EXRImage* i) const { FreeEXRImage(i); }
};

// tinyexr's message, freed, or its error code when it gave none.
std::string exr_reason(int code, const char* err) {
  std::string why = err ? std::string(err) : "tinyexr error " + std::to_string(code);
  if (err) FreeEXRErrorMessage(err);
  while (!why.empty() && (why.back() == '\n' || why.back() == ' ')) why.pop_back();
  return why;
}

Result<ImageF> decode_exr(std::span<const uint8_t> data, const std::string& name) {
  EXRVersion version{};
  if (int r = ParseEXRVersionFromMemory(&version, data.data(), data.size()); r != TINYEXR_SUCCESS) {
    return malformed(name, "not a readable OpenEXR file (" + exr_reason(r, nullptr) + ")");
  }
  if (version.multipart) return unsupported(name, "multi-part OpenEXR files are not supported");
  if (version.non_image) return unsupported(name, "deep OpenEXR images are not supported");
  if (version.tiled) return unsupported(name, "tiled OpenEXR images are not supported (only scanline ones)");

  EXRHeader header_storage;
  InitEXRHeader(&header_storage);
  const char* err = nullptr;
  if (int r = ParseEXRHeaderFromMemory(&header_storage, &version, data.data(), data.size(), &err);
      r != TINYEXR_SUCCESS) {
    FreeEXRHeader(&header_storage);
    return malformed(name, "bad OpenEXR header: " + exr_reason(r, err));
  }
  const std::unique_ptr<EXRHeader, ExrHeaderFree> header(&header_storage);
  if (header->tiled) return unsupported(name, "tiled OpenEXR images are not supported (only scanline ones)");
  const EXRBox2i& dw = header->data_window;
  const int64_t width = int64_t(dw.max_x) - dw.min_x + 1;
  const int64_t height = int64_t(dw.max_y) - dw.min_y + 1;
  if (width <= 0 || height <= 0) {
    return malformed(name, "empty data window (" + std::to_string(dw.min_x) + ", " + std::to_string(dw.min_y) +
                               ") - (" + std::to_string(dw.max_x) + ", " + std::to_string(dw.max_y) + ")");
  }
  if (Status s = check_size(name, uint64_t(width), uint64_t(height)); !s) return s.error();

  int r_index = -1, g_index = -1, b_index = -1, a_index = -1, y_index = -1;
  if (header->num_channels <= 0 || !header->channels) return malformed(name, "no channels");
  for (int c = 0; c < header->num_channels; ++c) {
    const EXRChannelInfo& ch = header->channels[c];
    if (ch.x_sampling != 1 || ch.y_sampling != 1) {
      return unsupported(name, "channel '" + std::string(ch.name) + "' is subsampled, which is not supported");
    }
    const std::string_view n(ch.name);
    if (n == "R") r_index = c;
    if (n == "G") g_index = c;
    if (n == "B") b_index = c;
    if (n == "A") a_index = c;
    if (n == "Y") y_index = c;
    if (header->pixel_types[c] == TINYEXR_PIXELTYPE_HALF) header->requested_pixel_types[c] = TINYEXR_PIXELTYPE_FLOAT;
  }
  const bool rgb = r_index >= 0 && g_index >= 0 && b_index >= 0;
  if (!rgb && y_index < 0) {
    return unsupported(name, "no R, G, B channels (or Y) among its " + std::to_string(header->num_channels) +
                                 " channels; layered names are not supported");
  }

  // tinyexr 1.0.1 sets the image's channel count only once it succeeds; on
  // a chunk that fails to decode it frees the image itself (without nulling
  // its pointers), by that count. Set here, its channel planes are freed
  // too instead of leaking.
  EXRImage image_storage;
  InitEXRImage(&image_storage);
  image_storage.num_channels = header->num_channels;
  err = nullptr;
  if (int r = LoadEXRImageFromMemory(&image_storage, header.get(), data.data(), data.size(), &err);
      r != TINYEXR_SUCCESS) {
    // Not FreeEXRImage: tinyexr has freed a half-decoded image already, and
    // before decoding it allocates nothing.
    return malformed(name, "bad or truncated OpenEXR data: " + exr_reason(r, err));
  }
  const std::unique_ptr<EXRImage, ExrImageFree> exr(&image_storage);
  if (!exr->images || exr->width != width || exr->height != height || exr->num_channels != header->num_channels) {
    return malformed(name, "OpenEXR data does not match its header");
  }
  const size_t count = size_t(width) * size_t(height);
  // Each channel as float: FLOAT (halves were asked for as floats) or UINT.
  auto channel = [&](int c, size_t i) -> float {
    if (c < 0) return 1.0f;
    const unsigned char* plane = exr->images[c];
    if (header->requested_pixel_types[c] == TINYEXR_PIXELTYPE_UINT) {
      uint32_t u = 0;
      std::memcpy(&u, plane + i * 4, 4);
      return float(u);
    }
    float f = 0;
    std::memcpy(&f, plane + i * 4, 4);
    return f;
  };
  for (int c = 0; c < exr->num_channels; ++c) {
    if (!exr->images[c]) return malformed(name, "OpenEXR channel " + std::to_string(c) + " has no data");
  }
  ImageF image;
  image.width = uint32_t(width);
  image.height = uint32_t(height);
  image.pixels.resize(count * 4);
  for (size_t i = 0; i < count; ++i) {
    float* out = image.pixels.data() + 4 * i;
    if (rgb) {
      out[0] = clean(channel(r_index, i));
      out[1] = clean(channel(g_index, i));
      out[2] = clean(channel(b_index, i));
    } else {
      out[0] = out[1] = out[2] = clean(channel(y_index, i));
    }
    out[3] = clean(channel(a_index, i));
  }
  return image;
}

}  // namespace

Result<ImageF> decode_hdr_image(std::span<const std::byte> bytes, const std::string& name) {
  const std::span<const uint8_t> data(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  if (data.empty()) return malformed(name, "the file is empty: not a Radiance .hdr or OpenEXR image");
  if (data.size() >= 2 && data[0] == '#' && data[1] == '?') return decode_rgbe(data, name);
  if (data.size() >= 4 && std::memcmp(data.data(), kExrMagic, 4) == 0) return decode_exr(data, name);
  return malformed(name, "not a Radiance .hdr or OpenEXR image (it starts with neither '#?' nor 76 2F 31 01)");
}

Result<ImageF> load_hdr_image(const std::string& path) {
  Result<std::vector<uint8_t>> bytes = detail::read_file_bytes(path, detail::kMaxImageFileBytes);
  if (!bytes) return bytes.error();
  return decode_hdr_image(std::as_bytes(std::span(*bytes)), path);
}

}  // namespace tessera
