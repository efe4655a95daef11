// Writes an RGBA8 image, row 0 at the top, to a PNG file through libspng.
// Used by gl_reference.cpp for --png-dir; returns an empty string on success
// and otherwise a message naming the file and the cause.
#pragma once

#include <spng.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace tessera::glref {

inline std::string write_png_rgba8(const std::string& path, uint32_t width, uint32_t height,
                                   const std::vector<uint8_t>& rgba) {
  if (rgba.size() != size_t(width) * height * 4) {
    return "cannot write '" + path + "': the image holds " + std::to_string(rgba.size()) +
           " bytes, not " + std::to_string(size_t(width) * height * 4);
  }
  struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  struct CtxDeleter {
    void operator()(spng_ctx* ctx) const { spng_ctx_free(ctx); }
  };
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "wb"));
  if (!file) return "cannot create '" + path + "': " + std::strerror(errno);
  std::unique_ptr<spng_ctx, CtxDeleter> ctx(spng_ctx_new(SPNG_CTX_ENCODER));
  if (!ctx) return "cannot create a PNG encoder for '" + path + "'";

  spng_ihdr ihdr{};
  ihdr.width = width;
  ihdr.height = height;
  ihdr.bit_depth = 8;
  ihdr.color_type = SPNG_COLOR_TYPE_TRUECOLOR_ALPHA;
  int err = spng_set_png_file(ctx.get(), file.get());
  if (!err) err = spng_set_ihdr(ctx.get(), &ihdr);
  if (!err) err = spng_encode_image(ctx.get(), rgba.data(), rgba.size(), SPNG_FMT_PNG, SPNG_ENCODE_FINALIZE);
  if (err) return "cannot encode '" + path + "': " + spng_strerror(err);
  // The encoder has handed every byte to stdio; closing flushes them, and a
  // full disk shows up only here.
  if (std::fclose(file.release()) != 0) return "cannot write '" + path + "': " + std::strerror(errno);
  return {};
}

}  // namespace tessera::glref
