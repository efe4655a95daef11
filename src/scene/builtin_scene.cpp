// The built-in scene (scene_render.hpp's builtin_scene): procedural
// spheres, a floor and their textures, made into a Model as a loader would
// make one, so that it renders through exactly the path files take.
#include <algorithm>
#include <cmath>

#include "tessera/scene_render.hpp"

namespace tessera::scene {

namespace {

// A UV sphere of `radius` with smooth normals: (slices + 1) x (stacks + 1)
// vertices (the seam doubled for its texture coordinates).
Primitive sphere(float radius, uint32_t slices, uint32_t stacks, int32_t material) {
  Primitive p;
  p.material = material;
  p.texcoords.resize(1);
  for (uint32_t j = 0; j <= stacks; ++j) {
    const double theta = kPi * double(j) / stacks;
    for (uint32_t i = 0; i <= slices; ++i) {
      const double phi = 2.0 * kPi * double(i) / slices;
      const Vec3f n{float(tessera::sin(theta) * tessera::sin(phi)), float(tessera::cos(theta)),
                    float(tessera::sin(theta) * tessera::cos(phi))};
      p.positions.push_back(n * radius);
      p.normals.push_back(n);
      p.texcoords[0].push_back({float(i) / slices * 2.0f, float(j) / stacks});
    }
  }
  for (uint32_t j = 0; j < stacks; ++j)
    for (uint32_t i = 0; i < slices; ++i) {
      const uint32_t a = j * (slices + 1) + i, b = a + slices + 1;
      if (j != 0) p.indices.insert(p.indices.end(), {a, b, a + 1});
      if (j + 1 != stacks) p.indices.insert(p.indices.end(), {a + 1, b, b + 1});
    }
  p.vertex_count = uint32_t(p.positions.size());
  p.bounds_min = {-radius, -radius, -radius};
  p.bounds_max = {radius, radius, radius};
  return p;
}

// A floor of 2 hx by 2 hz at y = 0, one texture repeat per 2 units.
Primitive floor_quad(float hx, float hz, int32_t material) {
  Primitive p;
  p.material = material;
  p.positions = {{-hx, 0, -hz}, {-hx, 0, hz}, {hx, 0, hz}, {hx, 0, -hz}};
  p.normals.assign(4, Vec3f{0, 1, 0});
  p.texcoords = {{{0, 0}, {0, hz}, {hx, hz}, {hx, 0}}};
  p.indices = {0, 1, 2, 0, 2, 3};
  p.vertex_count = 4;
  p.bounds_min = {-hx, 0, -hz};
  p.bounds_max = {hx, 0, hz};
  return p;
}

uint8_t unorm8(float v) { return uint8_t(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f); }

// Tiles: a height field of raised, bevelled tiles in recessed grout,
// `count` by `count` over the image, each tile its own shade.
struct Tiles {
  uint32_t size, count;
  float height(int32_t x, int32_t y) const {
    const int32_t cell = int32_t(size / count);
    const int32_t cx = ((x % cell) + cell) % cell, cy = ((y % cell) + cell) % cell;
    const float edge = float(std::min({cx, cy, cell - 1 - cx, cell - 1 - cy}));
    return std::clamp((edge - 1.0f) / 5.0f, 0.0f, 1.0f);  // grout 0, a 5-texel bevel, top 1
  }
  float shade(int32_t x, int32_t y) const {
    const uint32_t cell = size / count;
    const uint32_t h = (uint32_t(x) / cell) * 7919u + (uint32_t(y) / cell) * 104729u;
    return float((h * 2654435761u) >> 24) / 255.0f;
  }
};

int32_t add_image(Model& m, const std::string& name, Image image) {
  m.images.push_back({name, std::move(image)});
  m.textures.push_back({int32_t(m.images.size() - 1), SamplerDesc{.max_anisotropy = 8.0f}, true});
  return int32_t(m.textures.size() - 1);
}

Image blank(uint32_t size) {
  Image im{size, size, 4, {}};
  im.pixels.resize(size_t(size) * size * 4);
  return im;
}

}  // namespace

Result<BuiltinScene> builtin_scene() {
  BuiltinScene b;
  Model& m = b.model;
  m.path = "built-in scene";
  m.format = "built-in";

  // The floor: light and dark stone squares.
  const uint32_t fs = 256;
  Image floor_img = blank(fs);
  for (uint32_t y = 0; y < fs; ++y)
    for (uint32_t x = 0; x < fs; ++x) {
      const bool dark = ((x / 128) + (y / 128)) % 2 != 0;
      const float grain = float(((x * 73856093u) ^ (y * 19349663u)) % 32u) / 32.0f * 0.06f;
      const float g = (dark ? 0.32f : 0.62f) + grain;
      uint8_t* px = &floor_img.pixels[(size_t(y) * fs + x) * 4];
      px[0] = unorm8(g), px[1] = unorm8(g * 0.96f), px[2] = unorm8(g * 0.9f), px[3] = 255;
    }
  const int32_t floor_tex = add_image(m, "floor", std::move(floor_img));

  // The PBR sphere's maps: terracotta tiles, their normal map from the
  // height field, and rough grout (metallic-roughness: G roughness).
  const Tiles tiles{256, 8};
  Image base = blank(tiles.size), normal = blank(tiles.size), mr = blank(tiles.size);
  for (int32_t y = 0; y < int32_t(tiles.size); ++y)
    for (int32_t x = 0; x < int32_t(tiles.size); ++x) {
      const size_t at = (size_t(y) * tiles.size + size_t(x)) * 4;
      const float h = tiles.height(x, y);
      const float s = tiles.shade(x, y);
      const bool grout = h <= 0.0f;
      const Vec3f tile{0.62f + 0.2f * s, 0.3f + 0.1f * s, 0.2f + 0.05f * s};
      const Vec3f c = grout ? Vec3f{0.55f, 0.53f, 0.5f} : tile;
      base.pixels[at] = unorm8(c.x), base.pixels[at + 1] = unorm8(c.y), base.pixels[at + 2] = unorm8(c.z);
      base.pixels[at + 3] = 255;
      // Central differences, 4 height units per texel of bevel slope.
      const float dx = (tiles.height(x + 1, y) - tiles.height(x - 1, y)) * 2.0f;
      const float dy = (tiles.height(x, y + 1) - tiles.height(x, y - 1)) * 2.0f;
      const Vec3f n = normalize(Vec3f{-dx, -dy, 1.0f});
      normal.pixels[at] = unorm8(n.x * 0.5f + 0.5f), normal.pixels[at + 1] = unorm8(n.y * 0.5f + 0.5f);
      normal.pixels[at + 2] = unorm8(n.z * 0.5f + 0.5f), normal.pixels[at + 3] = 255;
      mr.pixels[at] = 255, mr.pixels[at + 1] = unorm8(grout ? 0.9f : 0.35f + 0.2f * s);
      mr.pixels[at + 2] = 0, mr.pixels[at + 3] = 255;
    }
  const int32_t base_tex = add_image(m, "tiles", std::move(base));
  const int32_t normal_tex = add_image(m, "tiles normal", std::move(normal));
  const int32_t mr_tex = add_image(m, "tiles roughness", std::move(mr));

  // Materials: the floor, three plain glazes for the classic rungs (a
  // glossy dielectric each), and the tiles.
  Material floor_mat{.name = "floor"};
  floor_mat.base_color.texture = floor_tex;
  floor_mat.metallic_factor = 0.0f;
  floor_mat.roughness_factor = 0.8f;
  m.materials.push_back(floor_mat);
  const Vec3f glaze[3] = {{0.8f, 0.18f, 0.12f}, {0.9f, 0.62f, 0.12f}, {0.16f, 0.42f, 0.85f}};
  const char* names[3] = {"flat", "gouraud", "phong"};
  for (int i = 0; i < 3; ++i) {
    Material g{.name = names[i]};
    g.base_color_factor = {glaze[i].x, glaze[i].y, glaze[i].z, 1};
    g.metallic_factor = 0.0f;
    g.roughness_factor = 0.3f;
    m.materials.push_back(g);
  }
  Material tiled{.name = "pbr"};
  tiled.base_color.texture = base_tex;
  tiled.normal.texture = normal_tex;
  tiled.metallic_roughness.texture = mr_tex;
  tiled.metallic_factor = 0.0f;
  tiled.roughness_factor = 1.0f;
  m.materials.push_back(tiled);
  b.material_shading = {Shading::kPbr, Shading::kFlat, Shading::kGouraud, Shading::kPhong, Shading::kPbr};

  // Meshes: the floor, and one sphere per rung (coarse enough that the
  // facets and Gouraud's lost highlight show).
  m.meshes.push_back({"floor", {floor_quad(4.2f, 2.2f, 0)}, {}});
  for (int i = 0; i < 4; ++i) {
    Primitive p = sphere(0.8f, i == 3 ? 64 : 20, i == 3 ? 32 : 10, 1 + i);
    if (i == 3) generate_tangents(p, 0);
    m.meshes.push_back({names[std::min(i, 2)], {std::move(p)}, {}});
  }
  m.meshes[4].name = "pbr";
  m.scenes.push_back({"ladder", {}});
  for (uint32_t i = 0; i < 5; ++i) {
    Node n;
    n.name = m.meshes[i].name;
    n.mesh = int32_t(i);
    if (i > 0) n.trs.translation = {-2.7f + 1.8f * float(i - 1), 0.8f, 0.0f};
    m.nodes.push_back(n);
    m.scenes[0].nodes.push_back(i);
  }
  b.pitch = 12.0f;
  return b;
}

}  // namespace tessera::scene
