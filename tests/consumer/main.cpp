// Renders a full-screen quad with the consumer's own shader and checks the
// pixels it must produce; exits non-zero (with a message) on any mismatch.
#include <cstdio>
#include <cstring>
#include <vector>

#include <tessera/tessera.hpp>

#include "gradient_shader.hpp"

int main(int argc, char** argv) {
  const char* out_png = argc > 1 ? argv[1] : nullptr;
  auto device = tessera::Device::create({.threads = 2});
  if (!device) {
    std::fprintf(stderr, "consumer: %s\n", device.error().message.c_str());
    return 1;
  }
  constexpr uint32_t kW = 64, kH = 32;
  auto target = device->create_texture({.width = kW, .height = kH, .format = tessera::Format::kRGBA8_UNORM});
  auto pipe = device->create_pipeline(consumer::Gradient_program(), {.topology = tessera::Topology::kTriangleStrip});
  // pos.xy, colour.rgb: red on the left, green on the right.
  const float vertices[] = {-1, -1, 1, 0, 0, 1, -1, 0, 1, 0, -1, 1, 1, 0, 0, 1, 1, 0, 1, 0};
  auto vb = device->create_buffer({std::as_bytes(std::span(vertices))});
  if (!target || !pipe || !vb) {
    std::fprintf(stderr, "consumer: resource creation failed\n");
    return 1;
  }
  const consumer::GradientUniforms u{{1.0f, 1.0f, 1.0f, 1.0f}, 8.0f};
  tessera::PassDesc pass;
  pass.color[0] = {.texture = *target};
  tessera::DrawDesc draw;
  draw.vertex_buffers[0] = {*vb, 0};
  draw.count = 4;
  draw.uniforms = tessera::as_bytes(u);
  if (!device->begin_pass(pass) || !device->draw(*pipe, draw) || !device->end_pass()) {
    std::fprintf(stderr, "consumer: rendering failed\n");
    return 1;
  }
  auto image = device->read_image(*target);
  if (!image) return 1;
  if (out_png && !tessera::save_png(*image, out_png)) return 1;
  // Pixel x has centre x + 0.5: red falls from 1 to 0 across the width,
  // green rises, and every other run of 4 columns is darkened to a quarter.
  int bad = 0;
  for (uint32_t y = 0; y < kH; ++y) {
    for (uint32_t x = 0; x < kW; ++x) {
      const float t = (float(x) + 0.5f) / float(kW);
      const float k = (x % 8) < 4 ? 1.0f : 0.25f;
      const int r = int((1.0f - t) * k * 255.0f + 0.5f), g = int(t * k * 255.0f + 0.5f);
      const uint8_t* p = image->row(y) + 4 * x;
      if (std::abs(p[0] - r) > 1 || std::abs(p[1] - g) > 1 || p[2] != 0 || p[3] != 255) {
        if (bad++ < 5)
          std::fprintf(stderr, "consumer: pixel (%u, %u) is %d %d %d %d, expected %d %d 0 255\n", x, y, p[0], p[1],
                       p[2], p[3], r, g);
      }
    }
  }
  if (bad) {
    std::fprintf(stderr, "consumer: %d pixels wrong\n", bad);
    return 1;
  }
  std::printf("consumer: %ux%u image correct (%s)\n", kW, kH, tessera::to_string(device->simd_target()));
  return 0;
}
