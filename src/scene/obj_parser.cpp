// The OBJ parser: an OBJ file's text into an ObjScan (obj_parser.hpp), read
// in one pass, line by line: vertices with optional colours, texture
// coordinates (v flipped, see obj_loader.cpp), normals (normalised), faces
// and line elements with every index checked against what is defined
// before it, groups, mtllib and usemtl. Any number or index it cannot use
// is an error naming the file, the line and the word. Also the polygons'
// triangulation. Called by load_obj_from_memory (obj_loader.cpp).
#include "scene/obj_parser.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace tessera::scene::obj {

bool is_space(char c) { return c == ' ' || c == '\t'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

// Appended piece by piece: GCC 12 warns of an overlapping memcpy (a false
// -Wrestrict) in "'" + std::string(s) + "'" once the function is not
// file-local.
std::string quoted(std::string_view s) {
  std::string out = "'";
  out += s;
  out += '\'';
  return out;
}

bool LineReader::next(std::string_view& line) {
  if (pos_ >= text_.size()) return false;
  size_t end = pos_;
  while (end < text_.size() && text_[end] != '\n' && text_[end] != '\r') ++end;
  line = text_.substr(pos_, end - pos_);
  if (end < text_.size()) end += (text_[end] == '\r' && end + 1 < text_.size() && text_[end + 1] == '\n') ? 2 : 1;
  pos_ = end;
  ++number_;
  return true;
}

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

bool starts_with_keyword(std::string_view line, std::string_view keyword) {
  return line.size() > keyword.size() && line.substr(0, keyword.size()) == keyword && is_space(line[keyword.size()]);
}

// std::from_chars, correctly rounded to double and then to float: a
// parser built on libm's pow (tinyobjloader's) would tie vertex positions
// to a libm version, and such parsers read "nan" or "1.#QNAN" as 0.
std::optional<std::string> parse_float(std::string_view word, float& out) {
  std::string_view digits = word;
  if (!digits.empty() && digits[0] == '+') digits.remove_prefix(1);  // "+1", which exporters write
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

std::optional<std::string> binary_problem(std::string_view text) {
  const size_t nul = text.find('\0');
  if (nul == std::string_view::npos) return std::nullopt;
  return "byte " + std::to_string(nul) + " is NUL: not a text file";
}

namespace {

// The most corners a face may have: ear clipping is quadratic to cubic
// in the corner count, and no modeller writes more (tinyobjloader, which
// this loader once used, kept them in a byte).
constexpr size_t kMaxFaceCorners = 255;

Error malformed(const std::string& path, const std::string& problem) {
  return make_error(ErrorCode::kMalformed, path + ": " + problem);
}

// mtllib names may use Windows separators, read as "/". A backslash before a space keeps the space in the name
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
      // "v 1 2 3 # corner" is common: the comment is no colour or index.
      if (const size_t hash = line.find('#'); element && hash != std::string_view::npos) line = line.substr(0, hash);
      if (starts_with_keyword(line, "v")) {
        problem = vertex(line.substr(2));
      } else if (starts_with_keyword(line, "vn")) {
        problem = normal(line.substr(3));
      } else if (starts_with_keyword(line, "vt")) {
        problem = texcoord(line.substr(3));
      } else if (starts_with_keyword(line, "f")) {
        problem = add_element(line.substr(2), "face", 3, kMaxFaceCorners, scan_.faces);
      } else if (starts_with_keyword(line, "l")) {
        problem = add_element(line.substr(2), "line", 2, SIZE_MAX, scan_.lines);
      } else if (starts_with_keyword(line, "p")) {
        ++scan_.points;
      } else if (starts_with_keyword(line, "mtllib")) {
        const std::vector<std::string> names = mtllib_names(line.substr(7));
        if (names.empty()) warn("mtllib names no file");
        for (const std::string& name : names) scan_.mtllibs.emplace_back(name, line_);
      } else if (starts_with_keyword(line, "usemtl")) {
        const std::vector<std::string_view> words = split_words(line.substr(7));
        scan_.usemtls.push_back({words.empty() ? std::string() : std::string(words[0]), line_, !scan_.mtllibs.empty()});
        usemtl_ = int32_t(scan_.usemtls.size() - 1);
      } else if (starts_with_keyword(line, "g")) {
        std::string name;
        for (std::string_view word : split_words(line.substr(2))) name += (name.empty() ? "" : " ") + std::string(word);
        if (name.empty()) warn("g names no group; its faces are in a group named ''");
        start_group(std::move(name));
      } else if (starts_with_keyword(line, "o")) {
        start_group(std::string(trim(line.substr(2))));
      }
      if (problem) return malformed(path_, "line " + std::to_string(line_) + ": " + *problem);
    }
    if (!all_colors_) scan_.colors.clear();
    return std::move(scan_);
  }

  void warn(const std::string& what) { scan_.warnings.push_back("line " + std::to_string(line_) + ": " + what); }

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
  // also all a polygon's triangulation can see.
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

  // A face (`f`, three corners or more) or a line element (`l`, two or
  // more) into `list`, with the group and usemtl in force; fewer corners
  // are skipped with a warning.
  std::optional<std::string> add_element(std::string_view rest, const char* what, size_t min_corners,
                                         size_t max_corners, std::vector<ObjElement>& list) {
    ObjElement e;
    if (std::optional<std::string> problem = corners(rest, e.corners, max_corners)) {
      return std::string(what) + ": " + *problem;
    }
    if (e.corners.size() < min_corners) {
      warn("a " + std::string(what) + " with fewer than " + (min_corners == 3 ? "three" : "two") + " corners, skipped");
      return std::nullopt;
    }
    e.group = group_;
    e.usemtl = usemtl_;
    list.push_back(std::move(e));
    return std::nullopt;
  }

  std::string_view text_;
  const std::string& path_;
  ObjScan scan_;
  uint64_t line_ = 0;
  bool all_colors_ = true;
  uint32_t group_ = 0;
  int32_t usemtl_ = -1;
};

}  // namespace

Result<ObjScan> scan_obj(std::string_view text, const std::string& path) { return ObjScanner(text, path).run(); }

// ---- Polygons

namespace {

float component(const Vec3f& p, size_t axis) { return axis == 0 ? p.x : axis == 1 ? p.y : p.z; }

// Whether (x, y) is inside the triangle (xs, ys), by the crossing rule
// (W. R. Franklin's pnpoly).
bool inside(const float (&xs)[3], const float (&ys)[3], float x, float y) {
  bool in = false;
  for (size_t i = 0, j = 2; i < 3; j = i++) {
    if ((ys[i] > y) != (ys[j] > y) && x < (xs[j] - xs[i]) * (y - ys[i]) / (ys[j] - ys[i]) + xs[i]) in = !in;
  }
  return in;
}

// Ear clipping, as tinyobjloader 2.0 does it (the triangles, their order
// and their corner order are the ones models loaded through it had): the
// polygon is projected on the two axes its first corner that turns spans
// most, then the first corner whose triangle with its neighbours turns the
// polygon's way and holds no other corner is cut off, until three remain
// or a full round finds none (a degenerate polygon keeps what was cut).
void clip_ears(const std::vector<ObjCorner>& face, const std::vector<Vec3f>& positions, std::vector<ObjCorner>& out) {
  auto at = [&](const ObjCorner& c) -> const Vec3f& { return positions[size_t(c.v)]; };
  const size_t n = face.size();
  size_t axes[2] = {1, 2};
  for (size_t k = 0; k < n; ++k) {
    const Vec3f& a = at(face[k % n]);
    const Vec3f& b = at(face[(k + 1) % n]);
    const Vec3f& c = at(face[(k + 2) % n]);
    const float e0x = b.x - a.x, e0y = b.y - a.y, e0z = b.z - a.z;
    const float e1x = c.x - b.x, e1y = c.y - b.y, e1z = c.z - b.z;
    const float cx = std::fabs(e0y * e1z - e0z * e1y);
    const float cy = std::fabs(e0z * e1x - e0x * e1z);
    const float cz = std::fabs(e0x * e1y - e0y * e1x);
    const float epsilon = std::numeric_limits<float>::epsilon();
    if (cx > epsilon || cy > epsilon || cz > epsilon) {
      if (!(cx > cy && cx > cz)) {
        axes[0] = 0;
        if (cz > cx && cz > cy) axes[1] = 1;
      }
      break;
    }
  }

  std::vector<ObjCorner> remaining = face;
  size_t guess = 0;
  size_t tries = n;  // rounds without cutting an ear, before giving up
  size_t previous = remaining.size();
  while (remaining.size() > 3 && tries > 0) {
    const size_t count = remaining.size();
    if (guess >= count) guess -= count;
    if (previous != count) {
      previous = count;
      tries = count;
    } else {
      --tries;
    }
    ObjCorner corner[3];
    float xs[3], ys[3];
    for (size_t k = 0; k < 3; ++k) {
      corner[k] = remaining[(guess + k) % count];
      xs[k] = component(at(corner[k]), axes[0]);
      ys[k] = component(at(corner[k]), axes[1]);
    }
    const float e0x = xs[1] - xs[0], e0y = ys[1] - ys[0];
    const float e1x = xs[2] - xs[1], e1y = ys[2] - ys[1];
    const float cross = e0x * e1y - e0y * e1x;
    const float area = (xs[0] * ys[1] - ys[0] * xs[1]) * 0.5f;
    if (cross * area < 0.0f) {  // a reflex corner
      ++guess;
      continue;
    }
    bool holds_another = false;
    for (size_t other = 3; other < count && !holds_another; ++other) {
      const Vec3f& p = at(remaining[(guess + other) % count]);
      holds_another = inside(xs, ys, component(p, axes[0]), component(p, axes[1]));
    }
    if (holds_another) {
      ++guess;
      continue;
    }
    out.insert(out.end(), std::begin(corner), std::end(corner));
    remaining.erase(remaining.begin() + ptrdiff_t((guess + 1) % count));
  }
  if (remaining.size() == 3) out.insert(out.end(), remaining.begin(), remaining.end());
}

}  // namespace

void triangulate(const std::vector<ObjCorner>& face, const std::vector<Vec3f>& positions, std::vector<ObjCorner>& out) {
  if (face.size() == 3) {
    out.insert(out.end(), face.begin(), face.end());
    return;
  }
  if (face.size() > 4) {
    clip_ears(face, positions, out);
    return;
  }
  // The shorter diagonal, 0-2 or 1-3, is the shared edge.
  const Vec3f& p0 = positions[size_t(face[0].v)];
  const Vec3f& p1 = positions[size_t(face[1].v)];
  const Vec3f& p2 = positions[size_t(face[2].v)];
  const Vec3f& p3 = positions[size_t(face[3].v)];
  const float e02x = p2.x - p0.x, e02y = p2.y - p0.y, e02z = p2.z - p0.z;
  const float e13x = p3.x - p1.x, e13y = p3.y - p1.y, e13z = p3.z - p1.z;
  const float sqr02 = e02x * e02x + e02y * e02y + e02z * e02z;
  const float sqr13 = e13x * e13x + e13y * e13y + e13z * e13z;
  const size_t order[2][6] = {{0, 1, 2, 0, 2, 3}, {0, 1, 3, 1, 2, 3}};
  for (size_t k : order[sqr02 < sqr13 ? 0 : 1]) out.push_back(face[k]);
}

}  // namespace tessera::scene::obj
