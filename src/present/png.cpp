// PNG files through libspng: save_png writes an 8-bit grey, RGB or RGBA
// Image, load_png reads any PNG into 8-bit RGBA (and detail::decode_png the
// same from memory, for decode_image); save_png16 and load_png16
// do the same at 16 bits per sample (big-endian in the file, as PNG has
// it; native in memory, as libspng takes and gives them). Used by `tessera render` and by the golden-image
// tests; the pipeline itself never calls this.
// Every failure, including any malformed or hostile file, becomes an Error.
#include <spng.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <algorithm>
#include <cstring>
#include <memory>
#include <new>
#include <span>
#include <string>

#include "core/cache_aligned.hpp"
#include "present/image_decode.hpp"
#include "present/whole_file.hpp"
#include "tessera/image.hpp"

namespace tessera {
namespace {

// The largest image either direction accepts. 16384 x 16384 in RGBA8 is
// exactly 1 GiB, the decoded-size cap; both are checked so that each stays
// true if the other changes.
constexpr uint32_t kMaxDimension = 16384;
constexpr size_t kMaxDecodedBytes = size_t(1) << 30;

// libspng buffers ancillary chunks (text, ICC, Exif) though nothing here
// uses them; these caps stop a file claiming a huge one from making it
// allocate that much. IDAT is streamed, so the caps do not limit images.
constexpr size_t kMaxChunkBytes = size_t(64) << 20;
constexpr size_t kMaxChunkCacheBytes = size_t(128) << 20;

// zlib level 3: renders can be large and mostly flat, where higher levels
// cost several times the time for a few percent of size.
constexpr int kCompressionLevel = 3;

struct CtxDeleter {
  void operator()(spng_ctx* ctx) const { spng_ctx_free(ctx); }
};
using CtxPtr = std::unique_ptr<spng_ctx, CtxDeleter>;

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

std::string errno_text(int err) { return std::strerror(err); }

Error io_error(const std::string& what, const std::string& path, int err) {
  return make_error(ErrorCode::kIo, what + " '" + path + "': " + errno_text(err));
}

template <class Img>
Status validate_for_save(const Img& image) {
  if (image.width == 0 || image.height == 0) {
    return make_error(ErrorCode::kInvalidSize,
                      "cannot save a PNG of " + std::to_string(image.width) + " x " +
                          std::to_string(image.height) + " pixels: both must be at least 1");
  }
  if (image.width > kMaxDimension || image.height > kMaxDimension) {
    return make_error(ErrorCode::kInvalidSize,
                      "cannot save a PNG of " + std::to_string(image.width) + " x " +
                          std::to_string(image.height) + " pixels: the limit is " +
                          std::to_string(kMaxDimension) + " in each direction");
  }
  if (image.channels != 1 && image.channels != 3 && image.channels != 4) {
    return make_error(ErrorCode::kInvalidArgument,
                      "cannot save a PNG with " + std::to_string(image.channels) +
                          " channels: only 1 (grey), 3 (RGB) or 4 (RGBA)");
  }
  // Cannot overflow: each factor is at most 16384 or 4 after the checks above.
  const size_t expected = size_t(image.width) * image.height * image.channels;
  if (image.pixels.size() != expected) {
    return make_error(ErrorCode::kInvalidSize,
                      "image of " + std::to_string(image.width) + " x " +
                          std::to_string(image.height) + " x " + std::to_string(image.channels) +
                          " needs " + std::to_string(expected) + " samples but holds " +
                          std::to_string(image.pixels.size()));
  }
  return {};
}

uint8_t color_type_for(uint32_t channels) {
  switch (channels) {
    case 1:
      return SPNG_COLOR_TYPE_GRAYSCALE;
    case 3:
      return SPNG_COLOR_TYPE_TRUECOLOR;
    default:
      return SPNG_COLOR_TYPE_TRUECOLOR_ALPHA;
  }
}

// Samples as libspng's SPNG_FMT_PNG takes them: the PNG's channels, 16-bit
// samples in host byte order.
struct Encoded {
  uint32_t width = 0, height = 0, channels = 0;
  uint8_t bit_depth = 8;
  const void* data = nullptr;
  size_t bytes = 0;
};

// Encodes into an already opened file; the caller owns closing and renaming.
Status encode_to(std::FILE* file, const Encoded& image, const std::string& tmp_path) {
  CtxPtr ctx(spng_ctx_new(SPNG_CTX_ENCODER));
  if (!ctx) return make_error(ErrorCode::kOutOfMemory, "cannot create a PNG encoder");

  spng_ihdr ihdr{};
  ihdr.width = image.width;
  ihdr.height = image.height;
  ihdr.bit_depth = image.bit_depth;
  ihdr.color_type = color_type_for(image.channels);

  int err = spng_set_png_file(ctx.get(), file);
  if (!err) err = spng_set_ihdr(ctx.get(), &ihdr);
  if (!err) err = spng_set_option(ctx.get(), SPNG_IMG_COMPRESSION_LEVEL, kCompressionLevel);
  if (!err) {
    err = spng_encode_image(ctx.get(), image.data, image.bytes, SPNG_FMT_PNG, SPNG_ENCODE_FINALIZE);
  }
  if (err) {
    const ErrorCode code = (err == SPNG_IO_ERROR || std::ferror(file)) ? ErrorCode::kIo
                           : err == SPNG_EMEM                          ? ErrorCode::kOutOfMemory
                                                                       : ErrorCode::kInvalidArgument;
    return make_error(code, "cannot encode PNG '" + tmp_path + "': " + spng_strerror(err));
  }
  return {};
}

// PNG's CRC-32 (ISO 3309, reflected polynomial 0xEDB88320), bit by bit:
// only run on the 17 bytes of a header about to be refused.
uint32_t crc32(const uint8_t* data, size_t size) {
  uint32_t crc = 0xFFFFFFFFu;
  for (size_t i = 0; i < size; ++i) {
    crc ^= data[i];
    for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return crc ^ 0xFFFFFFFFu;
}

// libspng checks IHDR's CRC only when it reads the next chunk, so a
// corrupted width could otherwise be reported as an oversized image. IHDR
// is always bytes 8..32: its length, type and 13 bytes of data, then CRC.
bool ihdr_crc_matches(std::span<const uint8_t, 33> head) {
  const uint32_t stored = uint32_t(head[29]) << 24 | uint32_t(head[30]) << 16 |
                          uint32_t(head[31]) << 8 | uint32_t(head[32]);
  return crc32(head.data() + 12, 17) == stored;
}

// Writes `image` to `path` through a temporary beside it.
Status save_encoded(const Encoded& image, const std::string& path) {
  // Written beside the target and renamed over it, so a reader never sees a
  // half-written file and a failure leaves an existing file untouched. The
  // pid keeps two processes saving the same path from sharing a temporary.
  const std::string tmp_path = path + ".tmp-" + std::to_string(long(::getpid()));
  std::FILE* raw = std::fopen(tmp_path.c_str(), "wb");
  if (!raw) return io_error("cannot create", tmp_path, errno);
  FilePtr file(raw);

  Status encoded = encode_to(file.get(), image, tmp_path);
  if (encoded && std::fflush(file.get()) != 0) encoded = io_error("cannot write", tmp_path, errno);
  const int close_result = std::fclose(file.release());
  if (encoded && close_result != 0) encoded = io_error("cannot write", tmp_path, errno);
  if (!encoded) {
    std::remove(tmp_path.c_str());
    return encoded;
  }
  if (std::rename(tmp_path.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp_path.c_str());
    return io_error("cannot replace", path, err);
  }
  return {};
}

// Decodes the PNG `bytes`, called `name` in messages, as `fmt`
// (SPNG_FMT_RGBA8 or SPNG_FMT_RGBA16, host-endian) into `pixels`, whose
// samples are T; an image over `max_side` in either direction is refused
// before anything is allocated for it.
template <class T>
Status decode(std::span<const uint8_t> bytes, const std::string& name, spng_format fmt, uint32_t max_side,
              uint32_t* width, uint32_t* height, std::vector<T>* pixels) {
  CtxPtr ctx(spng_ctx_new(0));
  if (!ctx) return make_error(ErrorCode::kOutOfMemory, "cannot create a PNG decoder");

  // A read error is an I/O failure (libspng reads from memory here, so
  // none is expected); anything else libspng rejects (short file, bad
  // signature, bad CRC, bad zlib stream) means the contents are not a
  // valid PNG.
  auto decode_error = [&](const char* stage, int err) {
    if (err == SPNG_IO_ERROR) {
      return make_error(ErrorCode::kIo, "cannot read '" + name + "': " + spng_strerror(err));
    }
    if (err == SPNG_EMEM) {
      return make_error(ErrorCode::kOutOfMemory,
                        "out of memory decoding '" + name + "': " + spng_strerror(err));
    }
    const char* why = err == SPNG_IO_EOF ? "the file is truncated or empty" : spng_strerror(err);
    return make_error(ErrorCode::kMalformed,
                      "'" + name + "' is not a valid PNG (" + stage + "): " + why);
  };

  int err = spng_set_png_buffer(ctx.get(), bytes.data(), bytes.size());
  if (!err) err = spng_set_chunk_limits(ctx.get(), kMaxChunkBytes, kMaxChunkCacheBytes);
  if (err) return decode_error("setup", err);

  spng_ihdr ihdr{};
  err = spng_get_ihdr(ctx.get(), &ihdr);
  if (err) return decode_error("header", err);

  const uint32_t limit = std::min(max_side, kMaxDimension);
  if (ihdr.width > limit || ihdr.height > limit) {
    if (bytes.size() < 33 || !ihdr_crc_matches(bytes.first<33>())) {
      return make_error(ErrorCode::kMalformed, "'" + name + "' is not a valid PNG (header): " +
                                                   "invalid chunk checksum");
    }
    return make_error(ErrorCode::kInvalidSize,
                      "'" + name + "' is " + std::to_string(ihdr.width) + " x " +
                          std::to_string(ihdr.height) + " pixels: the limit is " +
                          std::to_string(limit) + " in each direction");
  }
  size_t decoded_bytes = 0;
  err = spng_decoded_image_size(ctx.get(), fmt, &decoded_bytes);
  if (err) return decode_error("header", err);
  if (decoded_bytes > kMaxDecodedBytes) {
    return make_error(ErrorCode::kInvalidSize, "'" + name + "' would decode to " +
                                                   std::to_string(decoded_bytes) +
                                                   " bytes, above the 1 GiB limit");
  }

  *width = ihdr.width;
  *height = ihdr.height;
  try {
    detail::resize_huge(*pixels, decoded_bytes / sizeof(T));
  } catch (const std::bad_alloc&) {
    return make_error(ErrorCode::kOutOfMemory, "cannot allocate " + std::to_string(decoded_bytes) +
                                                   " bytes to decode '" + name + "'");
  }
  // SPNG_DECODE_TRNS turns a tRNS chunk (palette or colour-key transparency)
  // into alpha, as RGBA output means; without it such pixels would be opaque.
  err = spng_decode_image(ctx.get(), pixels->data(), pixels->size() * sizeof(T), fmt, SPNG_DECODE_TRNS);
  if (err) return decode_error("image data", err);
  // libspng stops reading once the zlib stream ends, which would accept a
  // file cut inside the last IDAT's CRC or inside IEND; reading on to IEND
  // makes those truncations errors too. Only IEND's own CRC, a constant
  // after a chunk with no data, goes unread.
  err = spng_decode_chunks(ctx.get());
  if (err) return decode_error("after the image data", err);
  return {};
}

// decode() on the file at `path`.
template <class T>
Status decode_file(const std::string& path, spng_format fmt, uint32_t* width, uint32_t* height,
                   std::vector<T>* pixels) {
  Result<std::vector<uint8_t>> bytes = detail::read_file_bytes(path, detail::kMaxImageFileBytes);
  if (!bytes) return bytes.error();
  return decode(std::span<const uint8_t>(*bytes), path, fmt, kMaxDimension, width, height, pixels);
}

}  // namespace

Status save_png(const Image& image, const std::string& path) {
  if (Status valid = validate_for_save(image); !valid) return valid;
  return save_encoded({image.width, image.height, image.channels, 8, image.pixels.data(), image.pixels.size()},
                      path);
}

Status save_png16(const Image16& image, const std::string& path) {
  if (Status valid = validate_for_save(image); !valid) return valid;
  // libspng takes 16-bit samples host-endian with SPNG_FMT_PNG and writes
  // them big-endian (tested by reading the file's bytes).
  return save_encoded(
      {image.width, image.height, image.channels, 16, image.pixels.data(), image.pixels.size() * sizeof(uint16_t)},
      path);
}

Result<Image> load_png(const std::string& path) {
  Image image;
  image.channels = 4;
  if (Status s = decode_file(path, SPNG_FMT_RGBA8, &image.width, &image.height, &image.pixels); !s) return s.error();
  return image;
}

Result<Image16> load_png16(const std::string& path) {
  Image16 image;
  image.channels = 4;
  if (Status s = decode_file(path, SPNG_FMT_RGBA16, &image.width, &image.height, &image.pixels); !s)
    return s.error();
  return image;
}

namespace detail {

Result<Image> decode_png(std::span<const uint8_t> bytes, const std::string& name, uint32_t max_side) {
  Image image;
  image.channels = 4;
  if (Status s = decode(bytes, name, SPNG_FMT_RGBA8, max_side, &image.width, &image.height,
                        &image.pixels);
      !s) {
    return s.error();
  }
  return image;
}

}  // namespace detail
}  // namespace tessera
