// The shared option helpers of cli_options.hpp: fail, the value parsers,
// --size and the device options, and CLI11's errors as one line.
#include "cli_options.hpp"

#include <cstdio>
#include <cstdlib>

namespace tessera::app {

void fail(const std::string& message) {
  std::fprintf(stderr, "tessera: %s\n", message.c_str());
  std::exit(2);
}

bool parse_uint(const std::string& s, uint32_t max, uint32_t* out) {
  if (s.empty()) return false;
  uint64_t v = 0;
  for (const char c : s) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + uint64_t(c - '0');
    if (v > max) return false;
  }
  *out = uint32_t(v);
  return true;
}

UintParser whole(uint32_t lo, uint32_t hi) {
  return [lo, hi](const std::string& s, uint32_t* out) {
    uint32_t v = 0;
    if (!parse_uint(s, hi, &v) || v < lo) return false;
    *out = v;
    return true;
  };
}

bool parse_float(const std::string& s, float lo, float hi, float* out) {
  char* end = nullptr;
  const float x = std::strtof(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !(x >= lo && x <= hi)) return false;
  *out = x;
  return true;
}

std::vector<std::string> split_commas(const std::string& v) {
  std::vector<std::string> parts;
  for (size_t s = 0;;) {
    const size_t comma = v.find(',', s);
    parts.push_back(v.substr(s, comma == std::string::npos ? std::string::npos : comma - s));
    if (comma == std::string::npos) break;
    s = comma + 1;
  }
  return parts;
}

namespace {

struct Size {
  uint32_t width = 0, height = 0;
};

bool parse_size(const std::string& v, Size* out) {
  const size_t x = v.find('x');
  Size s;
  if (x == std::string::npos || !parse_uint(v.substr(0, x), 16384, &s.width) ||
      !parse_uint(v.substr(x + 1), 16384, &s.height) || s.width == 0 || s.height == 0)
    return false;
  *out = s;
  return true;
}

}  // namespace

CLI::Option* add_size_option(CLI::App& cmd, uint32_t* width, uint32_t* height, const std::string& help) {
  return add_checked<Size>(cmd, "--size", "WxH", help, "WxH with each between 1 and 16384", parse_size,
                           [width, height](const Size& s) { *width = s.width, *height = s.height; });
}

void add_device_options(CLI::App& cmd, DeviceDesc* desc, bool tile) {
  add_checked<uint32_t>(cmd, "--threads", "N",
                        "threads doing rendering work in total, the calling\n"
                        "thread included; 0: one per core (default: 0)",
                        "a whole number from 0 to 256", whole(0, 256), &desc->threads);
  add_checked<SimdTarget>(cmd, "--simd", "TARGET",
                          "best, avx512, avx2, sse4 or neon (default: best); the\n"
                          "image is the same for every target",
                          "best, avx512, avx2, sse4 or neon",
                          one_of<SimdTarget>({{"best", SimdTarget::kBest},
                                              {"avx512", SimdTarget::kAVX512},
                                              {"avx2", SimdTarget::kAVX2},
                                              {"sse4", SimdTarget::kSSE4},
                                              {"neon", SimdTarget::kNEON}}),
                          &desc->simd);
  if (!tile) return;
  add_checked<uint32_t>(
      cmd, "--tile", "N",
      "tile size in pixels, 16..128 in steps of 16, or 0 to\nchoose from the formats (default: 0)",
      "0 or a multiple of 16 from 16 to 128",
      [](const std::string& s, uint32_t* out) {
        uint32_t v = 0;
        if (!parse_uint(s, 128, &v) || (v != 0 && (v < 16 || v % 16 != 0))) return false;
        return *out = v, true;
      },
      &desc->tile_size);
}

namespace {

// CLI11's formatter with each option's description wrapped to 80 columns.
class WrappingFormatter : public CLI::Formatter {
 public:
  std::string make_option_desc(const CLI::Option* opt) const override {
    const size_t width = 80 > get_column_width() + 20 ? 80 - get_column_width() : 20;
    std::string out, line, word;
    auto flush_word = [&] {
      if (word.empty()) return;
      if (!line.empty() && line.size() + 1 + word.size() > width) out += line + "\n", line.clear();
      line += (line.empty() ? "" : " ") + word;
      word.clear();
    };
    for (const char c : CLI::Formatter::make_option_desc(opt)) {
      if (c == ' ' || c == '\n') flush_word();
      else word += c;
    }
    flush_word();
    return out + line;
  }
};

}  // namespace

std::shared_ptr<CLI::Formatter> make_formatter() {
  auto f = std::make_shared<WrappingFormatter>();
  f->column_width(30);
  return f;
}

std::string one_line(const CLI::Error& e) {
  std::string m = e.what();
  // A value add_checked refused: CLI11 says "--size: takes WxH ...".
  if (dynamic_cast<const CLI::ValidationError*>(&e) != nullptr) {
    const size_t colon = m.find(": takes ");
    if (colon != std::string::npos) m.erase(colon, 1);
  }
  // An option at the end without its value: "--size: 1 required WxH missing".
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&e) != nullptr && m.find(" required ") != std::string::npos) {
    const size_t colon = m.find(':');
    if (colon != std::string::npos) return "option " + m.substr(0, colon) + " needs a value";
  }
  const size_t newline = m.find('\n');
  return newline == std::string::npos ? m : m.substr(0, newline);
}

void refuse_extras(const CLI::App& cmd, const std::string& help_command) {
  const std::vector<std::string> extras = cmd.remaining();
  if (extras.empty()) return;
  const std::string& a = extras.front();
  fail((a.size() > 1 && a[0] == '-' ? "unknown option '" : "unexpected argument '") + a + "' for " +
       cmd.get_name() + " (see '" + help_command + "')");
}

}  // namespace tessera::app
