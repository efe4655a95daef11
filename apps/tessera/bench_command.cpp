// `tessera bench`: times the reference benchmark scenes (bench/scenes): 2
// warm-up frames, then at least --frames frames and --min-seconds seconds;
// prints each scene's median time per frame and its rate, as a table, as
// the CSV that bench/compare_llvmpipe.py reads or as JSON; --list says
// which scenes exist and whether each is available.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "bench_scenes.hpp"
#include "cli_options.hpp"
#include "tessera/device.hpp"
#include "tessera/image.hpp"

namespace tessera::app {

namespace {

struct BenchRequest {
  std::vector<std::string> names;  // empty: every available scene
  DeviceDesc device;
  uint32_t frames = 10;
  double min_seconds = 1.0;
  std::string png_dir;
  std::string models_dir = bench::default_models_dir();
  bool csv = false, json = false, list = false;
};

// One scene's result, for --json.
struct Timing {
  std::string scene;
  bool available = true;
  std::string missing;  // what an unavailable scene waits for
  double ms_per_frame = 0, rate = 0;
  const char* unit = "";
  size_t frames = 0;
};

// A name or message as a JSON string (they hold no control characters).
std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

void print_json(const std::vector<Timing>& timings, uint32_t threads) {
  std::printf("{\"threads\": %u, \"scenes\": [", threads);
  for (size_t i = 0; i < timings.size(); ++i) {
    const Timing& t = timings[i];
    std::printf("%s\n  {\"scene\": %s, \"available\": %s", i ? "," : "", json_string(t.scene).c_str(),
                t.available ? "true" : "false");
    if (t.available)
      std::printf(", \"ms_per_frame\": %.3f, \"rate\": %.2f, \"unit\": %s, \"frames\": %zu}", t.ms_per_frame,
                  t.rate, json_string(t.unit).c_str(), t.frames);
    else
      std::printf(", \"needs\": %s}", json_string(t.missing).c_str());
  }
  std::printf("\n]}\n");
}

const char* unit_name(bench::RateUnit u) {
  switch (u) {
    case bench::RateUnit::kMpixels: return "Mpixels/s";
    case bench::RateUnit::kMtriangles: return "Mtriangles/s";
    case bench::RateUnit::kFrames: return "frames/s";
  }
  return "";
}

const bench::BenchSceneInfo* find_scene(const std::string& name) {
  const auto& all = bench::bench_scenes();
  auto it = std::find_if(all.begin(), all.end(), [&](const auto& s) { return name == s.name; });
  return it == all.end() ? nullptr : &*it;
}

// Times one available scene and prints its line (or lines; none for
// --json, which prints every scene's timing at the end).
Timing time_scene(Device& device, const bench::BenchSceneInfo& info, const BenchRequest& request) {
  const std::string n = info.name;
  auto scene = bench::make_bench_scene(n, request.models_dir);
  if (Status s = scene->prepare(device); !s) fail(n + ": " + s.error().message);
  for (int w = 0; w < 2; ++w)
    if (Status s = scene->frame(device); !s) fail(n + ": " + s.error().message);
  std::vector<double> times;
  FrameStats stats;
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    device.reset_stats();
    const auto t0 = std::chrono::steady_clock::now();
    if (Status s = scene->frame(device); !s) fail(n + ": " + s.error().message);
    const auto t1 = std::chrono::steady_clock::now();
    times.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    stats = device.stats();
    if (times.size() >= request.frames && std::chrono::duration<double>(t1 - start).count() >= request.min_seconds)
      break;
  }
  std::sort(times.begin(), times.end());
  const double ms = times.size() % 2 ? times[times.size() / 2]
                                     : 0.5 * (times[times.size() / 2 - 1] + times[times.size() / 2]);
  double rate = 1000.0 / ms;  // frames/s
  if (info.unit == bench::RateUnit::kMpixels) rate = double(stats.pixels_written) / (ms * 1000.0);
  if (info.unit == bench::RateUnit::kMtriangles) rate = info.work_per_frame / (ms * 1000.0);
  if (request.csv) {
    std::printf("%s,%u,%.3f,%.2f,%s\n", info.name, device.thread_count(), ms, rate, unit_name(info.unit));
  } else if (!request.json) {
    std::printf("%-18s %u thr  %9.3f ms/frame  %10.2f %-12s (%zu frames)\n", info.name, device.thread_count(), ms,
                rate, unit_name(info.unit), times.size());
    std::printf("  primitives in %llu, culled %llu, clipped %llu; fragments shaded %llu, depth-rejected early %llu;\n"
                "  texels fetched %llu; pixels written %llu; front end %.2f ms, back end %.2f ms\n",
                (unsigned long long)stats.primitives_in, (unsigned long long)stats.primitives_culled,
                (unsigned long long)stats.primitives_clipped, (unsigned long long)stats.fragments_shaded,
                (unsigned long long)stats.fragments_depth_rejected, (unsigned long long)stats.texels_fetched,
                (unsigned long long)stats.pixels_written, stats.front_end_ms, stats.back_end_ms);
  }
  std::fflush(stdout);
  if (!request.png_dir.empty()) {
    auto image = scene->image(device);
    if (!image) fail(n + ": " + image.error().message);
    const std::string path = request.png_dir + "/" + n + ".png";
    if (Status s = save_png(*image, path); !s) fail(s.error().message);
  }
  return {.scene = n, .ms_per_frame = ms, .rate = rate, .unit = unit_name(info.unit), .frames = times.size()};
}

int run_bench(BenchRequest& request) {
  if (request.list) {
    for (const auto& s : bench::bench_scenes())
      std::printf("%-20s %s\n", s.name,
                  s.available ? "available" : (std::string("unavailable: needs ") + s.missing).c_str());
    return 0;
  }
  std::vector<std::string>& names = request.names;
  if (names.empty()) {
    for (const auto& s : bench::bench_scenes())
      if (s.available) names.push_back(s.name);
  }
  for (const auto& n : names) {
    if (find_scene(n) == nullptr) {
      std::string known;
      for (const auto& s : bench::bench_scenes()) known += std::string(known.empty() ? "" : ", ") + s.name;
      fail("unknown scene '" + n + "'; the scenes are: " + known);
    }
  }
  if (!request.png_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(request.png_dir, ec);
    if (ec) fail("cannot create --png-dir " + request.png_dir + ": " + ec.message());
  }
  auto device = Device::create(request.device);
  if (!device) fail(device.error().message);
  if (request.csv) std::printf("scene,threads,ms_per_frame,rate,unit\n");
  std::vector<Timing> timings;
  for (const auto& n : names) {
    const bench::BenchSceneInfo& info = *find_scene(n);
    if (info.available) {
      timings.push_back(time_scene(*device, info, request));
    } else if (request.json) {
      timings.push_back({.scene = n, .available = false, .missing = info.missing});
    } else if (request.csv) {
      std::printf("%s,%u,unavailable,,\n", info.name, device->thread_count());
    } else {
      std::printf("%-20s unavailable: needs %s\n", info.name, info.missing);
    }
  }
  if (request.json) print_json(timings, device->thread_count());
  return 0;
}

// --scene's value: names split at commas, empty ones dropped.
bool parse_scene_list(const std::string& v, std::vector<std::string>* out) {
  for (const std::string& n : split_commas(v))
    if (!n.empty()) out->push_back(n);
  return true;
}

}  // namespace

Command add_bench_command(CLI::App& app) {
  auto request = std::make_shared<BenchRequest>();
  CLI::App* cmd = app.add_subcommand("bench", "time the reference benchmark scenes (fill rate, triangle rate)");
  cmd->footer(
      "Renders the reference scenes (defined exactly so other renderers can draw the\n"
      "same frames): 2 warm-up frames, then at least --frames frames and --min-seconds\n"
      "seconds; prints the median time per frame and the rate: Mpixels/s for fill\n"
      "scenes, Mtriangles/s for many_tris, frames/s for the others. The scene_*\n"
      "scenes render glTF models and the built-in scene as `tessera render` does,\n"
      "at 1 and 4 samples (loading is not timed).");
  add_checked<std::vector<std::string>>(
      *cmd, "--scene", "NAME[,NAME...]", "the scenes to time (default: every available one)", "scene names",
      parse_scene_list, [request](const std::vector<std::string>& v) { request->names = v; })
      // Every --scene counts: their lists joined.
      ->multi_option_policy(CLI::MultiOptionPolicy::Join)
      ->delimiter(',');
  add_device_options(*cmd, &request->device, true);
  add_checked<uint32_t>(*cmd, "--frames", "N", "timed frames at least (default: 10)",
                        "a whole number from 1 to 1000000", whole(1, 1000000), &request->frames);
  add_checked<double>(
      *cmd, "--min-seconds", "S", "timed seconds at least (default: 1)", "a number of seconds from 0 to 3600",
      [](const std::string& v, double* out) {
        char* end = nullptr;
        const double s = std::strtod(v.c_str(), &end);
        if (v.empty() || *end != '\0' || !(s >= 0 && s <= 3600)) return false;
        return *out = s, true;
      },
      &request->min_seconds);
  add_checked<std::string>(
      *cmd, "--png-dir", "DIR", "write each scene's last frame to DIR/<scene>.png", "a directory",
      [](const std::string& v, std::string* out) { return *out = v, true; }, &request->png_dir);
  add_checked<std::string>(
      *cmd, "--models", "DIR",
      "where the scene_* scenes read the glTF sample models (default: the source tree's tests/assets/gltf)",
      "a directory", [](const std::string& v, std::string* out) { return *out = v, true; }, &request->models_dir);
  CLI::Option* csv = cmd->add_flag("--csv", request->csv, "print scene,threads,ms_per_frame,rate,unit only");
  cmd->add_flag("--json", request->json,
                "print only a JSON object: the threads, and per scene its\n"
                "name, ms_per_frame, rate, unit and frames timed")
      ->excludes(csv);
  cmd->add_flag("--list", request->list, "list the scenes and whether each is available");
  return [request, cmd] {
    refuse_extras(*cmd, "tessera bench --help");
    return run_bench(*request);
  };
}

}  // namespace tessera::app
