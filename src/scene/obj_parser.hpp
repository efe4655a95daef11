// What the OBJ loader's files share (private to src/scene): the text of an
// OBJ file as read by obj_parser.cpp (vertices, faces, lines, groups,
// material names, each checked with its line number), the polygon
// triangulation, and an MTL file's materials as read by mtl_parser.cpp.
// obj_loader.cpp turns them into a scene::Model.
#pragma once

#include <cstdint>
#include <iterator>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tessera/math.hpp"
#include "tessera/result.hpp"

namespace tessera::scene::obj {

// Text helpers shared by the two parsers.
bool is_space(char c);
std::string_view trim(std::string_view s);
std::string quoted(std::string_view s);
std::vector<std::string_view> split_words(std::string_view s);
// A line's keyword: the first word, when a space or tab follows it.
bool starts_with_keyword(std::string_view line, std::string_view keyword);
// A whole word as a float, correctly rounded (std::from_chars); the
// problem, naming the word, when it is not a finite number.
std::optional<std::string> parse_float(std::string_view word, float& out);
// OBJ and MTL are text: a NUL byte means a binary file.
std::optional<std::string> binary_problem(std::string_view text);

// Splits text into lines: \n, \r and \r\n each end one.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  bool next(std::string_view& line);
  uint64_t number() const { return number_; }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  uint64_t number_ = 0;
};

struct ObjCorner {
  int32_t v = -1, t = -1, n = -1;  // 0-based; -1: not given (v is always given)
};

// A `usemtl` line: the name and whether an `mtllib` came before it (only
// then does the name refer to the MTL files' materials).
struct ObjUseMtl {
  std::string name;
  uint64_t line = 0;
  bool after_mtllib = false;
};

// A face or a line element: its corners, the group it is in (an index
// into ObjScan::group_names; every `g` and `o` line starts a new one) and
// the usemtl in force (an index into ObjScan::usemtls, -1 for none).
struct ObjElement {
  std::vector<ObjCorner> corners;
  uint32_t group = 0;
  int32_t usemtl = -1;
};

struct ObjScan {
  std::vector<Vec3f> positions;
  std::vector<Vec4f> colors;  // one per position when every `v` line has r g b, else empty
  std::vector<Vec3f> normals;
  std::vector<Vec2f> texcoords;                           // v already flipped
  std::vector<std::pair<std::string, uint64_t>> mtllibs;  // file name, line
  std::vector<std::string> group_names;
  std::vector<ObjUseMtl> usemtls;
  std::vector<ObjElement> faces;      // each with three corners or more
  std::vector<ObjElement> lines;      // each with two corners or more
  uint64_t points = 0;                // `p` elements, ignored
  std::vector<std::string> warnings;  // "line N: ...", in file order
};

// Reads an OBJ file's text; an error names `path`, the line and the problem.
Result<ObjScan> scan_obj(std::string_view text, const std::string& path);

// A polygon of n corners as n - 2 triangles or fewer (corners of `face`,
// three per triangle, appended to `out`): a quad split along its shorter
// diagonal, larger polygons by ear clipping in the plane they are most
// spread in. Positions are the file's.
void triangulate(const std::vector<ObjCorner>& face, const std::vector<Vec3f>& positions, std::vector<ObjCorner>& out);

// A texture statement of an MTL material: the file as written and the
// options this loader uses (-clamp, -s, -o, -bm); the others are skipped.
struct MtlTexture {
  std::string name;  // empty: none
  bool clamp = false;
  float scale[3] = {1, 1, 1};
  float offset[3] = {0, 0, 0};
  float bump_multiplier = 1.0f;
};

// Maps an MTL names that the Material has no place for, in the order
// the ignored-maps warning lists them.
inline constexpr const char* kIgnoredMaps[] = {"map_Ns", "disp", "refl", "map_Pr", "map_Pm", "map_Ps"};

// One `newmtl` block, with MTL's defaults where a statement is absent,
// and which statements were given.
struct MtlMaterial {
  std::string name;
  float diffuse[3] = {0, 0, 0}, specular[3] = {0, 0, 0}, emission[3] = {0, 0, 0};
  float shininess = 1.0f, dissolve = 1.0f, roughness = 0.0f, metallic = 0.0f;
  bool kd = false, ke = false, ns = false, pr = false, pm = false;
  MtlTexture diffuse_map, alpha_map, specular_map, bump_map, normal_map, emissive_map, ambient_map;
  MtlTexture kn_map;  // map_Kn, used when `norm` gives no normal map
  bool ignored[std::size(kIgnoredMaps)] = {};
};

// Appends the materials of an MTL file's text to `out`, in file order (a
// file without `newmtl` is one material named ""); warnings as "line N:
// ...". The problem, with its line, when a number cannot be read.
std::optional<std::string> parse_mtl(std::string_view text, std::vector<MtlMaterial>& out,
                                     std::vector<std::string>& warnings);

}  // namespace tessera::scene::obj
