// Wavefront OBJ with its MTL libraries into a scene::Model (scene.hpp), for
// load_scene and `tessera render FILE.obj`. The text is read by this
// loader's own parsers (obj_parser.cpp, mtl_parser.cpp); this file resolves
// the MTL files and textures, de-duplicates vertices per (v, vt, vn) triple
// into indexed primitives, maps MTL onto the glTF-style Material and
// decodes the texture images.
//
// Why not tinyobjloader, which this loader once ran before re-reading every
// line itself: it cannot say which line a bad number or index is on, reads
// "nan" or "1.#QNAN" as 0 and numbers through libm's pow (tying positions
// to a libm version), skips out-of-range indices with a warning rather than
// refusing them, copies a group's lines again at every usemtl (quadratic in
// the file) and drops groups that hold only lines. Its triangulation is
// kept (obj::triangulate), so that models triangulate as they did.
//
// Conventions a reader cannot see from the code:
// - One node per group with faces (each `g` or `o` line starts a group),
//   each with its own mesh of one triangle-list primitive per material.
//   Faces with no material, or an unknown one, have material -1.
// - OBJ's texture v grows upwards; Tessera's v = 0 is the image's top row,
//   so every vt is stored as (u, 1 - v) and the MTL's -o/-s options are
//   turned into the matching TextureUse transform.
// - Normals are normalised as read. A primitive without them (or with them
//   on only some of its corners, with a warning) has none: the renderer
//   derives flat ones.
// - Lines (`l`) become line-list nodes, one per group, after the face
//   nodes. Points (`p`) are ignored with a warning.
// - MTL: Kd and d (or 1 - Tr) are the base colour and alpha (alpha < 1:
//   blend; map_d: alpha from that mask, then cut out at 0.5); map_Kd the
//   base colour texture; Ks/map_Ks specular; Ns is the Blinn-Phong
//   exponent and, as glTF roughness, (2 / (Ns + 2))^(1/4) (alpha = r^2 the
//   Beckmann slope of that exponent, Walter et al. 2007), unless Pr gives
//   it; metallic is 0 unless Pm gives it; map_bump/bump the bump map (-bm
//   its scale); norm/map_Kn the normal map; Ke/map_Ke emission; map_Ka the
//   light map (on the one UV set OBJ has).
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "present/whole_file.hpp"
#include "scene/obj_parser.hpp"
#include "tessera/image.hpp"
#include "tessera/scene.hpp"

namespace tessera::scene {
namespace {

using obj::quoted;

Error malformed(const std::string& path, const std::string& problem) {
  return make_error(ErrorCode::kMalformed, path + ": " + problem);
}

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

// ---- MTL

struct MtlSource {
  std::string file;  // as resolved
  std::string dir;   // textures are relative to it
};

// Every MTL the OBJ names, read up front: a usemtl refers to any of them.
struct Materials {
  std::vector<obj::MtlMaterial> list;
  std::map<std::string, int> by_name;  // the first definition of a name wins
  std::vector<MtlSource> sources;      // one per entry of list
};

Status load_mtls(const std::string& path, const obj::ObjScan& scan, const LoadLimits& limits, Materials& out,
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
    if (std::optional<std::string> problem = obj::binary_problem(*text))
      return malformed(path, where + ": " + *problem);
    const size_t first = out.list.size();
    std::vector<std::string> mtl_warnings;
    if (std::optional<std::string> problem = obj::parse_mtl(*text, out.list, mtl_warnings)) {
      return malformed(path, where + ": " + *problem);
    }
    for (size_t i = first; i < out.list.size(); ++i) {
      out.by_name.emplace(out.list[i].name, int(i));
      out.sources.push_back({file, directory_of(file)});
    }
    for (const std::string& w : mtl_warnings) warnings.push_back(name + ": " + w);
  }
  return {};
}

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

  Status map(const obj::MtlMaterial& m, const MtlSource& source) {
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
    // Kd absent: white, so that a map_Kd shows as it is (MTL's default is
    // black).
    const float alpha = std::clamp(m.dissolve, 0.0f, 1.0f);
    out.base_color_factor = m.kd ? Vec4f{m.diffuse[0], m.diffuse[1], m.diffuse[2], alpha} : Vec4f{1, 1, 1, alpha};
    out.alpha_mode = alpha < 1.0f ? AlphaMode::kBlend : AlphaMode::kOpaque;
    out.specular_factor = {m.specular[0], m.specular[1], m.specular[2]};
    // No Ns: fully rough, glTF's default, rather than MTL's Ns 1.
    const float ns = std::max(m.shininess, 0.0f);
    // Ns as GGX roughness: the r whose alpha = r^2 is the Beckmann slope
    // of that exponent (Walter et al. 2007: alpha^2 = 2 / (Ns + 2)), so
    // the Phong shaders' phong_shininess(r) gives Ns back.
    out.roughness_factor = m.pr   ? std::clamp(m.roughness, 0.0f, 1.0f)
                           : m.ns ? std::sqrt(std::sqrt(2.0f / (ns + 2.0f)))
                                  : 1.0f;
    out.shininess = m.ns ? std::max(ns, 1.0f) : 0.0f;
    out.metallic_factor = m.pm ? std::clamp(m.metallic, 0.0f, 1.0f) : 0.0f;
    // Ke above 1 keeps its hue in the factor and its size in the strength.
    Vec3f ke{m.emission[0], m.emission[1], m.emission[2]};
    if (!m.ke && !m.emissive_map.name.empty()) ke = {1, 1, 1};
    const float ke_max = std::max({ke.x, ke.y, ke.z});
    if (ke_max > 1.0f) {
      out.emissive_factor = {ke.x / ke_max, ke.y / ke_max, ke.z / ke_max};
      out.emissive_strength = ke_max;
    } else {
      out.emissive_factor = ke;
    }

    Result<TextureUse> base = texture("map_Kd", m.diffuse_map);
    if (!base) return base.error();
    out.base_color = *base;
    if (!m.alpha_map.name.empty()) {
      if (Status s = apply_alpha_map(m, out); !s) return s;
    }
    struct Map {
      const char* keyword;
      const obj::MtlTexture& map;
      TextureUse& use;
    };
    const Map maps[] = {{"map_Ks", m.specular_map, out.specular},
                        {"map_bump", m.bump_map, out.bump},
                        {"norm", m.normal_map, out.normal},
                        {"map_Ke", m.emissive_map, out.emissive},
                        {"map_Ka", m.ambient_map, out.light_map}};
    for (const Map& map : maps) {
      Result<TextureUse> use = texture(map.keyword, map.map);
      if (!use) return use.error();
      map.use = *use;
    }
    out.bump.scale = m.bump_map.bump_multiplier;
    if (!std::isfinite(out.bump.scale)) return malformed(path_, where_ + ": bump -bm is not finite");
    if (!out.normal.valid() && !m.kn_map.name.empty()) {
      Result<TextureUse> use = texture("map_Kn", m.kn_map);
      if (!use) return use.error();
      out.normal = *use;
    }
    std::string ignored;
    for (size_t i = 0; i < std::size(obj::kIgnoredMaps); ++i) {
      if (m.ignored[i]) ignored += (ignored.empty() ? "" : ", ") + std::string(obj::kIgnoredMaps[i]);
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
  Result<TextureUse> use_of(int32_t image, const char* keyword, const obj::MtlTexture& options) {
    const float* s = options.scale;
    const float* o = options.offset;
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

  Result<TextureUse> texture(const char* keyword, const obj::MtlTexture& map) {
    if (map.name.empty()) return TextureUse{};
    Result<int32_t> image = image_of(keyword, map.name);
    if (!image) return image.error();
    return use_of(*image, keyword, map);
  }

  // map_d: the material's alpha comes from a mask. When the mask is the
  // base colour image itself its alpha is already there; otherwise the
  // base colour image (or white) is copied with the mask in its alpha (the
  // mask's alpha when it has one, else its red channel), the mask sampled
  // nearest when the sizes differ. Masks are for cut-outs (leaves, chains),
  // so the material is alpha-tested at 0.5 unless d already blends it.
  Status apply_alpha_map(const obj::MtlMaterial& m, Material& out) {
    if (out.alpha_mode == AlphaMode::kOpaque) out.alpha_mode = AlphaMode::kMask;
    const int32_t base = out.base_color.valid() ? model_.textures[size_t(out.base_color.texture)].image : -1;
    Result<int32_t> mask = image_of("map_d", m.alpha_map.name);
    if (!mask) return mask.error();
    if (*mask == base) return {};
    const TextureCache::Combined key{base, *mask};
    std::optional<int32_t> combined = cache_.find_image(key);
    if (!combined) {
      const Image& alpha = model_.images[size_t(*mask)].image;
      const bool rgba = alpha.channels == 4 && (base < 0 || model_.images[size_t(base)].image.channels == 4);
      if (!rgba || alpha.width == 0 || alpha.height == 0) {
        warnings_.push_back(path_ + ": " + where_ + ": map_d " + quoted(m.alpha_map.name) + " ignored (not RGBA)");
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
    Result<TextureUse> use = use_of(*combined, "map_d", m.alpha_map);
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
  Status add(const CornerKey& key, const obj::ObjScan& scan, const LoadLimits& limits) {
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

// The material of each usemtl line: an MTL material named so, once an
// mtllib has come before it, else the default material (-1) with a warning.
std::vector<int32_t> usemtl_materials(const obj::ObjScan& scan, const Materials& materials, const Model& model,
                                      const std::string& path, std::vector<std::string>& warnings) {
  std::vector<int32_t> ids;
  for (const obj::ObjUseMtl& use : scan.usemtls) {
    int32_t id = -1;
    if (auto it = materials.by_name.find(use.name); it != materials.by_name.end() && use.after_mtllib) {
      id = size_t(it->second) < model.materials.size() ? int32_t(it->second) : -1;
    }
    if (id < 0) {
      warnings.push_back(path + ": line " + std::to_string(use.line) + ": usemtl " + quoted(use.name) + " names " +
                         (use.after_mtllib ? "no material of the MTL files" : "a material before any mtllib") +
                         "; its faces get the default material");
    }
    ids.push_back(id);
  }
  return ids;
}

// One node per group with faces (every `g` and `o` line starts a group),
// each face triangulated, one primitive per material in the order first
// used.
Status add_face_nodes(Model& model, const obj::ObjScan& scan, const std::vector<int32_t>& usemtl_ids,
                      const std::string& path, const LoadLimits& limits) {
  std::vector<obj::ObjCorner> triangles;
  for (size_t first = 0; first < scan.faces.size();) {
    const uint32_t group = scan.faces[first].group;
    const std::string name(obj::trim(scan.group_names[group]));
    PrimitiveBuilders builders(Topology::kTriangleList);
    size_t f = first;
    for (; f < scan.faces.size() && scan.faces[f].group == group; ++f) {
      const obj::ObjElement& face = scan.faces[f];
      const int32_t material = face.usemtl >= 0 ? usemtl_ids[size_t(face.usemtl)] : -1;
      triangles.clear();
      obj::triangulate(face.corners, scan.positions, triangles);
      PrimitiveBuilder& b = builders[material];
      for (const obj::ObjCorner& c : triangles) {
        if (Status s = b.add({c.v, c.t, c.n}, scan, limits); !s) return named(s, path, name, model, material);
      }
    }
    first = f;
    Mesh mesh;
    finish_primitives(model, builders, path, name, mesh);
    if (!mesh.primitives.empty()) add_node(model, name, std::move(mesh));
  }
  return {};
}

// The `l` elements, one line-list node per group that has any, each
// polyline as its segments.
Status add_line_nodes(Model& model, const obj::ObjScan& scan, const Materials& materials, const std::string& path,
                      const LoadLimits& limits) {
  std::map<uint32_t, std::vector<const obj::ObjElement*>> by_group;
  for (const obj::ObjElement& line : scan.lines) by_group[line.group].push_back(&line);
  for (const auto& [group, lines] : by_group) {
    const std::string& name = scan.group_names[group];
    PrimitiveBuilders builders(Topology::kLineList);
    for (const obj::ObjElement* line : lines) {
      int32_t material = -1;
      const std::string& usemtl = line->usemtl >= 0 ? scan.usemtls[size_t(line->usemtl)].name : std::string();
      if (auto it = materials.by_name.find(usemtl); it != materials.by_name.end()) material = it->second;
      PrimitiveBuilder& b = builders[material];
      for (size_t k = 0; k + 1 < line->corners.size(); ++k) {
        for (const obj::ObjCorner& c : {line->corners[k], line->corners[k + 1]}) {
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

}  // namespace

Result<Model> load_obj_from_memory(std::string_view obj, const std::string& path, const LoadLimits& limits) {
  if (obj.size() > limits.max_file_bytes) {
    return make_error(ErrorCode::kInvalidSize, path + ": " + std::to_string(obj.size()) + " bytes, over the " +
                                                   std::to_string(limits.max_file_bytes) +
                                                   " LoadLimits::max_file_bytes allows");
  }
  if (std::optional<std::string> problem = obj::binary_problem(obj)) return malformed(path, *problem);
  Result<obj::ObjScan> scanned = obj::scan_obj(obj, path);
  if (!scanned) return scanned.error();
  obj::ObjScan& scan = *scanned;
  if (scan.faces.empty() && scan.lines.empty()) {
    return malformed(path, obj.empty() ? std::string("no faces: the file is empty")
                                       : "no faces (and no lines) to draw: " + std::to_string(scan.positions.size()) +
                                             " vertices, no `f` element with three corners");
  }

  Model model;
  model.path = path;
  model.format = "OBJ";
  for (const std::string& w : scan.warnings) model.warnings.push_back(path + ": " + w);
  if (scan.points > 0) {
    model.warnings.push_back(path + ": " + std::to_string(scan.points) + " point elements (`p`) ignored");
  }

  Materials materials;
  std::vector<std::string> mtl_warnings;
  if (Status s = load_mtls(path, scan, limits, materials, mtl_warnings); !s) return s.error();
  for (const std::string& w : mtl_warnings) model.warnings.push_back(path + ": " + w);

  TextureCache cache(model, limits);
  MaterialMapper mapper(path, model, cache, model.warnings);
  for (size_t i = 0; i < materials.list.size(); ++i) {
    if (Status s = mapper.map(materials.list[i], materials.sources[i]); !s) return s.error();
  }
  const std::vector<int32_t> usemtl_ids = usemtl_materials(scan, materials, model, path, model.warnings);

  if (Status s = add_face_nodes(model, scan, usemtl_ids, path, limits); !s) return s.error();
  if (Status s = add_line_nodes(model, scan, materials, path, limits); !s) return s.error();
  if (model.nodes.empty()) {
    return malformed(path, "no faces: the file's " + std::to_string(scan.faces.size()) +
                               " faces make no triangles (every polygon is degenerate)");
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
