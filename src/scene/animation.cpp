// Posing a scene::Model (animation.hpp): samples animation channels at a
// time, composes local transforms into world matrices, and gives the joint
// matrices and bounds the renderer needs. Called by the scene renderer once
// a frame, on host data; every transcendental is the project's own
// (tessera::sin/cos, the atan2/acos below), so a pose is the same bits on
// every machine. Models built by hand are not trusted either: out-of-range
// indices and short arrays are skipped, never read.
#include "tessera/animation.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace tessera::scene {

namespace {

// pi/4, pi/2 and pi as the nearest double plus the remainder, so that
// results offset from them keep the low bits.
constexpr double kHalfPiHi = 1.57079632679489655800e+00;
constexpr double kHalfPiLo = 6.12323399573676603587e-17;
constexpr double kQuarterPiHi = 7.85398163397448278999e-01;
constexpr double kQuarterPiLo = 3.06161699786838301793e-17;
constexpr double kPiHi = 3.14159265358979311600e+00;
constexpr double kPiLo = 1.22464679914735320717e-16;

// atan(x) for x in [0, 1]. Cephes' reduction and its degree 4/5 minimax
// rational x + x^3 P(x^2) / Q(x^2) on [0, 0.66] (relative error 2.6e-18
// before rounding); above 0.66, atan(x) = pi/4 + atan((x - 1) / (x + 1)),
// whose x - 1 is exact there (Sterbenz).
double atan_unit(double x) {
  double base_hi = 0, base_lo = 0;
  if (x > 0.66) {
    base_hi = kQuarterPiHi;
    base_lo = kQuarterPiLo;
    x = (x - 1.0) / (x + 1.0);
  }
  const double z = x * x;
  const double p = ((((-8.750608600031904122785e-1 * z - 1.615753718733365076637e1) * z -
                      7.500855792314704667340e1) * z - 1.228866684490136173410e2) * z -
                    6.485021904942025371773e1);
  const double q = (((((z + 2.485846490142306297962e1) * z + 1.650270098316988542046e2) * z +
                      4.328810604912902668951e2) * z + 4.853903996359136964868e2) * z +
                    1.945506571482613964425e2);
  return base_hi + ((x + x * (z * p / q)) + base_lo);
}

struct Quatd {
  double x, y, z, w;
};

Quatd widen(Quat q) { return {q.x, q.y, q.z, q.w}; }
Quat narrow(Quatd q) { return {float(q.x), float(q.y), float(q.z), float(q.w)}; }
double dot(Quatd a, Quatd b) { return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w; }

// Unit length in double; zero, infinite or NaN input gives the identity.
Quatd normalized(Quatd q) {
  const double n2 = dot(q, q);
  if (!(n2 > 0) || !std::isfinite(n2)) return {0, 0, 0, 1};
  const double inv = 1.0 / std::sqrt(n2);
  return {q.x * inv, q.y * inv, q.z * inv, q.w * inv};
}

// Below this angle between q0 and q1 (radians, in quaternion space: half
// the rotation between them), slerp is replaced by normalized lerp: nlerp's
// angular error is of order theta^3, under 1e-18 here and far below float
// precision, and sin(theta) is no longer a tiny divisor.
constexpr double kSlerpMinAngle = 1e-6;

// The slerp of two unit quaternions in double, along the shorter arc. The
// angle comes from the half-angle form theta = 2 atan2(|q0 - q1|, |q0 + q1|),
// which, unlike acos(dot), keeps its precision for nearly equal quaternions.
Quatd slerp_unit(Quatd a, Quatd b, double t) {
  if (dot(a, b) < 0) b = {-b.x, -b.y, -b.z, -b.w};
  if (t <= 0) return a;
  if (t >= 1) return b;
  const Quatd diff{a.x - b.x, a.y - b.y, a.z - b.z, a.w - b.w};
  const Quatd sum{a.x + b.x, a.y + b.y, a.z + b.z, a.w + b.w};
  const double theta = 2.0 * atan2(std::sqrt(dot(diff, diff)), std::sqrt(dot(sum, sum)));
  double wa, wb;
  if (theta < kSlerpMinAngle) {
    wa = 1.0 - t;
    wb = t;
  } else {
    const double inv_sin = 1.0 / sin(theta);
    wa = sin((1.0 - t) * theta) * inv_sin;
    wb = sin(t * theta) * inv_sin;
  }
  return normalized({wa * a.x + wb * b.x, wa * a.y + wb * b.y, wa * a.z + wb * b.z,
                     wa * a.w + wb * b.w});
}

// The keys a sampler really has: input times matched by whole output
// records (a key is `components` floats, three times that for
// CUBICSPLINE's in-tangent, value, out-tangent). A hand-built sampler with
// short arrays has fewer keys, never a read past an end.
struct Keys {
  const float* input = nullptr;
  const float* output = nullptr;
  size_t count = 0;
  size_t stride = 0;  // floats per key in output
  size_t value = 0;   // offset of the value within a key (c for CUBICSPLINE)
  size_t c = 0;
  const float* value_at(size_t k) const { return output + k * stride + value; }
};

Keys keys_of(const AnimationSampler& s) {
  Keys keys;
  keys.c = s.components;
  if (keys.c == 0) return keys;
  const bool cubic = s.interpolation == Interpolation::kCubicSpline;
  keys.stride = cubic ? 3 * keys.c : keys.c;  // components is 32-bit: no overflow in 64
  keys.value = cubic ? keys.c : 0;
  keys.count = std::min(s.input.size(), s.output.size() / keys.stride);
  keys.input = s.input.data();
  keys.output = s.output.data();
  return keys;
}

// The last key k in [0, count - 2] with input[k] <= t, by bisection, for t
// strictly inside (input[0], input[count - 1]). Times that are not
// increasing (a hand-built model) give some k in range, not a bad read.
size_t find_segment(const float* input, size_t count, float t) {
  size_t lo = 0, hi = count - 1;  // input[lo] <= t < input[hi] while the input is sorted
  while (hi - lo > 1) {
    const size_t mid = lo + (hi - lo) / 2;
    if (input[mid] <= t)
      lo = mid;
    else
      hi = mid;
  }
  return lo;
}

void write_quat(Quatd q, float* out) {
  const Quat f = narrow(q);
  out[0] = f.x;
  out[1] = f.y;
  out[2] = f.z;
  out[3] = f.w;
}

// The largest morph target count over a mesh's primitives.
size_t target_count(const Mesh& mesh) {
  size_t n = 0;
  for (const Primitive& p : mesh.primitives) n = std::max(n, p.targets.size());
  return n;
}

const Mesh* mesh_of(const Model& model, const Node& node) {
  if (node.mesh < 0 || size_t(node.mesh) >= model.meshes.size()) return nullptr;
  return &model.meshes[size_t(node.mesh)];
}

Mat4f local_matrix(const Model& model, const Pose& pose, size_t i) {
  const Node& node = model.nodes[i];
  if (node.has_matrix) return node.matrix;
  return to_matrix(i < pose.local.size() ? pose.local[i] : node.trs);
}

Vec3f transform_point(const Mat4f& m, Vec3f p) {
  const Vec4f r = m * Vec4f{p.x, p.y, p.z, 1.0f};
  return {r.x, r.y, r.z};
}

}  // namespace

double atan2(double y, double x) {
  if (std::isnan(x) || std::isnan(y)) return x + y;
  const double ay = std::fabs(y), ax = std::fabs(x);
  double a;  // the angle for |y|, |x|, in [0, pi/2]
  if (std::isinf(ax) && std::isinf(ay)) {
    a = kQuarterPiHi + kQuarterPiLo;
  } else if (ay <= ax) {
    a = ax == 0 ? 0.0 : atan_unit(ay / ax);  // ax == 0 here means both are zero
  } else {
    a = (kHalfPiHi - atan_unit(ax / ay)) + kHalfPiLo;
  }
  if (std::signbit(x)) a = (kPiHi - a) + kPiLo;  // x = -0 too, as IEEE's atan2
  return std::copysign(a, y);
}

double acos(double x) {
  if (std::isnan(x)) return x;
  x = std::clamp(x, -1.0, 1.0);
  // acos(x) = 2 atan(sqrt((1 - x) / (1 + x))): near x = 1, 1 - x is exact
  // (Sterbenz) and the result small but accurate, near -1 the same for 1 + x.
  return 2.0 * atan2(std::sqrt(1.0 - x), std::sqrt(1.0 + x));
}

Quat normalize(Quat q) {
  const Quatd d = widen(q);
  const double n2 = dot(d, d);
  // Unit to float precision already (a rounded unit quaternion has
  // |n2 - 1| <= 2^-23): dividing by the length would move each component by
  // at most an ulp, and leaving it makes a key come back bit for bit.
  if (std::fabs(n2 - 1.0) <= 0x1p-22) return q;
  return narrow(normalized(d));
}

Quat slerp(Quat q0, Quat q1, float t) {
  // The endpoints are the inputs themselves (normalized; q1 negated when
  // the shorter arc ends there), bit for bit; a NaN t is taken as 0.
  if (!(t > 0)) return normalize(q0);
  if (t >= 1) return normalize(dot(widen(q0), widen(q1)) < 0 ? Quat{-q1.x, -q1.y, -q1.z, -q1.w} : q1);
  return narrow(slerp_unit(normalized(widen(q0)), normalized(widen(q1)), t));
}

Mat4f to_matrix(const Trs& trs) {
  // R from q scaled by 2 / |q|^2, which is a rotation for any non-zero q
  // (the usual 2 for a unit one); in double, rounded once.
  const Quatd q = widen(trs.rotation);
  const double n2 = dot(q, q);
  const double s = n2 > 0 && std::isfinite(n2) ? 2.0 / n2 : 0.0;
  const double xx = q.x * q.x * s, yy = q.y * q.y * s, zz = q.z * q.z * s;
  const double xy = q.x * q.y * s, xz = q.x * q.z * s, yz = q.y * q.z * s;
  const double wx = q.w * q.x * s, wy = q.w * q.y * s, wz = q.w * q.z * s;
  const double r[3][3] = {{1 - (yy + zz), xy + wz, xz - wy},   // column 0
                          {xy - wz, 1 - (xx + zz), yz + wx},   // column 1
                          {xz + wy, yz - wx, 1 - (xx + yy)}};  // column 2
  const double sc[3] = {trs.scale.x, trs.scale.y, trs.scale.z};
  Mat4f m;
  for (int c = 0; c < 3; ++c)
    for (int row = 0; row < 3; ++row) m.m[c][row] = float(r[c][row] * sc[c]);
  m.m[3][0] = trs.translation.x;
  m.m[3][1] = trs.translation.y;
  m.m[3][2] = trs.translation.z;
  return m;
}

void sample(const AnimationSampler& sampler, float t, bool rotation, float* out) {
  const Keys keys = keys_of(sampler);
  const size_t c = keys.c;
  const bool quat = rotation && c == 4;
  if (keys.count == 0) {  // nothing to sample: zeros, or the identity rotation
    std::fill(out, out + c, 0.0f);
    if (quat) out[3] = 1.0f;
    return;
  }
  auto copy_key = [&](size_t k) {
    const float* v = keys.value_at(k);
    if (quat) {
      const Quat q = normalize(Quat{v[0], v[1], v[2], v[3]});
      out[0] = q.x;
      out[1] = q.y;
      out[2] = q.z;
      out[3] = q.w;
    } else {
      std::copy(v, v + c, out);
    }
  };
  // Clamping, as glTF asks; a NaN time is taken as the start.
  if (!(t > keys.input[0])) return copy_key(0);
  if (t >= keys.input[keys.count - 1]) return copy_key(keys.count - 1);

  const size_t k = find_segment(keys.input, keys.count, t);
  const double t0 = keys.input[k], t1 = keys.input[k + 1];
  const double td = t1 - t0;
  // s in [0, 1) for sorted keys; a hand-built model with times out of
  // order gets s clamped rather than a division by zero or extrapolation.
  const double s = td > 0 ? std::clamp((double(t) - t0) / td, 0.0, 1.0) : 0.0;
  if (s == 0) return copy_key(k);  // on a key: its value, bit for bit, whatever the interpolation
  const float* v0 = keys.value_at(k);
  const float* v1 = keys.value_at(k + 1);

  switch (sampler.interpolation) {
    case Interpolation::kStep:
      return copy_key(k);
    case Interpolation::kLinear:
      if (quat) {
        const Quatd a = normalized(Quatd{v0[0], v0[1], v0[2], v0[3]});
        const Quatd b = normalized(Quatd{v1[0], v1[1], v1[2], v1[3]});
        return write_quat(slerp_unit(a, b, s), out);
      }
      for (size_t i = 0; i < c; ++i) out[i] = float(v0[i] + s * (double(v1[i]) - v0[i]));
      return;
    case Interpolation::kCubicSpline: {
      // Hermite on the key interval, tangents scaled by it (glTF Appendix C):
      // p = h00 v_k + h10 td b_k + h01 v_k+1 + h11 td a_k+1.
      const double s2 = s * s, s3 = s2 * s;
      const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
      const double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
      const float* b0 = v0 + c;  // out-tangent of key k
      const float* a1 = v1 - c;  // in-tangent of key k + 1
      auto hermite = [&](size_t i) {
        return h00 * v0[i] + h10 * td * b0[i] + h01 * v1[i] + h11 * td * a1[i];
      };
      if (quat) return write_quat(normalized({hermite(0), hermite(1), hermite(2), hermite(3)}), out);
      for (size_t i = 0; i < c; ++i) out[i] = float(hermite(i));
      return;
    }
  }
  copy_key(k);  // an interpolation value outside the enum (a hand-built model): as STEP
}

Pose rest_pose(const Model& model) {
  const size_t n = model.nodes.size();
  Pose pose;
  pose.local.resize(n);
  pose.weights.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const Node& node = model.nodes[i];
    pose.local[i] = node.trs;
    std::vector<float>& w = pose.weights[i];
    const Mesh* mesh = mesh_of(model, node);
    w = !node.weights.empty() || !mesh ? node.weights : mesh->weights;
    // A mesh node gets exactly one weight per morph target, the missing
    // ones zero, so the renderer can index them by target.
    if (mesh) w.resize(target_count(*mesh), 0.0f);
  }
  update_world(model, &pose);
  return pose;
}

void animate(const Model& model, uint32_t index, float t, Pose* pose) {
  const size_t n = model.nodes.size();
  if (pose->local.size() != n || pose->weights.size() != n) *pose = rest_pose(model);
  if (index < model.animations.size()) {
    const Animation& anim = model.animations[index];
    std::vector<float> scratch;  // only for a weights sampler whose size differs from the node's
    for (const AnimationChannel& ch : anim.channels) {
      if (ch.node >= n || ch.sampler >= anim.samplers.size()) continue;
      const AnimationSampler& s = anim.samplers[ch.sampler];
      const Node& node = model.nodes[ch.node];
      Trs& local = pose->local[ch.node];
      // A matrix node's transform is never animated (glTF forbids it); its
      // weights may be. A channel whose record size is not its path's is skipped.
      const bool trs_path = ch.path != AnimPath::kWeights;
      if (trs_path && node.has_matrix) continue;
      switch (ch.path) {
        case AnimPath::kTranslation:
          if (s.components == 3) sample(s, t, false, &local.translation.x);
          break;
        case AnimPath::kScale:
          if (s.components == 3) sample(s, t, false, &local.scale.x);
          break;
        case AnimPath::kRotation:
          if (s.components == 4) sample(s, t, true, &local.rotation.x);
          break;
        case AnimPath::kWeights: {
          std::vector<float>& w = pose->weights[ch.node];
          if (s.components == w.size()) {
            if (!w.empty()) sample(s, t, false, w.data());
          } else if (s.components > 0) {
            scratch.resize(s.components);
            sample(s, t, false, scratch.data());
            std::copy_n(scratch.begin(), std::min(w.size(), scratch.size()), w.begin());
          }
          break;
        }
      }
    }
  }
  update_world(model, pose);
}

void update_world(const Model& model, Pose* pose) {
  const size_t n = model.nodes.size();
  pose->world.assign(n, Mat4f{});
  // Depth-first up the parent links: a node is done once its parent is, so
  // the order of the node array does not matter. A parent link that points
  // outside the model, or into a cycle (never from the loader), makes the
  // node a root.
  enum : uint8_t { kUnvisited, kOnStack, kDone };
  std::vector<uint8_t> state(n, kUnvisited);
  std::vector<size_t> stack;
  for (size_t start = 0; start < n; ++start) {
    if (state[start] == kDone) continue;
    stack.push_back(start);
    state[start] = kOnStack;
    while (!stack.empty()) {
      const size_t i = stack.back();
      const int32_t parent = model.nodes[i].parent;
      const bool root = parent < 0 || size_t(parent) >= n || state[size_t(parent)] == kOnStack;
      if (!root && state[size_t(parent)] == kUnvisited) {
        stack.push_back(size_t(parent));
        state[size_t(parent)] = kOnStack;
        continue;
      }
      const Mat4f local = local_matrix(model, *pose, i);
      pose->world[i] = root ? local : pose->world[size_t(parent)] * local;
      state[i] = kDone;
      stack.pop_back();
    }
  }
}

std::vector<Mat4f> joint_matrices(const Model& model, uint32_t skin, const Pose& pose) {
  if (skin >= model.skins.size()) return {};
  const Skin& s = model.skins[skin];
  std::vector<Mat4f> out(s.joints.size());
  for (size_t i = 0; i < s.joints.size(); ++i) {
    const uint32_t j = s.joints[i];
    const Mat4f world = j < pose.world.size() ? pose.world[j] : Mat4f{};
    out[i] = i < s.inverse_bind.size() ? world * s.inverse_bind[i] : world;
  }
  return out;
}

bool scene_bounds(const Model& model, uint32_t scene, const Pose& pose, Vec3f* min, Vec3f* max) {
  if (scene >= model.scenes.size()) return false;
  const size_t n = model.nodes.size();
  constexpr float kInf = std::numeric_limits<float>::infinity();
  Vec3f lo{kInf, kInf, kInf}, hi{-kInf, -kInf, -kInf};
  bool any = false;
  auto add = [&](Vec3f p) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return;
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    any = true;
  };

  // Joint matrices per skin, made when a node first needs them.
  std::vector<std::vector<Mat4f>> joints(model.skins.size());
  std::vector<bool> joints_made(model.skins.size(), false);
  std::vector<bool> visited(n, false);  // a node reached twice (not a forest) counts once
  std::vector<uint32_t> stack;
  for (uint32_t root : model.scenes[scene].nodes) {
    if (root >= n || visited[root]) continue;
    visited[root] = true;
    stack.push_back(root);
    while (!stack.empty()) {
      const uint32_t i = stack.back();
      stack.pop_back();
      const Node& node = model.nodes[i];
      for (uint32_t child : node.children) {
        if (child < n && !visited[child]) {
          visited[child] = true;
          stack.push_back(child);
        }
      }
      const Mesh* mesh = mesh_of(model, node);
      if (!mesh) continue;
      const Mat4f world = i < pose.world.size() ? pose.world[i] : Mat4f{};
      const float* weights = i < pose.weights.size() ? pose.weights[i].data() : nullptr;
      const size_t weight_count = i < pose.weights.size() ? pose.weights[i].size() : 0;
      const std::vector<Mat4f>* skin = nullptr;
      if (node.skin >= 0 && size_t(node.skin) < model.skins.size()) {
        const size_t k = size_t(node.skin);
        if (!joints_made[k]) {
          joints[k] = joint_matrices(model, uint32_t(k), pose);
          joints_made[k] = true;
        }
        skin = &joints[k];
      }
      for (const Primitive& prim : mesh->primitives) {
        const size_t count = std::min<size_t>(prim.vertex_count, prim.positions.size());
        // Influence sets usable for every vertex; a mesh without any is
        // drawn unskinned, by its node's matrix.
        size_t sets = 0;
        if (skin) {
          while (sets < prim.joints.size() && sets < prim.weights.size() &&
                 prim.joints[sets].size() >= count && prim.weights[sets].size() >= count)
            ++sets;
        }
        for (size_t v = 0; v < count; ++v) {
          Vec3f p = prim.positions[v];
          for (size_t m = 0; m < prim.targets.size() && m < weight_count; ++m) {
            const std::vector<Vec3f>& d = prim.targets[m].positions;
            if (v < d.size()) p = p + d[v] * weights[m];
          }
          if (sets == 0) {
            add(transform_point(world, p));
            continue;
          }
          // Linear blend skinning, as the vertex stage does it: the sum of
          // each influence's joint matrix times p, by its weight.
          Vec3f q{0, 0, 0};
          for (size_t set = 0; set < sets; ++set) {
            const std::array<uint16_t, 4>& jv = prim.joints[set][v];
            const Vec4f& wv = prim.weights[set][v];
            const float w4[4] = {wv.x, wv.y, wv.z, wv.w};
            for (int k = 0; k < 4; ++k) {
              if (w4[k] == 0.0f || jv[k] >= skin->size()) continue;
              q = q + transform_point((*skin)[jv[k]], p) * w4[k];
            }
          }
          add(q);
        }
      }
    }
  }
  if (!any) return false;
  *min = lo;
  *max = hi;
  return true;
}

}  // namespace tessera::scene
