// The README's example, built against the installed package by run.sh:
// one triangle through the consumer's Gradient shader into a 256 x 256
// RGBA8 texture, read back and written to a PNG (argv[1], or triangle.png).
// From the first #include to the end, this file is what README.md quotes;
// tests/readme_example_check.sh fails when the two differ.
#include <cstdio>

#include <tessera/tessera.hpp>

#include "gradient_shader.hpp"  // consumer::Gradient_program() and its uniforms

int main(int argc, char** argv) {
  auto device = tessera::Device::create({.threads = 2});
  if (!device) return std::fprintf(stderr, "%s\n", device.error().message.c_str()), 1;
  auto target = device->create_texture(
      {.width = 256, .height = 256, .format = tessera::Format::kRGBA8_UNORM});
  auto pipeline = device->create_pipeline(consumer::Gradient_program(),
                                          {.topology = tessera::Topology::kTriangleList});
  // Per vertex: x, y in clip space, then r, g, b.
  const float vertices[] = {-0.8f, -0.8f, 1, 0, 0, 0.8f, -0.8f, 0, 1, 0, 0, 0.8f, 0, 0, 1};
  auto buffer = device->create_buffer({std::as_bytes(std::span(vertices))});
  if (!target || !pipeline || !buffer) return 1;

  tessera::PassDesc pass;
  pass.color[0] = {.texture = *target, .clear_color = {0, 0, 0, 1}};
  tessera::DrawDesc draw;
  draw.vertex_buffers[0] = {*buffer, 0};
  draw.count = 3;
  const consumer::GradientUniforms uniforms{.tint = {1, 1, 1, 1}, .stripe_width = 16};
  draw.uniforms = tessera::as_bytes(uniforms);
  if (!device->begin_pass(pass) || !device->draw(*pipeline, draw) || !device->end_pass()) return 1;

  auto image = device->read_image(*target);
  if (!image || !tessera::save_png(*image, argc > 1 ? argv[1] : "triangle.png")) return 1;
  const uint8_t* centre = image->row(128) + 4 * 128;
  std::printf("centre pixel: %d %d %d %d\n", centre[0], centre[1], centre[2], centre[3]);
  return 0;
}
