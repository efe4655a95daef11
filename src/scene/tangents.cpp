// Tangents for primitives that need them for a normal map but do not have
// them (scene.hpp's generate_tangents), called by the glTF loader. Follows
// MikkTSpace's conventions, not its full algorithm: per-triangle tangents
// from the UV derivatives, summed per vertex weighted by the corner angle,
// orthogonalised against the normal, w the bitangent's handedness (glTF:
// bitangent = cross(normal, tangent.xyz) * w), but no
// splitting of vertices whose triangles disagree in handedness, so a vertex
// on a UV mirror seam gets one of the two.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "tessera/animation.hpp"
#include "tessera/scene.hpp"

namespace tessera::scene {
namespace {

// Below this, lengths and UV areas count as zero: far below any real
// model's triangle sizes, far above float rounding of zero.
constexpr double kTiny = 1e-20;

struct Vec3d {
  double x = 0, y = 0, z = 0;
};
Vec3d operator+(Vec3d a, Vec3d b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Vec3d operator-(Vec3d a, Vec3d b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec3d operator*(Vec3d a, double s) { return {a.x * s, a.y * s, a.z * s}; }
double dot(Vec3d a, Vec3d b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Vec3d cross(Vec3d a, Vec3d b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
Vec3d widen(Vec3f v) { return {v.x, v.y, v.z}; }
bool finite(Vec3d v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// v / |v|, or false when v is (nearly) zero or not finite.
bool normalized(Vec3d v, Vec3d* out) {
  const double len2 = dot(v, v);
  if (!(len2 > kTiny) || !std::isfinite(len2)) return false;
  *out = v * (1.0 / std::sqrt(len2));
  return true;
}

// Some unit vector orthogonal to unit n: n crossed with the axis it is
// least aligned with.
Vec3d any_orthogonal(Vec3d n) {
  const double ax = std::fabs(n.x), ay = std::fabs(n.y), az = std::fabs(n.z);
  const Vec3d axis = ax <= ay && ax <= az ? Vec3d{1, 0, 0} : ay <= az ? Vec3d{0, 1, 0} : Vec3d{0, 0, 1};
  Vec3d t;
  return normalized(cross(n, axis), &t) ? t : Vec3d{1, 0, 0};
}

// The triangles of the primitive's topology as vertex index triples, in
// the winding the rasterizer gives them.
std::vector<uint32_t> triangles(const Primitive& p) {
  const size_t count = p.indices.empty() ? p.vertex_count : p.indices.size();
  auto at = [&](size_t i) { return p.indices.empty() ? uint32_t(i) : p.indices[i]; };
  std::vector<uint32_t> out;
  switch (p.topology) {
    case Topology::kTriangleList:
      for (size_t i = 0; i + 2 < count; i += 3) out.insert(out.end(), {at(i), at(i + 1), at(i + 2)});
      break;
    case Topology::kTriangleStrip:
      for (size_t i = 0; i + 2 < count; ++i) {
        if (i % 2 == 0) {
          out.insert(out.end(), {at(i), at(i + 1), at(i + 2)});
        } else {
          out.insert(out.end(), {at(i + 1), at(i), at(i + 2)});
        }
      }
      break;
    case Topology::kTriangleFan:
      for (size_t i = 1; i + 1 < count; ++i) out.insert(out.end(), {at(0), at(i), at(i + 1)});
      break;
    default:
      break;  // points and lines: no triangles, every tangent is the fallback
  }
  return out;
}

}  // namespace

void generate_tangents(Primitive& primitive, uint32_t set) {
  const size_t n = primitive.vertex_count;
  if (primitive.positions.size() != n || primitive.normals.size() != n || set >= primitive.texcoords.size() ||
      primitive.texcoords[set].size() != n) {
    return;
  }
  const std::vector<Vec2f>& uv = primitive.texcoords[set];
  std::vector<Vec3d> tangent(n), bitangent(n);
  const std::vector<uint32_t> tris = triangles(primitive);
  for (size_t t = 0; t + 2 < tris.size(); t += 3) {
    const uint32_t v[3] = {tris[t], tris[t + 1], tris[t + 2]};
    if (v[0] >= n || v[1] >= n || v[2] >= n) continue;
    const Vec3d p0 = widen(primitive.positions[v[0]]);
    const Vec3d e1 = widen(primitive.positions[v[1]]) - p0, e2 = widen(primitive.positions[v[2]]) - p0;
    const double du1 = double(uv[v[1]].x) - uv[v[0]].x, dv1 = double(uv[v[1]].y) - uv[v[0]].y;
    const double du2 = double(uv[v[2]].x) - uv[v[0]].x, dv2 = double(uv[v[2]].y) - uv[v[0]].y;
    // Solve [e1 e2] = [T V] [du1 du2; dv1 dv2] for the directions in which
    // u and v grow on the triangle: T = (e1 dv2 - e2 dv1) / r,
    // V = (e2 du1 - e1 du2) / r with r the UV parallelogram's signed area.
    // glTF's v runs down the image while MikkTSpace's runs up (exporters
    // flip v and keep MikkTSpace's sign), so the bitangent a glTF tangent's
    // w describes is -V: the direction in which glTF's v decreases. Avocado's
    // and AlphaBlendModeTest's exported tangents agree (gltf_load_test).
    const double r = du1 * dv2 - du2 * dv1;
    if (!(std::fabs(r) > kTiny) || !std::isfinite(r)) continue;  // no UV area: no direction
    Vec3d face_t, face_b;
    if (!normalized((e1 * dv2 - e2 * dv1) * (1.0 / r), &face_t)) continue;
    if (!normalized((e1 * du2 - e2 * du1) * (1.0 / r), &face_b)) continue;
    for (int corner = 0; corner < 3; ++corner) {
      const uint32_t here = v[corner];
      const Vec3d p = widen(primitive.positions[here]);
      Vec3d a, b;
      if (!normalized(widen(primitive.positions[v[(corner + 1) % 3]]) - p, &a) ||
          !normalized(widen(primitive.positions[v[(corner + 2) % 3]]) - p, &b)) {
        continue;
      }
      const double angle = scene::acos(dot(a, b));  // the project's own acos: the same bits everywhere
      tangent[here] = tangent[here] + face_t * angle;
      bitangent[here] = bitangent[here] + face_b * angle;
    }
  }

  primitive.tangents.resize(n);
  for (size_t i = 0; i < n; ++i) {
    Vec3d normal;
    if (!normalized(widen(primitive.normals[i]), &normal)) normal = {0, 0, 1};
    // Gram-Schmidt: the accumulated tangent less its part along the normal.
    Vec3d t;
    const Vec3d sum = tangent[i];
    if (!finite(sum) || !normalized(sum - normal * dot(normal, sum), &t)) t = any_orthogonal(normal);
    // glTF: bitangent = cross(normal, tangent.xyz) * w.
    const double w = dot(cross(normal, t), bitangent[i]) < 0 ? -1.0 : 1.0;
    primitive.tangents[i] = {float(t.x), float(t.y), float(t.z), float(w)};
  }
  primitive.tangents_generated = true;
}

}  // namespace tessera::scene
