// JPEG files through libjpeg-turbo: load_jpeg reads baseline and progressive
// JPEGs, greyscale, YCbCr, RGB, CMYK or YCCK, into an 8-bit RGBA Image
// (detail::decode_jpeg the same from memory, for decode_image).
// Called by load_image (image_load.cpp) and by applications; the pipeline
// itself never calls this. Every failure, including any malformed,
// truncated or hostile file, becomes an Error: libjpeg's exit() on error
// and its carry-on-with-grey on corrupt data are both replaced here.
#include <cstdio>  // before jpeglib.h, which uses FILE and size_t

#include <jerror.h>
#include <jpeglib.h>

#include <algorithm>
#include <csetjmp>
#include <cstring>
#include <new>
#include <span>
#include <string>
#include <vector>

#include "core/cache_aligned.hpp"
#include "present/image_decode.hpp"
#include "present/whole_file.hpp"
#include "tessera/image.hpp"

namespace tessera {
namespace {

// The same limits as load_png: 16384 x 16384 in RGBA8 is exactly the 1 GiB
// decoded-size cap; both are checked so that each stays true if the other
// changes.
constexpr uint32_t kMaxDimension = 16384;
constexpr size_t kMaxDecodedBytes = size_t(1) << 30;

// libjpeg's own working memory, beside the decoded image. A progressive
// file keeps every DCT coefficient of the image until its last scan: 2 bytes
// per sample, so 1.5 GiB for a 16384 x 16384 colour image without chroma
// subsampling, the most a file within kMaxDimension can need. Past the cap
// libjpeg fails with JERR_NO_BACKING_STORE instead of allocating.
constexpr long kMaxWorkingBytes = long(2) << 30;

// Each progressive scan is a pass over the whole coefficient buffer, so a
// small file of many tiny scans can take minutes to decode. Encoders write
// about ten (jpegtran's default script: 10 for colour, 6 for greyscale);
// 500 leaves room for any real encoder and bounds the work.
constexpr int kMaxScans = 500;

// libjpeg reports errors through error_exit, which must not return, and
// corrupt data through emit_message(-1), after which it carries on and
// fills what it cannot decode with grey. Both record the message here and
// longjmp back to guarded(), so the caller sees an Error instead of an exit
// or a half-grey picture. `pub` comes first: libjpeg holds a pointer to it,
// and this struct is standard-layout, so that is a pointer to the whole.
struct ErrorManager {
  jpeg_error_mgr pub;
  std::jmp_buf jump;
  int msg_code = 0;  // the libjpeg message code (J_MESSAGE_CODE), or -1 for the scan limit
  char message[JMSG_LENGTH_MAX] = {};
};

ErrorManager& manager_of(j_common_ptr cinfo) { return *reinterpret_cast<ErrorManager*>(cinfo->err); }

[[noreturn]] void fail_with_libjpeg_message(j_common_ptr cinfo) {
  ErrorManager& mgr = manager_of(cinfo);
  mgr.msg_code = mgr.pub.msg_code;
  mgr.pub.format_message(cinfo, mgr.message);
  std::longjmp(mgr.jump, 1);
}

void on_error_exit(j_common_ptr cinfo) { fail_with_libjpeg_message(cinfo); }

// msg_level -1 is a warning: in libjpeg every one of them means data that is
// corrupt, truncated or inconsistent (premature end of file, bad Huffman
// code, extraneous bytes, bad ICC marker...), so each is fatal here. Levels
// 0 and up are trace messages, dropped so that nothing reaches stderr.
void on_emit_message(j_common_ptr cinfo, int msg_level) {
  if (msg_level < 0) fail_with_libjpeg_message(cinfo);
}

void on_progress(j_common_ptr cinfo) {
  const auto* dinfo = reinterpret_cast<j_decompress_ptr>(cinfo);
  if (dinfo->input_scan_number > kMaxScans) {
    ErrorManager& mgr = manager_of(cinfo);
    mgr.msg_code = -1;
    std::snprintf(mgr.message, sizeof mgr.message, "more than %d scans", kMaxScans);
    std::longjmp(mgr.jump, 1);
  }
}

// Runs `step`, a sequence of libjpeg calls, and returns false if libjpeg
// failed inside it (the message is then in `mgr`). The longjmp skips
// `step`'s frame, which is defined only if no object with a non-trivial
// destructor lives there ([csetjmp.syn]): steps hold plain pointers and
// integers only, and every allocation happens between steps. setjmp's own
// frame modifies no local after the call, so none needs to be volatile.
template <class Step>
bool guarded(ErrorManager& mgr, const Step& step) {
  if (setjmp(mgr.jump) != 0) return false;
  step();
  return true;
}

struct DecompressGuard {
  jpeg_decompress_struct* cinfo;
  ~DecompressGuard() { jpeg_destroy_decompress(cinfo); }
};

uint8_t mul255(uint32_t a, uint32_t b) { return uint8_t((a * b + 127) / 255); }

// CMYK (libjpeg converts YCCK to it) to RGB with no colour management:
// R = (1 - C)(1 - K), and so on. Files with an Adobe marker, which is nearly
// all CMYK JPEGs (Photoshop writes them), store the channels inverted, so
// there the stored values already are 1 - C and 1 - K. In place: a CMYK
// pixel and an RGBA pixel are both 4 bytes.
void cmyk_to_rgba(uint8_t* pixels, size_t count, bool inverted) {
  for (size_t i = 0; i < count; ++i) {
    uint8_t* p = pixels + 4 * i;
    const uint32_t k = inverted ? p[3] : 255u - p[3];
    for (int c = 0; c < 3; ++c) p[c] = mul255(inverted ? p[c] : 255u - p[c], k);
    p[3] = 255;
  }
}

// Decodes `bytes`, called `name` in messages; an image over `max_side`
// in either direction is refused once its header is read, before its
// pixels are allocated.
Result<Image> decode(std::span<const uint8_t> bytes, const std::string& name, uint32_t max_side) {
  const uint32_t limit = std::min(max_side, kMaxDimension);
  jpeg_decompress_struct cinfo{};
  ErrorManager mgr;
  cinfo.err = jpeg_std_error(&mgr.pub);
  mgr.pub.error_exit = on_error_exit;
  mgr.pub.emit_message = on_emit_message;
  jpeg_progress_mgr progress{};
  progress.progress_monitor = on_progress;

  // jpeg_destroy_decompress frees whatever was allocated and is safe on a
  // zeroed struct, so the guard owns cinfo even if creating it fails.
  DecompressGuard guard{&cinfo};
  if (!guarded(mgr, [&] { jpeg_create_decompress(&cinfo); })) {
    return make_error(mgr.msg_code == JERR_OUT_OF_MEMORY ? ErrorCode::kOutOfMemory : ErrorCode::kUnsupported,
                      "cannot create a JPEG decoder: " + std::string(mgr.message));
  }

  auto decode_error = [&](const char* stage) {
    switch (mgr.msg_code) {
      case JERR_IMAGE_TOO_BIG:
        return make_error(ErrorCode::kInvalidSize,
                          "'" + name + "' is too large (" + mgr.message + "): the limit is " +
                              std::to_string(kMaxDimension) + " in each direction");
      case JERR_NO_BACKING_STORE:
        return make_error(ErrorCode::kInvalidSize,
                          "'" + name + "' needs more than " + std::to_string(kMaxWorkingBytes >> 20) +
                              " MiB of decoder memory");
      case JERR_OUT_OF_MEMORY:
        return make_error(ErrorCode::kOutOfMemory,
                          "out of memory decoding '" + name + "': " + mgr.message);
      case JERR_INPUT_EMPTY:
        return make_error(ErrorCode::kMalformed, "'" + name + "' is not a valid JPEG: the file is empty");
      default:
        return make_error(ErrorCode::kMalformed,
                          "'" + name + "' is not a valid JPEG (" + stage + "): " + mgr.message);
    }
  };

  if (!guarded(mgr, [&] {
        cinfo.mem->max_memory_to_use = kMaxWorkingBytes;
        cinfo.progress = &progress;
        jpeg_mem_src(&cinfo, bytes.data(), static_cast<unsigned long>(bytes.size()));
        jpeg_read_header(&cinfo, TRUE);
      })) {
    return decode_error("header");
  }

  if (cinfo.image_width > limit || cinfo.image_height > limit) {
    return make_error(ErrorCode::kInvalidSize,
                      "'" + name + "' is " + std::to_string(cinfo.image_width) + " x " +
                          std::to_string(cinfo.image_height) + " pixels: the limit is " +
                          std::to_string(limit) + " in each direction");
  }
  // Cannot overflow: each factor is at most 16384 or 4 after the check above.
  const size_t decoded_bytes = size_t(cinfo.image_width) * cinfo.image_height * 4;
  if (decoded_bytes > kMaxDecodedBytes) {
    return make_error(ErrorCode::kInvalidSize, "'" + name + "' would decode to " +
                                                   std::to_string(decoded_bytes) +
                                                   " bytes, above the 1 GiB limit");
  }

  // libjpeg-turbo converts greyscale, YCbCr and RGB straight to RGBA with
  // alpha 255; CMYK and YCCK it only gives as CMYK, converted below.
  bool cmyk = false;
  switch (cinfo.jpeg_color_space) {
    case JCS_GRAYSCALE:
    case JCS_YCbCr:
    case JCS_RGB:
      cinfo.out_color_space = JCS_EXT_RGBA;
      break;
    case JCS_CMYK:
    case JCS_YCCK:
      cinfo.out_color_space = JCS_CMYK;
      cmyk = true;
      break;
    default:
      return make_error(ErrorCode::kUnsupported,
                        "'" + name + "' has " + std::to_string(cinfo.num_components) +
                            " colour components in no colour space libjpeg can convert to RGB");
  }

  Image image;
  image.width = cinfo.image_width;
  image.height = cinfo.image_height;
  image.channels = 4;
  try {
    detail::resize_huge(image.pixels, decoded_bytes);
  } catch (const std::bad_alloc&) {
    return make_error(ErrorCode::kOutOfMemory, "cannot allocate " + std::to_string(decoded_bytes) +
                                                   " bytes to decode '" + name + "'");
  }

  // jpeg_finish_decompress reads on to the EOI marker, so a file cut after
  // the last scan's data is an error too, as is one cut anywhere before.
  uint8_t* const pixels = image.pixels.data();
  const size_t stride = size_t(image.width) * 4;
  bool stalled = false;
  if (!guarded(mgr, [&] {
        jpeg_start_decompress(&cinfo);
        while (cinfo.output_scanline < cinfo.output_height) {
          JSAMPROW row = pixels + size_t(cinfo.output_scanline) * stride;
          if (jpeg_read_scanlines(&cinfo, &row, 1) != 1) {
            stalled = true;
            return;
          }
        }
        jpeg_finish_decompress(&cinfo);
      })) {
    return decode_error("image data");
  }
  // Only a suspending data source returns no rows, and the memory one never
  // suspends; refusing it anyway keeps a future source from looping here.
  if (stalled) {
    return make_error(ErrorCode::kMalformed, "'" + name + "' is not a valid JPEG: the decoder returned no rows");
  }
  if (cmyk) cmyk_to_rgba(pixels, size_t(image.width) * image.height, cinfo.saw_Adobe_marker);
  return image;
}

}  // namespace

Result<Image> load_jpeg(const std::string& path) {
  Result<std::vector<uint8_t>> bytes = detail::read_file_bytes(path, detail::kMaxImageFileBytes);
  if (!bytes) return bytes.error();
  return decode(*bytes, path, kMaxDimension);
}

namespace detail {

Result<Image> decode_jpeg(std::span<const uint8_t> bytes, const std::string& name, uint32_t max_side) {
  return decode(bytes, name, max_side);
}

}  // namespace detail
}  // namespace tessera
