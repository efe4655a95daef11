// glTF files made by the tests themselves: a .glb from a JSON text and the
// bytes of its BIN chunk, base64 data URIs, a little-endian byte builder for
// buffers, and file helpers. Shared by gltf_load_test and
// scene_bad_input_test, which build the small and the broken files they
// check from these instead of keeping binaries.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <span>
#include <string>
#include <vector>

namespace tessera::test_gltf {

inline void put_u32(std::vector<uint8_t>* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(uint8_t(v >> (8 * i)));
}

// A GLB 2.0: header, JSON chunk (padded with spaces) and, when `bin` is
// not empty, a BIN chunk (padded with zeros), lengths as the format says.
inline std::vector<uint8_t> make_glb(const std::string& json, const std::vector<uint8_t>& bin) {
  std::string text = json;
  while (text.size() % 4 != 0) text += ' ';
  std::vector<uint8_t> data = bin;
  while (data.size() % 4 != 0) data.push_back(0);
  const uint32_t total = uint32_t(12 + 8 + text.size() + (data.empty() ? 0 : 8 + data.size()));
  std::vector<uint8_t> out;
  put_u32(&out, 0x46546C67);  // "glTF"
  put_u32(&out, 2);
  put_u32(&out, total);
  put_u32(&out, uint32_t(text.size()));
  put_u32(&out, 0x4E4F534A);  // "JSON"
  out.insert(out.end(), text.begin(), text.end());
  if (!data.empty()) {
    put_u32(&out, uint32_t(data.size()));
    put_u32(&out, 0x004E4942);  // "BIN\0"
    out.insert(out.end(), data.begin(), data.end());
  }
  return out;
}

// A .glb whose JSON is `{"asset": {"version": "2.0"}, "buffers": [one
// buffer of bin.size() bytes], <parts>}`: `parts` is the rest of the JSON
// object's members, without braces.
inline std::vector<uint8_t> glb_with(const std::string& parts, const std::vector<uint8_t>& bin) {
  std::string json = R"({"asset": {"version": "2.0"})";
  if (!bin.empty()) json += R"(, "buffers": [{"byteLength": )" + std::to_string(bin.size()) + "}]";
  if (!parts.empty()) json += ", " + parts;
  json += "}";
  return make_glb(json, bin);
}

inline std::string base64(std::span<const uint8_t> bytes) {
  static const char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const uint32_t b0 = bytes[i], b1 = i + 1 < bytes.size() ? bytes[i + 1] : 0,
                   b2 = i + 2 < bytes.size() ? bytes[i + 2] : 0;
    const uint32_t v = b0 << 16 | b1 << 8 | b2;
    out += kDigits[(v >> 18) & 63];
    out += kDigits[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kDigits[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kDigits[v & 63] : '=';
  }
  return out;
}

inline std::string data_uri(const std::vector<uint8_t>& bytes, const std::string& mime = "application/octet-stream") {
  return "data:" + mime + ";base64," + base64(bytes);
}

// Little-endian values appended to a buffer, each field at an offset the
// caller keeps.
struct Bytes {
  std::vector<uint8_t> data;

  template <class T>
  Bytes& put(T v) {
    uint8_t raw[sizeof(T)];
    std::memcpy(raw, &v, sizeof(T));
    for (uint8_t byte : raw) data.push_back(byte);  // not insert(): GCC 12 warns falsely (-Wstringop-overflow)
    return *this;
  }
  template <class T>
  Bytes& put_all(std::initializer_list<T> values) {
    for (T v : values) put(v);
    return *this;
  }
  // Pads with zeros to a multiple of `alignment` and returns the new size.
  size_t align(size_t alignment = 4) {
    while (data.size() % alignment != 0) data.push_back(0);
    return data.size();
  }
  size_t size() const { return data.size(); }
};

inline std::span<const std::byte> as_bytes(const std::vector<uint8_t>& v) {
  return {reinterpret_cast<const std::byte*>(v.data()), v.size()};
}

inline std::vector<uint8_t> read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_file(const std::filesystem::path& path, std::span<const uint8_t> bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

inline void write_file(const std::filesystem::path& path, const std::string& text) {
  write_file(path, std::span(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

}  // namespace tessera::test_gltf
