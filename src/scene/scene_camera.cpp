// The camera of a frame (scene_render_state.hpp): the file's camera on its
// node as posed, with the image's aspect; or the framing camera, which
// orbits the scene's bounds (or a target) by yaw and pitch and comes as
// close as shows all of them. Called by SceneRenderer::render and
// frame_camera (scene_render.cpp).
#include <algorithm>
#include <cmath>

#include "scene/scene_render_state.hpp"

namespace tessera::scene {

using detail::error;
using detail::length;
using detail::orthographic;

namespace {

// OpenGL's perspective without a far plane, clip z in [-w, w] as
// perspective() gives it.
Mat4f infinite_perspective(float fovy, float aspect, float near_z) {
  const float f = float(1.0 / tessera::tan(double(fovy) * 0.5));
  Mat4f p;
  p.m[0][0] = f / aspect;
  p.m[1][1] = f;
  p.m[2][2] = -1.0f;
  p.m[2][3] = -1.0f;
  p.m[3][2] = -2.0f * near_z;
  p.m[3][3] = 0.0f;
  return p;
}

}  // namespace

// The world position of the node carrying camera `index` in the scene.
int32_t SceneRenderer::State::camera_node(int32_t index) const {
  std::vector<uint32_t> stack(model->scenes[scene].nodes.rbegin(), model->scenes[scene].nodes.rend());
  while (!stack.empty()) {
    const uint32_t n = stack.back();
    stack.pop_back();
    if (model->nodes[n].camera == index) return int32_t(n);
    for (auto it = model->nodes[n].children.rbegin(); it != model->nodes[n].children.rend(); ++it) stack.push_back(*it);
  }
  return -1;
}

Status SceneRenderer::State::set_camera(const FrameOptions& f, const Pose& pose) {
  const float aspect = float(options.width) / float(options.height);
  if (f.camera >= 0) {
    if (size_t(f.camera) >= model->cameras.size())
      return error(ErrorCode::kInvalidArgument,
                   model->path + ": camera " + std::to_string(f.camera) + " asked for, but the file has " +
                       std::to_string(model->cameras.size()));
    const int32_t node = camera_node(f.camera);
    if (node < 0)
      return error(ErrorCode::kInvalidArgument, model->path + ": camera " + std::to_string(f.camera) +
                                                    " is on no node of scene " + std::to_string(scene));
    const Mat4f& world = pose.world[size_t(node)];
    // The camera looks down its local -Z; its node's scale is ignored.
    const Vec3f eye{world.m[3][0], world.m[3][1], world.m[3][2]};
    const Vec3f fwd = normalize(Vec3f{-world.m[2][0], -world.m[2][1], -world.m[2][2]});
    const Vec3f up = normalize(Vec3f{world.m[1][0], world.m[1][1], world.m[1][2]});
    camera.view = look_at(eye, eye + fwd, up);
    camera.eye = eye;
    camera.center = eye + fwd;
    const Camera& c = model->cameras[size_t(f.camera)];
    if (c.type == Camera::Type::kPerspective) {
      // The image's aspect, not the file's: the picture is not stretched.
      camera.proj = c.zfar > c.znear ? perspective(c.yfov, aspect, c.znear, c.zfar)
                                     : infinite_perspective(c.yfov, aspect, c.znear);
    } else {
      camera.proj = orthographic(c.ymag * aspect, c.ymag, c.znear, c.zfar > c.znear ? c.zfar : c.znear + 1000.0f);
    }
    return {};
  }
  // The framing camera, on the bounds at the framing time (kept while the
  // animation and that time stay: a sequence computes them once).
  const bool animated = f.animation >= 0 && size_t(f.animation) < model->animations.size();
  const int32_t anim = animated ? f.animation : -1;
  const float when = !animated ? 0.0f : std::isnan(f.framing_time) ? f.time : f.framing_time;
  if (!bounds_valid || bounds_animation != anim || !(bounds_time == when)) {
    Pose framing_pose;
    const Pose* bounds_pose = &pose;
    if (animated && !(when == f.time)) {
      framing_pose = rest_pose(*model);
      animate(*model, uint32_t(anim), when, &framing_pose);
      bounds_pose = &framing_pose;
    }
    if (!scene_bounds(*model, scene, *bounds_pose, &bounds_lo, &bounds_hi))
      bounds_lo = {-1, -1, -1}, bounds_hi = {1, 1, 1};
    bounds_valid = true;
    bounds_animation = anim;
    bounds_time = when;
  }
  const Vec3f lo = bounds_lo, hi = bounds_hi;
  const Vec3f mid = (lo + hi) * 0.5f;
  const bool targeted = std::isfinite(f.target.x) && std::isfinite(f.target.y) && std::isfinite(f.target.z);
  const Vec3f c = targeted ? f.target : mid;
  float r = length(hi - lo) * 0.5f;
  if (!(r > 1e-6f)) r = 1.0f;
  const float fovy = radians(45.0f);
  const double t = tessera::tan(double(fovy) * 0.5);
  const double th = t * aspect;
  const float pitch = std::clamp(f.pitch, -89.0f, 89.0f);
  const double yaw_r = radians(f.yaw), pitch_r = radians(pitch);
  const Vec3f dir{float(tessera::cos(pitch_r) * tessera::sin(yaw_r)), float(tessera::sin(pitch_r)),
                  float(tessera::cos(pitch_r) * tessera::cos(yaw_r))};
  double fit = 0.0;
  if (f.framing == Framing::kSphere) {
    fit = double(r) / std::min(t / std::sqrt(1.0 + t * t), th / std::sqrt(1.0 + th * th));
  } else {
    const Vec3f right = normalize(cross(Vec3f{0, 1, 0}, dir));
    const Vec3f up = cross(dir, right);
    fit = double(r) * 1.01;
    for (int k = 0; k < 8; ++k) {
      const Vec3f corner{(k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z};
      const Vec3f p = corner - c;
      const double z = dot(p, dir);
      fit = std::max({fit, z + std::abs(dot(p, right)) / th * 1.05, z + std::abs(dot(p, up)) / t * 1.05});
    }
  }
  const float d = f.distance > 0.0f ? f.distance : float(fit);
  camera.eye = c + dir * d;
  camera.center = c;
  camera.distance = d;
  camera.view = look_at(camera.eye, c, Vec3f{0, 1, 0});
  // Near and far around the bounds as seen from the eye (the distance
  // to their centre is d unless the target moved off it).
  const float dc = targeted ? length(camera.eye - mid) : d;
  const float near_z = std::max(dc - r * 1.5f, d * 0.002f);
  const float far_z = std::max(dc + r * 1.5f, near_z * 2.0f);
  camera.proj = perspective(fovy, aspect, near_z, far_z);
  return {};
}

}  // namespace tessera::scene
