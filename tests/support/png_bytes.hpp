// PNG bytes made by hand for the tests that feed decoders headers: PNG's
// CRC-32 and a signature plus a valid IHDR claiming width x height RGBA8
// with no image data, enough for a header check to decide.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace tessera::test {

// PNG's CRC-32 (ISO 3309, reflected polynomial 0xEDB88320), bit by bit.
inline uint32_t crc32(const uint8_t* data, size_t size) {
  uint32_t crc = 0xFFFFFFFFu;
  for (size_t i = 0; i < size; ++i) {
    crc ^= data[i];
    for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return crc ^ 0xFFFFFFFFu;
}

inline void put_be32(std::vector<uint8_t>& out, uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(uint8_t(v >> shift));
}

// The signature and IHDR (8-bit RGBA, deflate, no interlace), CRC included.
inline std::vector<uint8_t> png_header_only(uint32_t width, uint32_t height) {
  std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  put_be32(png, 13);
  const size_t type_at = png.size();
  for (char c : {'I', 'H', 'D', 'R'}) png.push_back(uint8_t(c));
  put_be32(png, width);
  put_be32(png, height);
  for (uint8_t b : {8, 6, 0, 0, 0}) png.push_back(b);
  put_be32(png, crc32(png.data() + type_at, png.size() - type_at));
  return png;
}

}  // namespace tessera::test
