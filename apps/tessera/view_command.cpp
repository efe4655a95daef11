// `tessera view [FILE]`: a scene in a window, rendered continuously. Two
// threads and two images: the render thread drives the Device (and its
// workers) and renders each frame into the back image, draws the overlay
// on it and swaps it with the front one; the main thread takes the
// window's events to ViewerControls and presents the front image, so the
// window shows one whole frame while the next is made.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "cli_options.hpp"
#include "filter_names.hpp"
#include "scene_setup.hpp"
#include "tessera/device.hpp"
#include "tessera/image.hpp"
#include "tessera/scene_render.hpp"
#include "tessera/window.hpp"
#include "viewer_controls.hpp"
#include "viewer_overlay.hpp"

namespace tessera::app {

using namespace tessera::viewer;

namespace {

// What the command line asked for.
struct ViewRequest {
  SceneSetup setup = default_scene_setup();
  std::string path;  // empty: the built-in scene
  uint32_t max_frames = 0;
  bool no_overlay = false;
  std::string screenshot_pattern = "tessera_view_####.png";
};

// The next free name of PATTERN's run of # numbered from 1 (no run: the
// pattern itself).
std::string next_screenshot_path(const std::string& pattern) {
  const size_t hash = pattern.find('#');
  if (hash == std::string::npos) return pattern;
  size_t n = 0;
  while (hash + n < pattern.size() && pattern[hash + n] == '#') ++n;
  for (uint32_t i = 1;; ++i) {
    std::string num = std::to_string(i);
    if (num.size() < n) num.insert(0, n - num.size(), '0');
    std::string path = pattern.substr(0, hash) + num + pattern.substr(hash + n);
    std::error_code ec;
    if (!std::filesystem::exists(path, ec) || i == 0xffffffffu) return path;
  }
}

// The `tessera render` line a screenshot prints starts with the file and
// the options given that the viewer does not change live (those it writes
// itself; threads and SIMD target do not change the image).
std::string render_line(const CLI::App& cmd, const std::string& path) {
  static const char* const kLive[] = {"--size",  "--orbit",     "--target", "--camera",   "--filter",
                                      "--shading", "--msaa",    "--wireframe", "--affine", "--time",
                                      "--animation", "--threads", "--simd"};
  std::string line = "tessera render" + (path.empty() ? std::string() : " " + path);
  for (const CLI::Option* o : cmd.get_options()) {
    const std::string name = o->get_name();
    if (o->get_group() != kSceneOptionsGroup || o->count() == 0 ||
        std::find(std::begin(kLive), std::end(kLive), name) != std::end(kLive))
      continue;
    line += " " + name;
    if (o->get_expected_min() > 0) line += " " + o->results().back();
  }
  return line;
}

// What the two threads share, under `mutex`.
struct Shared {
  std::mutex mutex;
  // The main thread's: the controls as the events left them.
  ViewerControls controls;
  uint64_t screenshots_asked = 0;
  bool quit = false;
  // The render thread's: the front image and whether it is new.
  Image front;
  bool fresh = false;
  uint64_t frames = 0;  // rendered and swapped
  std::string fatal;    // a render error that ends the viewer
};

struct ViewContext {
  Device* device;
  scene::SceneRenderer* renderer;
  const scene::Model* model;
  scene::RenderOptions base_options;
  scene::FrameOptions base_frame;
  std::string scene_name;
  std::string render_line;  // "tessera render FILE" and the options passed on
  std::string screenshot_pattern;
  ViewerSettings initial;  // what the renderer was made with
  Window* window;
};

void render_loop(Shared& sh, const ViewContext& ctx) {
  using Clock = std::chrono::steady_clock;
  scene::SceneRenderer& renderer = *ctx.renderer;
  Device& device = *ctx.device;
  Image back;
  OverlayInfo info;
  info.scene = ctx.scene_name;
  info.threads = device.thread_count();
  info.simd = device.simd_target();
  const scene::Model& model = *ctx.model;
  const int32_t animation = ctx.base_frame.animation;
  info.animated = animation >= 0 && size_t(animation) < model.animations.size();
  const float anim_start = info.animated ? model.animations[size_t(animation)].start : 0.0f;
  const float anim_length = info.animated ? model.animations[size_t(animation)].end - anim_start : 0.0f;
  // The animation's clock: it runs while not paused, from --time, and
  // wraps around the animation's length.
  double clock = double(ctx.base_frame.time);
  Clock::time_point last = Clock::now(), fps_since = last;
  uint32_t fps_frames = 0;
  uint64_t screenshots_done = 0;
  ViewerSettings applied = ctx.initial;
  for (;;) {
    std::unique_lock lock(sh.mutex);
    if (sh.quit) return;
    ViewerControls controls = sh.controls;
    const uint64_t screenshots_asked = sh.screenshots_asked;
    lock.unlock();
    ViewerSettings settings = controls.settings();
    if (settings != applied) {
      if (Status s = renderer.configure(controls.render_options(ctx.base_options)); !s) {
        // Refused (too many samples for the memory, say): the controls go
        // back to what is drawn, so the overlay and screenshots say true.
        info.message = "cannot apply that: " + s.error().message;
        std::lock_guard refused(sh.mutex);
        sh.controls.set_settings(applied);
        controls = sh.controls;
        settings = applied;
      }
      applied = settings;
    }
    const Clock::time_point now = Clock::now();
    if (!settings.paused) clock += std::chrono::duration<double>(now - last).count();
    last = now;
    scene::FrameOptions frame = controls.frame_options(ctx.base_frame);
    if (info.animated) {
      double t = clock - double(anim_start);
      if (anim_length > 0.0f) t -= double(anim_length) * std::floor(t / double(anim_length));
      // The camera's target and distance are the controls', so it stays
      // put; its near and far planes follow the pose, as `tessera render
      // --time` frames it.
      frame.time = float(double(anim_start) + t);
    }

    device.reset_stats();
    const Clock::time_point t0 = Clock::now();
    Status s = renderer.render(frame);
    if (s) s = renderer.read_image(&back);
    const Clock::time_point t1 = Clock::now();
    if (!s) {
      std::lock_guard failed(sh.mutex);
      sh.fatal = s.error().message;
      ctx.window->wake();
      return;
    }
    info.frame_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    info.stats = device.stats();
    info.triangles = renderer.triangles();
    info.settings = settings;
    info.time = frame.time;

    if (screenshots_asked > screenshots_done) {
      // What the window shows: the frame, with the overlay when it is on.
      Image shot = back;
      if (settings.overlay) draw_overlay(shot, info);
      const std::string path = next_screenshot_path(ctx.screenshot_pattern);
      if (Status w = save_png(shot, path); !w) {
        info.message = "screenshot failed: " + w.error().message;
        std::fprintf(stderr, "tessera: %s\n", info.message.c_str());
      } else {
        std::string line = ctx.render_line + " " + controls.render_arguments();
        if (info.animated) {
          char buf[96];
          std::snprintf(buf, sizeof buf, " --animation %d --time %.9g", animation, double(frame.time));
          line += buf;
        }
        std::printf("wrote %s (%ux%u); the same frame: %s\n", path.c_str(), back.width, back.height, line.c_str());
        std::fflush(stdout);
        info.message = "wrote " + path;
      }
      screenshots_done = screenshots_asked;
    }
    if (settings.overlay) draw_overlay(back, info);

    ++fps_frames;
    const double since = std::chrono::duration<double>(t1 - fps_since).count();
    if (since >= 0.5) {
      info.fps = fps_frames / since;
      fps_frames = 0;
      fps_since = t1;
    }
    {
      std::lock_guard swapping(sh.mutex);
      std::swap(sh.front, back);
      sh.fresh = true;
      ++sh.frames;
    }
    ctx.window->wake();
  }
}

int view(ViewRequest& request, const std::string& render_line) {
  SceneSetup& setup = request.setup;
  const std::string& path = request.path;
  const uint64_t max_frames = request.max_frames;
  const bool overlay = !request.no_overlay;
  const std::string& screenshot_pattern = request.screenshot_pattern;
  scene::Model model;
  scene::Environment environment;
  load_scene_setup(path, &setup, &model, &environment);

  auto window = Window::open({.title = "tessera view: " + (path.empty() ? std::string("built-in scene")
                                                                        : std::filesystem::path(path).filename().string()),
                              .width = setup.options.width,
                              .height = setup.options.height});
  if (!window) fail(window.error().message + "; 'tessera render' makes images without one");
  auto device = Device::create(setup.device);
  if (!device) fail(device.error().message);
  auto renderer = scene::SceneRenderer::create(*device, model, setup.options);
  if (!renderer) fail(renderer.error().message);

  // Where the reset key returns: the command line's camera, its distance
  // and target filled in as the first frame would frame them.
  scene::FrameOptions framing = setup.frame;
  framing.camera = -1;
  auto framed = renderer->frame_camera(framing);
  if (!framed) fail(framed.error().message);
  OrbitCamera home{.yaw = setup.frame.yaw,
                   .pitch = std::clamp(setup.frame.pitch, -89.0f, 89.0f),
                   .distance = framed->distance,
                   .target = framed->center,
                   .file_camera = setup.frame.camera};
  if (setup.frame.camera >= 0) {
    // Orbiting from a file's camera starts from its direction.
    auto cam = renderer->frame_camera(setup.frame);
    if (!cam) fail(cam.error().message);
    const Vec3f back = normalize(cam->eye - cam->center);
    home.yaw = float(std::atan2(double(back.x), double(back.z)) * 180.0 / 3.14159265358979323846);
    home.pitch = std::clamp(float(std::asin(std::clamp(double(back.y), -1.0, 1.0)) * 180.0 / 3.14159265358979323846),
                            -89.0f, 89.0f);
  }
  ViewerSettings settings{.samples = setup.options.samples,
                          .wireframe = setup.options.wireframe,
                          .affine = setup.options.affine,
                          .overlay = overlay,
                          .width = setup.options.width,
                          .height = setup.options.height};
  if (setup.options.override_filter)
    for (uint32_t f = 1; f < kFilterNames.size(); ++f) {
      SamplerDesc s;
      if (sampler_for_filter(kFilterNames[f], &s) && s.mag_filter == setup.options.filter.mag_filter &&
          s.mipmap_mode == setup.options.filter.mipmap_mode && s.max_anisotropy == setup.options.filter.max_anisotropy)
        settings.filter = f;
    }
  for (uint32_t k = 0; k < kShadingCycle.size(); ++k)
    if (setup.shading_given && kShadingCycle[k] == setup.options.shading) settings.shading = k;

  Shared shared{.controls = ViewerControls(home, settings)};
  ViewContext ctx{.device = &*device,
                  .renderer = &*renderer,
                  .model = &model,
                  .base_options = setup.options,
                  .base_frame = setup.frame,
                  .scene_name = path.empty() ? "built-in scene" : std::filesystem::path(path).filename().string(),
                  .render_line = render_line,
                  .screenshot_pattern = screenshot_pattern,
                  .initial = settings,
                  .window = &*window};
  std::thread render_thread([&] { render_loop(shared, ctx); });

  using Clock = std::chrono::steady_clock;
  // The rate --frames reports: from the first frame shown to the last.
  Clock::time_point first_shown{};
  uint64_t presented = 0;
  std::string fatal;
  for (bool quit = false; !quit;) {
    InputEvent e;
    if (window->wait(&e, 250)) {
      std::lock_guard lock(shared.mutex);
      do {
        const ViewerCommand c = shared.controls.handle(e);
        if (c == ViewerCommand::kScreenshot) ++shared.screenshots_asked;
        if (c == ViewerCommand::kQuit) quit = true;
      } while (window->poll(&e));
    }
    std::lock_guard lock(shared.mutex);
    if (!shared.fatal.empty()) {
      fatal = shared.fatal;
      quit = true;
    } else if (shared.fresh) {
      if (Status s = window->present(shared.front); !s) {
        fatal = s.error().message;
        quit = true;
      }
      shared.fresh = false;
      if (presented++ == 0) {
        first_shown = Clock::now();
        std::printf("showing %s; H hides the overlay, P writes a screenshot, Q quits\n", ctx.scene_name.c_str());
        std::fflush(stdout);
      }
      if (max_frames > 0 && presented >= max_frames) quit = true;
    }
    if (quit) shared.quit = true;
  }
  render_thread.join();
  if (!fatal.empty()) fail(fatal);
  if (max_frames > 0) {
    // The first frame's wait (and the window's appearing) left out.
    const double seconds = std::chrono::duration<double>(Clock::now() - first_shown).count();
    const double fps = presented > 1 && seconds > 0.0 ? double(presented - 1) / seconds : 0.0;
    std::printf("%llu frames shown, %.2f frames per second after the first (%ux%u, %u threads, %s)\n",
                (unsigned long long)presented, fps, shared.controls.settings().width,
                shared.controls.settings().height, device->thread_count(), to_string(device->simd_target()));
  }
  return 0;
}

}  // namespace

Command add_view_command(CLI::App& app) {
  auto request = std::make_shared<ViewRequest>();
  request->setup.options.width = 1280;
  request->setup.options.height = 720;
  CLI::App* cmd = app.add_subcommand("view", "show a glTF or OBJ file, or the built-in scene, in a window");
  cmd->footer(
      "Shows a glTF 2.0 or OBJ scene (without FILE, the built-in scene) in a window,\n"
      "rendered continuously; animations play. Needs a display (X11 or Wayland), not\n"
      "a GPU: frames are presented through the window system's software framebuffer.\n"
      "The frame follows the window's size as it is resized (--size: its first).\n"
      "\n"
      "mouse: left drag orbits, right or middle drag (or shift+left) pans, the wheel\n"
      "zooms. keys: arrows orbit, shift+arrows pan, +/- or PageUp/PageDown zoom,\n"
      "R or Home resets the camera; F cycles the texture filter (the file's, nearest,\n"
      "bilinear, trilinear, aniso 2x to 16x; shift+F back), S the shading model, M\n"
      "MSAA (1, 2, 4, 8x); W toggles the wireframe overlay, A affine texturing, H or\n"
      "F1 the statistics overlay, space pauses the animation; P or F12 writes a\n"
      "screenshot; Q or Escape quits.");
  cmd->add_option("FILE", request->path, "the scene (default: the built-in scene)")->type_name("");
  add_checked<uint32_t>(*cmd, "--frames", "N", "quit after N frames and print the frames per second",
                        "a number of frames", whole(1, 1u << 30), &request->max_frames);
  add_checked<std::string>(
      *cmd, "--screenshot", "PATTERN",
      "screenshot files; a run of # becomes the next free\nnumber (default: tessera_view_####.png)",
      "a file name pattern", [](const std::string& v, std::string* out) { return !v.empty() && (*out = v, true); },
      &request->screenshot_pattern);
  cmd->add_flag("--no-overlay", request->no_overlay, "start with the overlay hidden");
  add_scene_options(*cmd, &request->setup);
  return [request, cmd] {
    refuse_extras(*cmd, "tessera view --help");
    note_given_options(*cmd, &request->setup);
    return view(*request, render_line(*cmd, request->path));
  };
}

}  // namespace tessera::app
