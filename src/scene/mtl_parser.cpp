// MTL files (the materials an OBJ's mtllib names) into MtlMaterial records
// (obj_parser.hpp), for obj_loader.cpp, which maps them onto Material and
// loads their textures. Each statement is read as Wavefront's MTL
// specification and tinyobjloader, which this loader once used, read it:
// numbers missing from Kd/Ks/Ke are 0, a texture statement is options
// then a file name that may hold spaces, and a number that is not one is
// an error with its line rather than a silent 0.
#include <algorithm>
#include <cstddef>
#include <iterator>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "scene/obj_parser.hpp"

namespace tessera::scene::obj {
namespace {

// Reads up to `n` numbers from the start of `words` (MTL lets trailing
// ones be left out); the problem when a word there is not a number.
std::optional<std::string> numbers(const std::vector<std::string_view>& words, float* out, size_t n) {
  for (size_t i = 0; i < n && i < words.size(); ++i) {
    if (std::optional<std::string> problem = parse_float(words[i], out[i])) return problem;
  }
  return std::nullopt;
}

// The first word of `rest` and what follows it.
std::string_view first_word(std::string_view& rest) {
  size_t i = 0;
  while (i < rest.size() && is_space(rest[i])) ++i;
  size_t end = i;
  while (end < rest.size() && !is_space(rest[end])) ++end;
  const std::string_view word = rest.substr(i, end - i);
  rest.remove_prefix(end);
  return word;
}

// Options of a texture statement that take this many words after them;
// only -clamp, -s, -o and -bm change what this loader does.
struct Option {
  const char* name;
  size_t words;
};
constexpr Option kSkippedOptions[] = {{"-blendu", 1}, {"-blendv", 1},  {"-boost", 1}, {"-t", 3},         {"-type", 1},
                                      {"-texres", 1}, {"-imfchan", 1}, {"-mm", 2},    {"-colorspace", 1}};

// How many of the next (up to) `most` words are numbers: -s, -o and -t
// take one to three, and a file name may follow at once.
size_t leading_numbers(std::string_view rest, size_t most) {
  size_t n = 0;
  float ignored = 0;
  while (n < most) {
    std::string_view probe = rest;
    const std::string_view word = first_word(probe);
    if (word.empty() || parse_float(word, ignored)) break;
    rest = probe;
    ++n;
  }
  return n;
}

// "[options] file": the options into `tex`, then the rest of the line (a
// name may hold spaces) as its file. A statement with options only keeps
// the file an earlier one of the same map gave.
std::optional<std::string> texture(std::string_view rest, MtlTexture& tex) {
  for (;;) {
    while (!rest.empty() && is_space(rest.front())) rest.remove_prefix(1);
    if (rest.empty()) return std::nullopt;
    std::string_view after = rest;
    const std::string_view option = first_word(after);
    if (option.empty() || option[0] != '-' || after.empty()) break;  // an option needs a space after it
    if (option == "-clamp") {
      tex.clamp = first_word(after).substr(0, 3) != "off";
    } else if (option == "-bm") {
      std::string_view probe = after;
      float value = 1.0f;
      if (!parse_float(first_word(probe), value)) {
        tex.bump_multiplier = value;
        after = probe;
      }
    } else if (option == "-s" || option == "-o") {
      float* out = option == "-s" ? tex.scale : tex.offset;
      const size_t n = leading_numbers(after, 3);
      std::vector<std::string_view> words;
      for (size_t i = 0; i < n; ++i) words.push_back(first_word(after));
      if (std::optional<std::string> problem = numbers(words, out, n)) return std::string(option) + ": " + *problem;
    } else {
      const Option* skipped = nullptr;
      for (const Option& o : kSkippedOptions) {
        if (option == o.name) skipped = &o;
      }
      if (!skipped) break;  // not an option: the file name starts here
      const size_t n = option == "-t" ? leading_numbers(after, 3) : option == "-mm" ? leading_numbers(after, 2) : 1;
      for (size_t i = 0; i < n; ++i) first_word(after);
    }
    rest = after;
  }
  tex.name = std::string(rest);
  return std::nullopt;
}

class MtlParser {
 public:
  MtlParser(std::vector<MtlMaterial>& out, std::vector<std::string>& warnings) : out_(out), warnings_(warnings) {}

  std::optional<std::string> run(std::string_view text) {
    LineReader reader(text);
    std::string_view line;
    while (reader.next(line)) {
      line_ = reader.number();
      line = trim(line);
      if (line.empty() || line[0] == '#') continue;
      if (std::optional<std::string> problem = statement(line)) {
        return "line " + std::to_string(line_) + ": " + *problem;
      }
    }
    out_.push_back(std::move(current_));
    return std::nullopt;
  }

 private:
  // `keyword` then `count` numbers into `value`: those left out are 0.
  static std::optional<std::string> read_numbers(std::string_view keyword, std::string_view rest, float* value,
                                                 size_t count) {
    std::fill_n(value, count, 0.0f);
    if (std::optional<std::string> problem = numbers(split_words(rest), value, count)) {
      return std::string(keyword) + ": " + *problem;
    }
    return std::nullopt;
  }

  std::optional<std::string> statement(std::string_view line) {
    MtlMaterial& m = current_;
    auto rest_of = [&](std::string_view keyword) { return line.substr(keyword.size() + 1); };
    if (starts_with_keyword(line, "newmtl")) {
      if (!m.name.empty()) out_.push_back(std::move(m));
      m = MtlMaterial{};
      has_d_ = has_tr_ = kn_seen_ = false;
      m.name = std::string(rest_of("newmtl"));
      return std::nullopt;
    }
    struct Numbers {
      const char* keyword;
      float* values;
      size_t count;
      bool* given;  // null: not recorded
    };
    const Numbers statements[] = {{"Kd", m.diffuse, 3, &m.kd},    {"Ks", m.specular, 3, nullptr},
                                  {"Ke", m.emission, 3, &m.ke},   {"Ns", &m.shininess, 1, &m.ns},
                                  {"Pr", &m.roughness, 1, &m.pr}, {"Pm", &m.metallic, 1, &m.pm}};
    for (const Numbers& n : statements) {
      if (!starts_with_keyword(line, n.keyword)) continue;
      if (n.given) *n.given = true;
      return read_numbers(n.keyword, rest_of(n.keyword), n.values, n.count);
    }
    // d is opacity, Tr (some exporters) transparency; d wins when both.
    if (starts_with_keyword(line, "d")) {
      if (has_tr_) both_d_and_tr();
      has_d_ = true;
      return read_numbers("d", rest_of("d"), &m.dissolve, 1);
    }
    if (starts_with_keyword(line, "Tr")) {
      has_tr_ = true;
      if (has_d_) {
        both_d_and_tr();
        return std::nullopt;
      }
      float tr = 0.0f;
      if (std::optional<std::string> problem = read_numbers("Tr", rest_of("Tr"), &tr, 1)) return problem;
      m.dissolve = 1.0f - tr;
      return std::nullopt;
    }
    struct Map {
      const char* keyword;
      MtlTexture* texture;
    };
    const Map maps[] = {{"map_Kd", &m.diffuse_map}, {"map_Ks", &m.specular_map}, {"map_bump", &m.bump_map},
                        {"map_Bump", &m.bump_map},  {"bump", &m.bump_map},       {"map_d", &m.alpha_map},
                        {"norm", &m.normal_map},    {"map_Ke", &m.emissive_map}, {"map_Ka", &m.ambient_map}};
    for (const Map& map : maps) {
      if (!starts_with_keyword(line, map.keyword)) continue;
      if (std::optional<std::string> problem = texture(rest_of(map.keyword), *map.texture)) {
        return std::string(map.keyword) + " " + *problem;
      }
      return std::nullopt;
    }
    // The first map_Kn, a normal map some exporters write instead of norm.
    if (starts_with_keyword(line, "map_Kn") && !kn_seen_) {
      kn_seen_ = true;
      MtlTexture kn;
      if (std::optional<std::string> problem = texture(rest_of("map_Kn"), kn)) return "map_Kn " + *problem;
      m.kn_map = kn;
      return std::nullopt;
    }
    const std::string_view unused[][3] = {
        {"map_Ns"}, {"disp", "map_disp", "map_Disp"}, {"refl"}, {"map_Pr"}, {"map_Pm"}, {"map_Ps"}};
    for (size_t i = 0; i < std::size(unused); ++i) {
      for (std::string_view keyword : unused[i]) {
        if (!keyword.empty() && starts_with_keyword(line, keyword)) {
          // Only named in a warning: options it cannot read do not matter.
          MtlTexture ignored;
          if (!texture(rest_of(keyword), ignored)) m.ignored[i] = m.ignored[i] || !ignored.name.empty();
          return std::nullopt;
        }
      }
    }
    return std::nullopt;  // Ka, Kt, Ni, illum and the rest: nothing here uses them
  }

  void both_d_and_tr() {
    warnings_.push_back("line " + std::to_string(line_) + ": material " + quoted(current_.name) +
                        " gives both d and Tr; d is used");
  }

  std::vector<MtlMaterial>& out_;
  std::vector<std::string>& warnings_;
  MtlMaterial current_;
  uint64_t line_ = 0;
  bool has_d_ = false, has_tr_ = false, kn_seen_ = false;
};

}  // namespace

std::optional<std::string> parse_mtl(std::string_view text, std::vector<MtlMaterial>& out,
                                     std::vector<std::string>& warnings) {
  return MtlParser(out, warnings).run(text);
}

}  // namespace tessera::scene::obj
