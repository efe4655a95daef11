// What the draw tests share: exact RGBA8 colours, pixel rectangles drawn
// as triangle lists, quads and strips whose coverage is exactly the
// rectangle (the top-left rule), pixels_are (each pixel the colour of the
// last rectangle holding it) and the Draw fixture, a device with helpers
// that fail the test on any error. Included by draw_*_test.cpp.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <sstream>
#include <utility>
#include <vector>

#include "support/render_helpers.hpp"
#include "support/test_shaders.hpp"

namespace tessera::test {

inline constexpr uint32_t kW = 32, kH = 32;
inline constexpr uint32_t kRestart32 = 0xFFFFFFFFu;

using Rgba = std::array<uint8_t, 4>;
inline constexpr Rgba kRed{255, 0, 0, 255}, kGreen{0, 255, 0, 255}, kBlue{0, 0, 255, 255};
inline constexpr Rgba kYellow{255, 255, 0, 255}, kCyan{0, 255, 255, 255}, kMagenta{255, 0, 255, 255};

inline uint32_t pack(Rgba c) {
  return uint32_t(c[0]) | uint32_t(c[1]) << 8 | uint32_t(c[2]) << 16 | uint32_t(c[3]) << 24;
}

// Pixel rectangle [x0, x1) x [y0, y1). Drawn as triangles with integer
// corners, it covers exactly those pixels: the top-left rule gives the
// shared diagonal's pixels to one triangle only.
struct Rect {
  int x0, y0, x1, y1;
  bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
};

inline void push_vertex(std::vector<float>& out, float x, float y, Rgba c, float z = 0.0f) {
  out.insert(out.end(), {x, y, z, 1.0f, c[0] / 255.0f, c[1] / 255.0f, c[2] / 255.0f, c[3] / 255.0f});
}

// Two counter-clockwise (front by default) triangles, 6 vertices.
inline void push_rect_list(std::vector<float>& out, Rect r, Rgba c, float z = 0.0f) {
  const float x0 = float(r.x0), y0 = float(r.y0), x1 = float(r.x1), y1 = float(r.y1);
  push_vertex(out, x0, y0, c, z), push_vertex(out, x0, y1, c, z), push_vertex(out, x1, y1, c, z);
  push_vertex(out, x0, y0, c, z), push_vertex(out, x1, y1, c, z), push_vertex(out, x1, y0, c, z);
}

// Four corners in perimeter order, for indices (0, 1, 2, 0, 2, 3) or a fan.
inline void push_rect_quad(std::vector<float>& out, Rect r, Rgba c) {
  const float x0 = float(r.x0), y0 = float(r.y0), x1 = float(r.x1), y1 = float(r.y1);
  push_vertex(out, x0, y0, c), push_vertex(out, x0, y1, c), push_vertex(out, x1, y1, c),
      push_vertex(out, x1, y0, c);
}

// Four corners in strip order (a zigzag).
inline void push_rect_strip(std::vector<float>& out, Rect r, Rgba c) {
  const float x0 = float(r.x0), y0 = float(r.y0), x1 = float(r.x1), y1 = float(r.y1);
  push_vertex(out, x0, y0, c), push_vertex(out, x0, y1, c), push_vertex(out, x1, y0, c),
      push_vertex(out, x1, y1, c);
}

const std::vector<uint32_t> kQuadIndices = {0, 1, 2, 0, 2, 3};

struct Expect {
  Rect rect;
  Rgba colour;
};

// Each pixel of an RGBA8 read-back is the colour of the last listed rect
// containing it, else `background`.
inline ::testing::AssertionResult pixels_are(const std::vector<std::byte>& px, uint32_t w, uint32_t h,
                                             const std::vector<Expect>& rects, Rgba background = {0, 0, 0, 0}) {
  if (px.size() != size_t(w) * h * 4)
    return ::testing::AssertionFailure() << "no image (" << px.size() << " bytes)";
  std::ostringstream bad;
  int mismatches = 0;
  for (uint32_t y = 0; y < h; ++y) {
    for (uint32_t x = 0; x < w; ++x) {
      uint32_t want = pack(background);
      for (const Expect& e : rects)
        if (e.rect.contains(int(x), int(y))) want = pack(e.colour);
      const uint32_t got = rgba8_at(px, w, x, y);
      if (got != want && ++mismatches <= 5)
        bad << "\n  (" << x << ", " << y << "): got 0x" << std::hex << got << ", want 0x" << want << std::dec;
    }
  }
  if (mismatches == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << mismatches << " pixels differ" << bad.str();
}

class Draw : public ::testing::Test {
 protected:
  void SetUp() override { make_device({.threads = 2}); }
  void make_device(const DeviceDesc& desc) {
    auto d = Device::create(desc);
    ASSERT_TRUE(d.ok()) << d.error().message;
    dev_.emplace(std::move(*d));
  }
  Device& dev() { return *dev_; }

  template <class T>
  Buffer buffer(const std::vector<T>& data) {
    auto b = dev().create_buffer({std::as_bytes(std::span(data))});
    if (!b) {
      ADD_FAILURE() << "create_buffer: " << b.error().message;
      return {};
    }
    return *b;
  }
  Texture texture(uint32_t w, uint32_t h, Format f) {
    auto t = dev().create_texture({.width = w, .height = h, .format = f});
    if (!t) {
      ADD_FAILURE() << "create_texture: " << t.error().message;
      return {};
    }
    return *t;
  }
  Pipeline pipeline(const Program& program, const PipelineDesc& desc) {
    auto p = dev().create_pipeline(program, desc);
    if (!p) {
      ADD_FAILURE() << "create_pipeline: " << p.error().message;
      return {};
    }
    return *p;
  }
  std::vector<std::byte> read(Texture t, size_t bytes) {
    std::vector<std::byte> out(bytes);
    if (Status s = dev().read_texture(t, out); !s) {
      ADD_FAILURE() << "read_texture: " << s.error().message;
      out.clear();
    }
    return out;
  }
  void check(Status s, const char* what) {
    if (!s) ADD_FAILURE() << what << ": " << s.error().message;
  }

  // One pass: the draws in order, pipelines and buffers made beforehand.
  FrameStats run_pass(const PassDesc& pass, const std::vector<std::pair<Pipeline, DrawDesc>>& draws) {
    dev().reset_stats();
    check(dev().begin_pass(pass), "begin_pass");
    for (const auto& [pipe, desc] : draws) check(dev().draw(pipe, desc), "draw");
    check(dev().end_pass(), "end_pass");
    return dev().stats();
  }

  // A single-draw render through the shared helper.
  Rendered draw(DrawSpec d, TargetSpec t = TargetSpec{.width = kW, .height = kH}) {
    d.uniforms.mvp = window_to_clip(t.width, t.height);
    return render(dev(), t, std::span(&d, 1));
  }

  TestUniforms window_uniforms(uint32_t w = kW, uint32_t h = kH) {
    TestUniforms u;
    u.mvp = window_to_clip(w, h);
    return u;
  }

 private:
  std::optional<Device> dev_;
};

const Rect kA{2, 3, 12, 9}, kB{16, 4, 30, 14}, kC{5, 18, 20, 29};

}  // namespace tessera::test
