// Wavefront OBJ with its MTL libraries into a scene::Model (scene.hpp), for
// load_scene and `tessera render FILE.obj`. tinyobjloader (Debian's, float
// build) reads the faces, groups and materials; this file validates the text
// before it does, re-reads the numbers exactly, de-duplicates vertices per
// (v, vt, vn) triple into indexed primitives, maps MTL onto the glTF-style
// Material and decodes the texture images.
//
// Conventions a reader cannot see from the code:
// - One node per tinyobjloader shape (a `g` or `o` group with faces), each
//   with its own mesh of one triangle-list primitive per material. Faces
//   with no material, or an unknown one, have material -1.
// - OBJ's texture v grows upwards; Tessera's v = 0 is the image's top row,
//   so every vt is stored as (u, 1 - v) and the MTL's -o/-s options are
//   turned into the matching TextureUse transform.
// - Normals are normalised as read. A primitive without them (or with them
//   on only some of its corners, with a warning) has none: the renderer
//   derives flat ones.
// - Lines (`l`) are read here, not by tinyobjloader, which copies a group's
//   lines again at every `usemtl` (quadratic in the file) and drops groups
//   that hold only lines: they become line-list nodes, one per group, after
//   the face nodes. Points (`p`) are ignored with a warning.
// - MTL: Kd and d (or 1 - Tr) are the base colour and alpha (alpha < 1:
//   blend; map_d: alpha from that mask, then cut out at 0.5); map_Kd the
//   base colour texture; Ks/map_Ks specular; Ns is the Blinn-Phong
//   exponent and, as glTF roughness, (2 / (Ns + 2))^(1/4) (alpha = r^2 the
//   Beckmann slope of that exponent, Walter et al. 2007), unless Pr gives
//   it; metallic is 0 unless Pm gives it; map_bump/bump the bump map (-bm
//   its scale); norm/map_Kn the normal map; Ke/map_Ke emission; map_Ka the
//   light map (on the one UV set OBJ has).
#include <sys/stat.h>
#include <tiny_obj_loader.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <istream>
#include <map>
#include <memory>
#include <optional>
#include <streambuf>
#include <string>
#include <string_view>
#include <system_error>
#include <unordered_map>
#include <utility>
#include <vector>

#include "present/whole_file.hpp"
#include "tessera/image.hpp"
#include "tessera/scene.hpp"

namespace tessera::scene {
namespace {

// tinyobjloader's own limit on the corners of one face (mesh_t keeps them
// in an unsigned char), and what keeps its ear clipping, quadratic to cubic
// in the corner count, from hanging on a crafted face.
constexpr size_t kMaxFaceCorners = 255;

Error malformed(const std::string& path, const std::string& problem) {
  return make_error(ErrorCode::kMalformed, path + ": " + problem);
}

bool is_space(char c) { return c == ' ' || c == '\t'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

std::string quoted(std::string_view s) { return "'" + std::string(s) + "'"; }

// Splits text into lines as tinyobjloader's safeGetline does (\n, \r and
// \r\n each end one), so that line numbers here and in its messages agree.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}

  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    start_ = pos_;
    size_t end = pos_;
    while (end < text_.size() && text_[end] != '\n' && text_[end] != '\r') ++end;
    line = text_.substr(pos_, end - pos_);
    if (end < text_.size()) end += (text_[end] == '\r' && end + 1 < text_.size() && text_[end + 1] == '\n') ? 2 : 1;
    pos_ = end;
    ++number_;
    return true;
  }
  uint64_t number() const { return number_; }
  size_t start() const { return start_; }  // offset of the current line in the text

 private:
  std::string_view text_;
  size_t pos_ = 0, start_ = 0;
  uint64_t number_ = 0;
};

// The whitespace-separated words of a line.
std::vector<std::string_view> split_words(std::string_view s) {
  std::vector<std::string_view> words;
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && is_space(s[i])) ++i;
    const size_t begin = i;
    while (i < s.size() && !is_space(s[i])) ++i;
    if (i > begin) words.push_back(s.substr(begin, i - begin));
  }
  return words;
}

// A line's keyword: the first word, when a space or tab follows it (as
// tinyobjloader tests `token[0] == 'v' && IS_SPACE(token[1])`).
bool starts_with_keyword(std::string_view line, std::string_view keyword) {
  return line.size() > keyword.size() && line.substr(0, keyword.size()) == keyword && is_space(line[keyword.size()]);
}

// A whole word as a float, through std::from_chars (correctly rounded to
// double, then to float), not tinyobjloader's parser: that one reaches for
// libm's pow on exponents and on more than seven decimals, which would tie
// vertex positions to a libm version, and it reads "nan" or "1.#QNAN" as 0.
std::optional<std::string> parse_float(std::string_view word, float& out) {
  std::string_view digits = word;
  if (!digits.empty() && digits[0] == '+') digits.remove_prefix(1);  // tinyobjloader takes "+1"
  if (digits.empty() || digits[0] == '+') return quoted(word) + " is not a number";
  double value = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec == std::errc::result_out_of_range) return quoted(word) + " is out of range";
  if (ec != std::errc() || end != digits.data() + digits.size()) return quoted(word) + " is not a number";
  if (!std::isfinite(value)) return quoted(word) + " is not finite";
  out = float(value);
  if (!std::isfinite(out)) return quoted(word) + " is too large for a float";
  return std::nullopt;
}

// The vertices, normals and texture coordinates as this file's own parser
// read them, and everything else the scan found: what tinyobjloader leaves
// out (lines, mtllib names as written) or gets wrong.
struct ObjCorner {
  int32_t v = -1, t = -1, n = -1;  // 0-based; -1: not given (v is always given)
};

struct ObjLine {
  std::vector<ObjCorner> corners;
  uint32_t group = 0;    // index into ObjScan::group_names
  std::string material;  // the usemtl in force, "" for none
};

struct ObjScan {
  std::vector<Vec3f> positions;
  std::vector<Vec4f> colors;  // one per position when every `v` line has r g b, else empty
  std::vector<Vec3f> normals;
  std::vector<Vec2f> texcoords;                           // v already flipped
  std::vector<std::pair<std::string, uint64_t>> mtllibs;  // file name, line
  std::vector<std::string> group_names;
  std::vector<ObjLine> lines;
  uint64_t faces = 0;    // with three or more corners
  uint64_t points = 0;   // `p` elements, ignored
  std::string filtered;  // the text for tinyobjloader: `l`, `p`, `t` and `vw` lines commented out
};

// mtllib names may use Windows separators; tinyobjloader would read "\x"
// as an escaped x. A backslash before a space keeps the space in the name
// (its escape); every other backslash is a separator.
std::vector<std::string> mtllib_names(std::string_view rest) {
  std::vector<std::string> names;
  std::string name;
  for (size_t i = 0; i < rest.size(); ++i) {
    const char c = rest[i];
    if (c == '\\' && i + 1 < rest.size() && rest[i + 1] == ' ') {
      name += ' ';
      ++i;
    } else if (c == '\\') {
      name += '/';
    } else if (is_space(c)) {
      if (!name.empty()) names.push_back(std::move(name));
      name.clear();
    } else {
      name += c;
    }
  }
  if (!name.empty()) names.push_back(std::move(name));
  return names;
}

class ObjScanner {
 public:
  ObjScanner(std::string_view text, const std::string& path) : text_(text), path_(path) {}

  Result<ObjScan> run() {
    scan_.filtered.assign(text_.data(), text_.size());
    scan_.group_names.push_back("");
    LineReader reader(text_);
    std::string_view raw;
    while (reader.next(raw)) {
      line_ = reader.number();
      size_t lead = 0;
      while (lead < raw.size() && is_space(raw[lead])) ++lead;
      std::string_view line = raw.substr(lead);
      if (line.empty() || line[0] == '#') continue;
      std::optional<std::string> problem;
      const bool element = starts_with_keyword(line, "v") || starts_with_keyword(line, "vn") ||
                           starts_with_keyword(line, "vt") || starts_with_keyword(line, "f") ||
                           starts_with_keyword(line, "l");
      if (const size_t hash = line.find('#'); element && hash != std::string_view::npos) {
        // "v 1 2 3 # corner" is common; tinyobjloader would read the
        // comment as a colour or an index, so it sees spaces instead.
        std::fill_n(scan_.filtered.begin() + ptrdiff_t(reader.start() + lead + hash), line.size() - hash, ' ');
        line = line.substr(0, hash);
      }
      if (starts_with_keyword(line, "v")) {
        problem = vertex(line.substr(2));
      } else if (starts_with_keyword(line, "vn")) {
        problem = normal(line.substr(3));
      } else if (starts_with_keyword(line, "vt")) {
        problem = texcoord(line.substr(3));
      } else if (starts_with_keyword(line, "f")) {
        problem = face(line.substr(2));
      } else if (starts_with_keyword(line, "l")) {
        problem = polyline(line.substr(2));
        comment_out(reader.start() + lead);
      } else if (starts_with_keyword(line, "p")) {
        ++scan_.points;
        comment_out(reader.start() + lead);
      } else if (starts_with_keyword(line, "t") || starts_with_keyword(line, "vw")) {
        // Subdivision tags and skin weights: unused here, and tinyobjloader
        // copies every tag read so far into each shape it closes.
        comment_out(reader.start() + lead);
      } else if (starts_with_keyword(line, "mtllib")) {
        const std::vector<std::string> names = mtllib_names(line.substr(7));
        if (names.empty()) warnings_.push_back("line " + std::to_string(line_) + ": mtllib names no file");
        for (const std::string& name : names) scan_.mtllibs.emplace_back(name, line_);
      } else if (starts_with_keyword(line, "usemtl")) {
        const std::vector<std::string_view> words = split_words(line.substr(7));
        material_ = words.empty() ? std::string() : std::string(words[0]);
      } else if (starts_with_keyword(line, "g")) {
        std::string name;
        for (std::string_view word : split_words(line.substr(2))) name += (name.empty() ? "" : " ") + std::string(word);
        start_group(std::move(name));
      } else if (starts_with_keyword(line, "o")) {
        start_group(std::string(trim(line.substr(2))));
      }
      if (problem) return malformed(path_, "line " + std::to_string(line_) + ": " + *problem);
    }
    if (!all_colors_) scan_.colors.clear();
    return std::move(scan_);
  }

  std::vector<std::string>& warnings() { return warnings_; }

 private:
  void comment_out(size_t offset) { scan_.filtered[offset] = '#'; }

  void start_group(std::string name) {
    scan_.group_names.push_back(std::move(name));
    group_ = uint32_t(scan_.group_names.size() - 1);
  }

  // The words as floats; `what` and `number` (1-based) name the element.
  static std::optional<std::string> parse_all(const std::vector<std::string_view>& words, float* out, const char* what,
                                              size_t number) {
    for (size_t i = 0; i < words.size(); ++i) {
      if (std::optional<std::string> problem = parse_float(words[i], out[i])) {
        return std::string(what) + " " + std::to_string(number) + ": " + *problem;
      }
    }
    return std::nullopt;
  }

  // v x y z [w] or v x y z r g b (tinyobjloader's vertex colours).
  std::optional<std::string> vertex(std::string_view rest) {
    const std::vector<std::string_view> words = split_words(rest);
    if (words.size() < 3 || words.size() > 7) {
      return "vertex " + std::to_string(scan_.positions.size() + 1) + " has " + std::to_string(words.size()) +
             " numbers; it needs x y z, with w or r g b after them";
    }
    float values[7] = {};
    if (auto problem = parse_all(words, values, "vertex", scan_.positions.size() + 1)) return problem;
    scan_.positions.push_back({values[0], values[1], values[2]});
    if (words.size() >= 6) {
      scan_.colors.push_back({values[3], values[4], values[5], 1.0f});
    } else {
      all_colors_ = false;
    }
    return std::nullopt;
  }

  std::optional<std::string> normal(std::string_view rest) {
    const std::vector<std::string_view> words = split_words(rest);
    if (words.size() != 3) {
      return "normal " + std::to_string(scan_.normals.size() + 1) + " has " + std::to_string(words.size()) +
             " numbers, not 3";
    }
    float n[3];
    if (auto problem = parse_all(words, n, "normal", scan_.normals.size() + 1)) return problem;
    const float length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (length > 0 && std::isfinite(length)) {
      scan_.normals.push_back({n[0] / length, n[1] / length, n[2] / length});
    } else {
      scan_.normals.push_back({n[0], n[1], n[2]});
    }
    return std::nullopt;
  }

  std::optional<std::string> texcoord(std::string_view rest) {
    const std::vector<std::string_view> words = split_words(rest);
    if (words.empty() || words.size() > 3) {
      return "texture coordinate " + std::to_string(scan_.texcoords.size() + 1) + " has " +
             std::to_string(words.size()) + " numbers; it needs u [v [w]]";
    }
    float uvw[3] = {};
    if (auto problem = parse_all(words, uvw, "texture coordinate", scan_.texcoords.size() + 1)) return problem;
    scan_.texcoords.push_back({uvw[0], 1.0f - uvw[1]});
    return std::nullopt;
  }

  // One OBJ number of a corner (v, vt or vn) resolved to 0-based: positive
  // counts from 1, negative back from the last one defined so far, 0 is
  // invalid. Only elements defined before the line may be named, which is
  // also all tinyobjloader's triangulation can see.
  std::optional<std::string> resolve(std::string_view word, std::string_view part, size_t defined, const char* what,
                                     const char* plural, int32_t& out) {
    int64_t value = 0;
    const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), value);
    if (part.empty() || ec != std::errc() || end != part.data() + part.size()) {
      return "corner " + quoted(word) + ": " + quoted(part) + " is not a " + what + " index";
    }
    const int64_t resolved = value > 0 ? value - 1 : int64_t(defined) + value;
    if (value != 0 && resolved >= 0 && uint64_t(resolved) < defined && value <= INT32_MAX && value >= -INT32_MAX) {
      out = int32_t(resolved);
      return std::nullopt;
    }
    const std::string named = "corner " + quoted(word) + " names " + what + " " + std::to_string(value);
    if (value == 0) return named + " (OBJ counts from 1)";
    return named + ", but " + std::to_string(defined) + " " + (defined == 1 ? what : plural) +
           (defined == 1 ? " is" : " are") + " defined before it";
  }

  // i, i/j, i//k or i/j/k, each checked against what is defined so far.
  std::optional<std::string> corner(std::string_view word, ObjCorner& c) {
    std::string_view parts[3];
    size_t count = 0, begin = 0;
    for (size_t i = 0; i <= word.size(); ++i) {
      if (i == word.size() || word[i] == '/') {
        if (count == 3) return "corner " + quoted(word) + " has more than three numbers";
        parts[count++] = word.substr(begin, i - begin);
        begin = i + 1;
      }
    }
    if (auto p = resolve(word, parts[0], scan_.positions.size(), "vertex", "vertices", c.v)) return p;
    const bool t_given = count >= 2 && !(count == 3 && parts[1].empty());
    if (t_given) {
      if (auto p = resolve(word, parts[1], scan_.texcoords.size(), "texture coordinate", "texture coordinates", c.t)) {
        return p;
      }
    }
    if (count == 3) {
      if (auto p = resolve(word, parts[2], scan_.normals.size(), "normal", "normals", c.n)) return p;
    }
    return std::nullopt;
  }

  std::optional<std::string> corners(std::string_view rest, std::vector<ObjCorner>& out, size_t max_corners) {
    const std::vector<std::string_view> words = split_words(rest);
    if (words.size() > max_corners) {
      return std::to_string(words.size()) + " corners; at most " + std::to_string(max_corners) + " are read";
    }
    out.resize(words.size());
    for (size_t i = 0; i < words.size(); ++i) {
      if (std::optional<std::string> problem = corner(words[i], out[i])) return problem;
    }
    return std::nullopt;
  }

  std::optional<std::string> face(std::string_view rest) {
    std::vector<ObjCorner> cs;
    if (std::optional<std::string> problem = corners(rest, cs, kMaxFaceCorners)) return "face: " + *problem;
    if (cs.size() >= 3) ++scan_.faces;  // fewer: tinyobjloader skips it with a warning
    return std::nullopt;
  }

  std::optional<std::string> polyline(std::string_view rest) {
    ObjLine line;
    if (std::optional<std::string> problem = corners(rest, line.corners, SIZE_MAX)) return "line: " + *problem;
    if (line.corners.size() < 2) {
      warnings_.push_back("line " + std::to_string(line_) + ": a line element with fewer than two corners, skipped");
      return std::nullopt;
    }
    line.group = group_;
    line.material = material_;
    scan_.lines.push_back(std::move(line));
    return std::nullopt;
  }

  std::string_view text_;
  const std::string& path_;
  ObjScan scan_;
  std::vector<std::string> warnings_;
  uint64_t line_ = 0;
  bool all_colors_ = true;
  uint32_t group_ = 0;
  std::string material_;
};

// ---- Files and paths

std::string directory_of(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return "";
  return slash == 0 ? "/" : path.substr(0, slash);
}

std::string join_path(const std::string& dir, const std::string& name) {
  if (name.empty() || name[0] == '/' || dir.empty()) return name;
  return dir.back() == '/' ? dir + name : dir + "/" + name;
}

std::string forward_slashes(std::string name) {
  std::replace(name.begin(), name.end(), '\\', '/');
  return name;
}

bool is_regular_file(const std::string& path) {
  struct stat info {};
  return ::stat(path.c_str(), &info) == 0 && S_ISREG(info.st_mode);
}

// A whole OBJ or MTL file, through the one reader of input files.
Result<std::string> read_file(const std::string& path, uint64_t max_bytes) {
  std::string text;
  if (std::optional<detail::ReadFailure> failure = detail::read_whole_file(path, max_bytes, text)) {
    return detail::read_error(path, *failure);
  }
  return text;
}

// OBJ and MTL are text: a NUL byte means a binary file (and would end
// tinyobjloader's C-string parsing of the line early).
std::optional<std::string> binary_problem(std::string_view text) {
  const size_t nul = text.find('\0');
  if (nul == std::string_view::npos) return std::nullopt;
  return "byte " + std::to_string(nul) + " is NUL: not a text file";
}

// A stream over text already in memory, without the copy std::stringbuf makes.
class ViewBuf : public std::streambuf {
 public:
  explicit ViewBuf(std::string& text) { setg(text.data(), text.data(), text.data() + text.size()); }
};

// ---- MTL

// What LoadMtl does not say: which statements a material gave, where
// tinyobjloader only fills in defaults (Kd 0, Ke 0, Ns 1, Pr 0, Pm 0).
struct MtlGiven {
  std::string name;
  bool kd = false, ke = false, ns = false, pr = false, pm = false;
};

// Walks the MTL as LoadMtl does (same line ends, trimming and keywords),
// producing one entry per material in the order LoadMtl appends them.
std::vector<MtlGiven> scan_mtl(std::string_view text) {
  std::vector<MtlGiven> out;
  MtlGiven current;
  LineReader reader(text);
  std::string_view raw;
  while (reader.next(raw)) {
    while (!raw.empty() && is_space(raw.back())) raw.remove_suffix(1);
    while (!raw.empty() && is_space(raw.front())) raw.remove_prefix(1);
    if (raw.empty() || raw[0] == '#') continue;
    if (starts_with_keyword(raw, "newmtl")) {
      if (!current.name.empty()) out.push_back(current);
      current = MtlGiven{};
      current.name = std::string(raw.substr(7));
    } else if (starts_with_keyword(raw, "Kd")) {
      current.kd = true;
    } else if (starts_with_keyword(raw, "Ke")) {
      current.ke = true;
    } else if (starts_with_keyword(raw, "Ns")) {
      current.ns = true;
    } else if (starts_with_keyword(raw, "Pr")) {
      current.pr = true;
    } else if (starts_with_keyword(raw, "Pm")) {
      current.pm = true;
    }
  }
  out.push_back(current);
  return out;
}

struct MtlSource {
  std::string file;  // as resolved
  std::string dir;   // textures are relative to it
  MtlGiven given;
};

// Every MTL the OBJ names, loaded up front (see PreloadedMaterials).
struct Materials {
  std::vector<tinyobj::material_t> list;
  std::map<std::string, int> by_name;  // first definition wins, as in tinyobjloader
  std::vector<MtlSource> sources;      // one per entry of list
};

Status load_mtls(const std::string& path, const ObjScan& scan, const LoadLimits& limits, Materials& out,
                 std::vector<std::string>& warnings) {
  const std::string obj_dir = directory_of(path);
  std::vector<std::string> done;
  for (const auto& [name, line] : scan.mtllibs) {
    const std::string file = join_path(obj_dir, name);
    if (std::find(done.begin(), done.end(), file) != done.end()) continue;
    done.push_back(file);
    const std::string where = "mtllib " + quoted(name) + " (line " + std::to_string(line) + ")";
    Result<std::string> text = read_file(file, limits.max_file_bytes);
    if (!text) return make_error(text.error().code, path + ": " + where + ": " + text.error().message);
    if (std::optional<std::string> problem = binary_problem(*text)) return malformed(path, where + ": " + *problem);
    const size_t first = out.list.size();
    std::string mtl_warnings;
    std::string mtl_errors;
    ViewBuf buf(*text);
    std::istream stream(&buf);
    tinyobj::LoadMtl(&out.by_name, &out.list, &stream, &mtl_warnings, &mtl_errors);
    if (!mtl_errors.empty()) return malformed(path, where + ": " + std::string(trim(mtl_errors)));
    const std::vector<MtlGiven> given = scan_mtl(*text);
    if (given.size() != out.list.size() - first) {
      return malformed(path, where + ": the MTL scan found " + std::to_string(given.size()) +
                                 " materials where tinyobjloader found " + std::to_string(out.list.size() - first));
    }
    for (size_t i = 0; i < given.size(); ++i) out.sources.push_back({file, directory_of(file), given[i]});
    LineReader lines(mtl_warnings);
    std::string_view w;
    while (lines.next(w)) {
      if (!trim(w).empty()) warnings.push_back(name + ": " + std::string(trim(w)));
    }
  }
  return {};
}

// Hands tinyobjloader the materials load_mtls read, at its first mtllib
// line: it then resolves usemtl names against all of them, and a missing
// MTL has already been an error naming the file.
class PreloadedMaterials final : public tinyobj::MaterialReader {
 public:
  explicit PreloadedMaterials(const Materials& materials) : materials_(materials) {}
  bool operator()(const std::string&, std::vector<tinyobj::material_t>* list, std::map<std::string, int>* by_name,
                  std::string*, std::string*) override {
    if (!given_) {
      *list = materials_.list;
      *by_name = materials_.by_name;
      given_ = true;
    }
    return true;
  }

 private:
  const Materials& materials_;
  bool given_ = false;
};

// Decodes each image once and makes one TextureData per (image, wrap).
class TextureCache {
 public:
  TextureCache(Model& model, const LoadLimits& limits) : model_(model), limits_(limits) {}

  // The image at `file`, decoded on first use; its index in model.images.
  Result<int32_t> image(const std::string& file, const std::string& name) {
    if (auto it = images_.find(file); it != images_.end()) return it->second;
    Result<Image> decoded = load_image(file);
    if (!decoded) return decoded.error();
    if (decoded->width > limits_.max_image_side || decoded->height > limits_.max_image_side) {
      return make_error(ErrorCode::kInvalidSize, "'" + file + "' is " + std::to_string(decoded->width) + "x" +
                                                     std::to_string(decoded->height) + ", over the " +
                                                     std::to_string(limits_.max_image_side) +
                                                     " LoadLimits::max_image_side allows");
    }
    model_.images.push_back({name, std::move(*decoded)});
    const int32_t index = int32_t(model_.images.size() - 1);
    images_.emplace(file, index);
    return index;
  }

  // Images made here: a base colour image (or -1, white) given the alpha of
  // a map_d mask, keyed by the two.
  using Combined = std::pair<int32_t, int32_t>;
  int32_t add_image(const Combined& key, ImageData data) {
    model_.images.push_back(std::move(data));
    const int32_t index = int32_t(model_.images.size() - 1);
    combined_.emplace(key, index);
    return index;
  }
  std::optional<int32_t> find_image(const Combined& key) const {
    auto it = combined_.find(key);
    return it == combined_.end() ? std::nullopt : std::optional<int32_t>(it->second);
  }

  int32_t texture(int32_t image, bool clamp) {
    const auto key = std::make_pair(image, clamp);
    if (auto it = textures_.find(key); it != textures_.end()) return it->second;
    TextureData data;
    data.image = image;  // trilinear, repeat: SamplerDesc's defaults
    if (clamp) data.sampler.address_u = data.sampler.address_v = AddressMode::kClampToEdge;
    data.sampler_given = false;
    model_.textures.push_back(data);
    const int32_t index = int32_t(model_.textures.size() - 1);
    textures_.emplace(key, index);
    return index;
  }

 private:
  Model& model_;
  const LoadLimits& limits_;
  std::map<std::string, int32_t> images_;
  std::map<Combined, int32_t> combined_;
  std::map<std::pair<int32_t, bool>, int32_t> textures_;
};

bool finite3(const float* v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

// Maps one MTL material onto Material, decoding its textures.
class MaterialMapper {
 public:
  MaterialMapper(const std::string& path, Model& model, TextureCache& cache, std::vector<std::string>& warnings)
      : path_(path), model_(model), cache_(cache), warnings_(warnings) {}

  Status map(const tinyobj::material_t& m, const MtlSource& source) {
    where_ = "material " + quoted(m.name) + " (" + source.file + ")";
    source_ = &source;
    Material out;
    out.name = m.name;
    struct Named {
      const char* name;
      const float* v;
      int n;
    };
    const Named numbers[] = {{"Kd", m.diffuse, 3},    {"Ks", m.specular, 3}, {"Ke", m.emission, 3},
                             {"Ns", &m.shininess, 1}, {"d", &m.dissolve, 1}, {"Pr", &m.roughness, 1},
                             {"Pm", &m.metallic, 1}};
    for (const Named& number : numbers) {
      for (int i = 0; i < number.n; ++i) {
        if (!std::isfinite(number.v[i])) return malformed(path_, where_ + ": " + number.name + " is not finite");
      }
    }
    // Kd absent: white, so that a map_Kd shows as it is (tinyobjloader
    // would give black, or 0.6 under a map_Kd).
    const float alpha = std::clamp(m.dissolve, 0.0f, 1.0f);
    out.base_color_factor =
        source.given.kd ? Vec4f{m.diffuse[0], m.diffuse[1], m.diffuse[2], alpha} : Vec4f{1, 1, 1, alpha};
    out.alpha_mode = alpha < 1.0f ? AlphaMode::kBlend : AlphaMode::kOpaque;
    out.specular_factor = {m.specular[0], m.specular[1], m.specular[2]};
    // No Ns: fully rough, glTF's default, rather than tinyobjloader's Ns 1.
    const float ns = std::max(m.shininess, 0.0f);
    // Ns as GGX roughness: the r whose alpha = r^2 is the Beckmann slope
    // of that exponent (Walter et al. 2007: alpha^2 = 2 / (Ns + 2)), so
    // the Phong shaders' phong_shininess(r) gives Ns back.
    out.roughness_factor = source.given.pr   ? std::clamp(m.roughness, 0.0f, 1.0f)
                           : source.given.ns ? std::sqrt(std::sqrt(2.0f / (ns + 2.0f)))
                                             : 1.0f;
    out.shininess = source.given.ns ? std::max(ns, 1.0f) : 0.0f;
    out.metallic_factor = source.given.pm ? std::clamp(m.metallic, 0.0f, 1.0f) : 0.0f;
    // Ke above 1 keeps its hue in the factor and its size in the strength.
    Vec3f ke{m.emission[0], m.emission[1], m.emission[2]};
    if (!source.given.ke && !m.emissive_texname.empty()) ke = {1, 1, 1};
    const float ke_max = std::max({ke.x, ke.y, ke.z});
    if (ke_max > 1.0f) {
      out.emissive_factor = {ke.x / ke_max, ke.y / ke_max, ke.z / ke_max};
      out.emissive_strength = ke_max;
    } else {
      out.emissive_factor = ke;
    }

    Result<TextureUse> base = texture("map_Kd", m.diffuse_texname, m.diffuse_texopt);
    if (!base) return base.error();
    out.base_color = *base;
    if (!m.alpha_texname.empty()) {
      if (Status s = apply_alpha_map(m, out); !s) return s;
    }
    struct Map {
      const char* keyword;
      const std::string& name;
      const tinyobj::texture_option_t& options;
      TextureUse& use;
    };
    const Map maps[] = {{"map_Ks", m.specular_texname, m.specular_texopt, out.specular},
                        {"map_bump", m.bump_texname, m.bump_texopt, out.bump},
                        {"norm", m.normal_texname, m.normal_texopt, out.normal},
                        {"map_Ke", m.emissive_texname, m.emissive_texopt, out.emissive},
                        {"map_Ka", m.ambient_texname, m.ambient_texopt, out.light_map}};
    for (const Map& map : maps) {
      Result<TextureUse> use = texture(map.keyword, map.name, map.options);
      if (!use) return use.error();
      map.use = *use;
    }
    out.bump.scale = m.bump_texopt.bump_multiplier;
    if (!std::isfinite(out.bump.scale)) return malformed(path_, where_ + ": bump -bm is not finite");
    if (!out.normal.valid()) {
      if (auto kn = m.unknown_parameter.find("map_Kn"); kn != m.unknown_parameter.end()) {
        std::string name;
        tinyobj::texture_option_t options{};
        options.scale[0] = options.scale[1] = options.scale[2] = 1.0f;
        if (tinyobj::ParseTextureNameAndOption(&name, &options, kn->second.c_str())) {
          Result<TextureUse> use = texture("map_Kn", name, options);
          if (!use) return use.error();
          out.normal = *use;
        }
      }
    }
    std::string ignored;
    const std::pair<const char*, const std::string*> unused[] = {
        {"map_Ns", &m.specular_highlight_texname}, {"disp", &m.displacement_texname},
        {"refl", &m.reflection_texname}, {"map_Pr", &m.roughness_texname},          {"map_Pm", &m.metallic_texname},
        {"map_Ps", &m.sheen_texname}};
    for (const auto& [keyword, name] : unused) {
      if (!name->empty()) ignored += (ignored.empty() ? "" : ", ") + std::string(keyword);
    }
    if (!ignored.empty()) warnings_.push_back(path_ + ": " + where_ + ": " + ignored + " ignored");
    model_.materials.push_back(std::move(out));
    return {};
  }

 private:
  // Where a texture named in the MTL lives: beside the MTL, with Windows
  // separators turned round; a path that is not there (often an absolute
  // one from the exporter's machine) is tried by its file name alone.
  std::string locate(const std::string& name) {
    const std::string normal = forward_slashes(name);
    const std::string file = join_path(source_->dir, normal);
    if (is_regular_file(file)) return file;
    const size_t slash = normal.find_last_of('/');
    if (slash != std::string::npos) {
      const std::string beside = join_path(source_->dir, normal.substr(slash + 1));
      if (is_regular_file(beside)) {
        warnings_.push_back(path_ + ": " + where_ + ": " + quoted(name) + " not found as written; using " + beside);
        return beside;
      }
    }
    return file;
  }

  // A texture of `image` with the MTL's options: -clamp as the wrap mode,
  // -o and -s as the transform. OBJ's transform is uv' = o + s * uv with v
  // up; with t = 1 - v (v down, as stored), 1 - v' = (1 - o.v - s.v) + s.v * t.
  Result<TextureUse> use_of(int32_t image, const char* keyword, const tinyobj::texture_option_t& options) {
    const float* s = options.scale;
    const float* o = options.origin_offset;
    if (!finite3(s) || !finite3(o)) return malformed(path_, where_ + ": " + keyword + " -s or -o is not finite");
    TextureUse use;
    use.texture = cache_.texture(image, options.clamp);
    if (s[0] != 1.0f || s[1] != 1.0f || o[0] != 0.0f || o[1] != 0.0f) {
      use.has_transform = true;
      use.uv_scale = {s[0], s[1]};
      use.offset = {o[0], 1.0f - o[1] - s[1]};
    }
    return use;
  }

  // The image a map names, decoded once; an error names the OBJ, the
  // material, the map and the file.
  Result<int32_t> image_of(const char* keyword, const std::string& name) {
    Result<int32_t> image = cache_.image(locate(name), forward_slashes(name));
    if (!image) {
      const Error& e = image.error();
      return make_error(e.code, path_ + ": " + where_ + ": " + keyword + " " + quoted(name) + ": " + e.message);
    }
    return image;
  }

  Result<TextureUse> texture(const char* keyword, const std::string& name, const tinyobj::texture_option_t& options) {
    if (name.empty()) return TextureUse{};
    Result<int32_t> image = image_of(keyword, name);
    if (!image) return image.error();
    return use_of(*image, keyword, options);
  }

  // map_d: the material's alpha comes from a mask. When the mask is the
  // base colour image itself its alpha is already there; otherwise the
  // base colour image (or white) is copied with the mask in its alpha (the
  // mask's alpha when it has one, else its red channel), the mask sampled
  // nearest when the sizes differ. Masks are for cut-outs (leaves, chains),
  // so the material is alpha-tested at 0.5 unless d already blends it.
  Status apply_alpha_map(const tinyobj::material_t& m, Material& out) {
    if (out.alpha_mode == AlphaMode::kOpaque) out.alpha_mode = AlphaMode::kMask;
    const int32_t base = out.base_color.valid() ? model_.textures[size_t(out.base_color.texture)].image : -1;
    Result<int32_t> mask = image_of("map_d", m.alpha_texname);
    if (!mask) return mask.error();
    if (*mask == base) return {};
    const TextureCache::Combined key{base, *mask};
    std::optional<int32_t> combined = cache_.find_image(key);
    if (!combined) {
      const Image& alpha = model_.images[size_t(*mask)].image;
      const bool rgba = alpha.channels == 4 && (base < 0 || model_.images[size_t(base)].image.channels == 4);
      if (!rgba || alpha.width == 0 || alpha.height == 0) {
        warnings_.push_back(path_ + ": " + where_ + ": map_d " + quoted(m.alpha_texname) + " ignored (not RGBA)");
        return {};
      }
      ImageData data;
      if (base >= 0) {
        data.image = model_.images[size_t(base)].image;
        data.name = model_.images[size_t(base)].name + " with alpha from " + model_.images[size_t(*mask)].name;
      } else {
        data.image.width = alpha.width;
        data.image.height = alpha.height;
        data.image.pixels.assign(size_t(alpha.width) * alpha.height * 4, 255);
        data.name = model_.images[size_t(*mask)].name + " as alpha";
      }
      bool mask_has_alpha = false;
      for (size_t i = 3; i < alpha.pixels.size(); i += 4) mask_has_alpha |= alpha.pixels[i] != 255;
      Image& image = data.image;
      for (uint32_t y = 0; y < image.height; ++y) {
        const uint32_t my = uint32_t(uint64_t(y) * alpha.height / image.height);
        for (uint32_t x = 0; x < image.width; ++x) {
          const uint32_t mx = uint32_t(uint64_t(x) * alpha.width / image.width);
          const uint8_t* texel = alpha.row(my) + size_t(mx) * 4;
          image.row(y)[size_t(x) * 4 + 3] = mask_has_alpha ? texel[3] : texel[0];
        }
      }
      combined = cache_.add_image(key, std::move(data));
    }
    if (out.base_color.valid()) {
      const bool clamp = model_.textures[size_t(out.base_color.texture)].sampler.address_u == AddressMode::kClampToEdge;
      out.base_color.texture = cache_.texture(*combined, clamp);
      return {};
    }
    Result<TextureUse> use = use_of(*combined, "map_d", m.alpha_texopt);
    if (!use) return use.error();
    out.base_color = *use;
    return {};
  }

  const std::string& path_;
  Model& model_;
  TextureCache& cache_;
  std::vector<std::string>& warnings_;
  std::string where_;
  const MtlSource* source_ = nullptr;
};

// ---- Primitives

struct CornerKey {
  int32_t v, t, n;
  bool operator==(const CornerKey&) const = default;
};
struct CornerKeyHash {
  size_t operator()(const CornerKey& k) const {
    uint64_t h = uint64_t(uint32_t(k.v)) * 0x9E3779B97F4A7C15ull;
    h ^= (uint64_t(uint32_t(k.t)) + 0x632BE59BD9B4E019ull + (h << 6) + (h >> 2));
    h ^= (uint64_t(uint32_t(k.n)) + 0x85EBCA77C2B2AE63ull + (h << 6) + (h >> 2));
    return size_t(h);
  }
};

// One primitive's de-duplicated vertices: each distinct (v, vt, vn) corner
// becomes one vertex, and the indices refer to those.
class PrimitiveBuilder {
 public:
  PrimitiveBuilder(Topology topology, int32_t material) {
    primitive_.topology = topology;
    primitive_.material = material;
  }
  int32_t material() const { return primitive_.material; }

  // The caller puts the primitive's name before the message of an error.
  Status add(const CornerKey& key, const ObjScan& scan, const LoadLimits& limits) {
    if (key.v < 0 || size_t(key.v) >= scan.positions.size() || key.t < -1 ||
        (key.t >= 0 && size_t(key.t) >= scan.texcoords.size()) || key.n < -1 ||
        (key.n >= 0 && size_t(key.n) >= scan.normals.size())) {
      return make_error(ErrorCode::kMalformed, "a corner names vertex " + std::to_string(key.v) +
                                                   ", texture coordinate " + std::to_string(key.t) + ", normal " +
                                                   std::to_string(key.n) + " (0-based), past what the file defines");
    }
    if (primitive_.indices.size() >= limits.max_indices) {
      return make_error(ErrorCode::kInvalidSize,
                        "more than " + std::to_string(limits.max_indices) + " indices (LoadLimits::max_indices)");
    }
    if (primitive_.positions.size() >= limits.max_vertices && !seen_.contains(key)) {
      return make_error(ErrorCode::kInvalidSize, "more than " + std::to_string(limits.max_vertices) +
                                                     " distinct vertices (LoadLimits::max_vertices)");
    }
    auto [it, inserted] = seen_.try_emplace(key, uint32_t(primitive_.positions.size()));
    if (inserted) {
      primitive_.positions.push_back(scan.positions[size_t(key.v)]);
      if (!scan.colors.empty()) primitive_.colors.push_back(scan.colors[size_t(key.v)]);
      uvs_.push_back(key.t >= 0 ? scan.texcoords[size_t(key.t)] : Vec2f{0, 0});
      primitive_.normals.push_back(key.n >= 0 ? scan.normals[size_t(key.n)] : Vec3f{0, 0, 0});
      any_uv_ |= key.t >= 0;
      missing_uv_ |= key.t < 0;
      any_normal_ |= key.n >= 0;
      missing_normal_ |= key.n < 0;
    }
    primitive_.indices.push_back(it->second);
    return {};
  }

  Primitive finish(const std::string& where, std::vector<std::string>& warnings) {
    if (missing_normal_) {
      if (any_normal_) warnings.push_back(where + ": normals on only some corners; dropped, to be derived flat");
      primitive_.normals.clear();
    }
    if (any_uv_) {
      if (missing_uv_) warnings.push_back(where + ": texture coordinates on only some corners; the others get (0, 0)");
      primitive_.texcoords.push_back(std::move(uvs_));
    }
    primitive_.vertex_count = uint32_t(primitive_.positions.size());
    if (!primitive_.positions.empty()) {
      Vec3f lo = primitive_.positions[0], hi = lo;
      for (const Vec3f& p : primitive_.positions) {
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
      }
      primitive_.bounds_min = lo;
      primitive_.bounds_max = hi;
    }
    return std::move(primitive_);
  }

 private:
  Primitive primitive_;
  std::unordered_map<CornerKey, uint32_t, CornerKeyHash> seen_;
  std::vector<Vec2f> uvs_;
  bool any_uv_ = false, missing_uv_ = false, any_normal_ = false, missing_normal_ = false;
};

// A shape's primitives, one per material, in the order first used.
class PrimitiveBuilders {
 public:
  explicit PrimitiveBuilders(Topology topology) : topology_(topology) {}
  PrimitiveBuilder& operator[](int32_t material) {
    auto [it, inserted] = index_.try_emplace(material, builders_.size());
    if (inserted) builders_.emplace_back(topology_, material);
    return builders_[it->second];
  }
  std::vector<PrimitiveBuilder>& all() { return builders_; }

 private:
  Topology topology_;
  std::vector<PrimitiveBuilder> builders_;
  std::unordered_map<int32_t, size_t> index_;
};

std::string primitive_name(const std::string& path, const std::string& shape, const Model& model, int32_t material) {
  return path + ": shape " + quoted(shape) + ", material " +
         (material < 0 ? std::string("none") : quoted(model.materials[size_t(material)].name));
}

Error named(const Status& s, const std::string& path, const std::string& shape, const Model& model, int32_t material) {
  return make_error(s.error().code, primitive_name(path, shape, model, material) + ": " + s.error().message);
}

void add_node(Model& model, std::string name, Mesh mesh) {
  mesh.name = name;
  model.meshes.push_back(std::move(mesh));
  Node node;
  node.name = std::move(name);
  node.mesh = int32_t(model.meshes.size() - 1);
  model.nodes.push_back(std::move(node));
}

void finish_primitives(Model& model, PrimitiveBuilders& builders, const std::string& path, const std::string& shape,
                       Mesh& mesh) {
  for (PrimitiveBuilder& b : builders.all()) {
    Primitive p = b.finish(primitive_name(path, shape, model, b.material()), model.warnings);
    if (p.indices.empty()) continue;
    if (p.topology == Topology::kTriangleList && p.material >= 0 && !p.normals.empty() && !p.texcoords.empty()) {
      const Material& m = model.materials[size_t(p.material)];
      if (m.normal.valid() || m.bump.valid()) generate_tangents(p, 0);
    }
    mesh.primitives.push_back(std::move(p));
  }
}

Status add_face_nodes(Model& model, const std::vector<tinyobj::shape_t>& shapes, const ObjScan& scan,
                      const std::string& path, const LoadLimits& limits) {
  for (const tinyobj::shape_t& shape : shapes) {
    const std::string name(trim(shape.name));
    const tinyobj::mesh_t& m = shape.mesh;
    if (m.material_ids.size() != m.num_face_vertices.size()) {
      return malformed(path, "shape " + quoted(name) + ": tinyobjloader gave " + std::to_string(m.material_ids.size()) +
                                 " material ids for " + std::to_string(m.num_face_vertices.size()) + " faces");
    }
    PrimitiveBuilders builders(Topology::kTriangleList);
    size_t cursor = 0;
    for (size_t f = 0; f < m.num_face_vertices.size(); ++f) {
      const size_t n = m.num_face_vertices[f];
      if (n != 3 || cursor + n > m.indices.size()) {
        return malformed(path, "shape " + quoted(name) + ": tinyobjloader gave face " + std::to_string(f) + " with " +
                                   std::to_string(n) + " corners, of " +
                                   std::to_string(m.indices.size() - std::min(cursor, m.indices.size())) + " left");
      }
      int32_t material = m.material_ids[f];
      if (material < 0 || size_t(material) >= model.materials.size()) material = -1;
      PrimitiveBuilder& b = builders[material];
      for (size_t k = 0; k < n; ++k) {
        const tinyobj::index_t& i = m.indices[cursor + k];
        const CornerKey key{i.vertex_index, i.texcoord_index, i.normal_index};
        if (Status s = b.add(key, scan, limits); !s) return named(s, path, name, model, material);
      }
      cursor += n;
    }
    Mesh mesh;
    finish_primitives(model, builders, path, name, mesh);
    if (!mesh.primitives.empty()) add_node(model, name, std::move(mesh));
  }
  return {};
}

// The `l` elements, one line-list node per group that has any, each
// polyline as its segments.
Status add_line_nodes(Model& model, const ObjScan& scan, const Materials& materials, const std::string& path,
                      const LoadLimits& limits) {
  std::map<uint32_t, std::vector<const ObjLine*>> by_group;
  for (const ObjLine& line : scan.lines) by_group[line.group].push_back(&line);
  for (const auto& [group, lines] : by_group) {
    const std::string& name = scan.group_names[group];
    PrimitiveBuilders builders(Topology::kLineList);
    for (const ObjLine* line : lines) {
      int32_t material = -1;
      if (auto it = materials.by_name.find(line->material); it != materials.by_name.end()) material = it->second;
      PrimitiveBuilder& b = builders[material];
      for (size_t k = 0; k + 1 < line->corners.size(); ++k) {
        for (const ObjCorner& c : {line->corners[k], line->corners[k + 1]}) {
          if (Status s = b.add({c.v, c.t, c.n}, scan, limits); !s) return named(s, path, name, model, material);
        }
      }
    }
    Mesh mesh;
    finish_primitives(model, builders, path, name, mesh);
    if (!mesh.primitives.empty()) add_node(model, name, std::move(mesh));
  }
  return {};
}

void add_warnings(Model& model, const std::string& path, std::string_view text) {
  LineReader lines(text);
  std::string_view w;
  while (lines.next(w)) {
    w = trim(w);
    if (!w.empty() && w != ".") model.warnings.push_back(path + ": " + std::string(w));
  }
}

}  // namespace

Result<Model> load_obj_from_memory(std::string_view obj, const std::string& path, const LoadLimits& limits) {
  if (obj.size() > limits.max_file_bytes) {
    return make_error(ErrorCode::kInvalidSize, path + ": " + std::to_string(obj.size()) + " bytes, over the " +
                                                   std::to_string(limits.max_file_bytes) +
                                                   " LoadLimits::max_file_bytes allows");
  }
  if (std::optional<std::string> problem = binary_problem(obj)) return malformed(path, *problem);
  ObjScanner scanner(obj, path);
  Result<ObjScan> scanned = scanner.run();
  if (!scanned) return scanned.error();
  ObjScan& scan = *scanned;
  if (scan.faces == 0 && scan.lines.empty()) {
    return malformed(path, obj.empty() ? std::string("no faces: the file is empty")
                                       : "no faces (and no lines) to draw: " + std::to_string(scan.positions.size()) +
                                             " vertices, no `f` element with three corners");
  }

  Model model;
  model.path = path;
  model.format = "OBJ";
  for (const std::string& w : scanner.warnings()) model.warnings.push_back(path + ": " + w);
  if (scan.points > 0) {
    model.warnings.push_back(path + ": " + std::to_string(scan.points) + " point elements (`p`) ignored");
  }

  Materials materials;
  std::vector<std::string> mtl_warnings;
  if (Status s = load_mtls(path, scan, limits, materials, mtl_warnings); !s) return s.error();
  for (const std::string& w : mtl_warnings) model.warnings.push_back(path + ": " + w);

  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> tiny_materials;
  std::string warn, err;
  {
    ViewBuf buf(scan.filtered);
    std::istream stream(&buf);
    PreloadedMaterials reader(materials);
    const bool ok = tinyobj::LoadObj(&attrib, &shapes, &tiny_materials, &warn, &err, &stream, &reader,
                                     /*triangulate=*/true, /*default_vcols_fallback=*/false);
    if (!ok || !err.empty()) {
      return malformed(path, err.empty() ? std::string("tinyobjloader failed") : std::string(trim(err)));
    }
  }
  // The scan checked every index, so tinyobjloader has nothing to skip; if
  // it did, the file and this loader disagree and the model would be wrong.
  if (warn.find("invalid vertex index") != std::string::npos || warn.find("out of bounds") != std::string::npos) {
    return malformed(path, std::string(trim(warn)));
  }
  if (attrib.vertices.size() != 3 * scan.positions.size() || attrib.normals.size() != 3 * scan.normals.size() ||
      attrib.texcoords.size() != 2 * scan.texcoords.size()) {
    return malformed(path, "tinyobjloader read " + std::to_string(attrib.vertices.size() / 3) + " vertices, " +
                               std::to_string(attrib.normals.size() / 3) + " normals and " +
                               std::to_string(attrib.texcoords.size() / 2) + " texture coordinates, the scan " +
                               std::to_string(scan.positions.size()) + ", " + std::to_string(scan.normals.size()) +
                               " and " + std::to_string(scan.texcoords.size()));
  }
  add_warnings(model, path, warn);

  TextureCache cache(model, limits);
  MaterialMapper mapper(path, model, cache, model.warnings);
  for (size_t i = 0; i < materials.list.size(); ++i) {
    if (Status s = mapper.map(materials.list[i], materials.sources[i]); !s) return s.error();
  }

  if (Status s = add_face_nodes(model, shapes, scan, path, limits); !s) return s.error();
  if (Status s = add_line_nodes(model, scan, materials, path, limits); !s) return s.error();
  if (model.nodes.empty()) {
    return malformed(
        path, "no faces: tinyobjloader made no triangles of the file's " + std::to_string(scan.faces) + " faces");
  }
  SceneRoots scene;
  for (uint32_t i = 0; i < model.nodes.size(); ++i) scene.nodes.push_back(i);
  model.scenes.push_back(std::move(scene));
  model.default_scene = 0;
  return model;
}

Result<Model> load_obj(const std::string& path, const LoadLimits& limits) {
  Result<std::string> text = read_file(path, limits.max_file_bytes);
  if (!text) return text.error();
  return load_obj_from_memory(*text, path, limits);
}

}  // namespace tessera::scene
