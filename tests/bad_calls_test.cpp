// Invalid calls through the public API (Device, src/device): bad device,
// texture, buffer, pass, viewport and pipeline descriptions, draws past
// their buffers, stale, default and foreign handles, calls out of order.
// Each returns an Error whose code and message name the problem, and the
// device stays usable. CI runs this under AddressSanitizer and UBSan.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <span>
#include <vector>

#include "bad_input.hpp"
#include "support/test_shaders.hpp"

namespace tessera::test {
namespace {

// ---- Validation of calls -------------------------------------------------------------

// One red triangle in clip space around the centre: {pos, colour} per vertex.
const std::array<float, 24> kTriangle = {
    -0.5f, -0.5f, 0, 1, 1, 0, 0, 1,  //
    0.5f,  -0.5f, 0, 1, 1, 0, 0, 1,  //
    0.0f,  0.5f,  0, 1, 1, 0, 0, 1,
};

// A device with a 64 x 64 colour target, a ClipColor pipeline and a buffer
// holding one triangle; draw_desc() is a valid draw of it.
class Calls : public ::testing::Test {
 protected:
  void SetUp() override {
    dev_.emplace(make_device());
    color_ = must(dev_->create_texture({.width = kSize, .height = kSize}));
    depth_ = must(dev_->create_texture({.width = kSize, .height = kSize, .format = Format::kD32_FLOAT}));
    pipe_ = must(dev_->create_pipeline(ClipColor_program(), {}));
    vb_ = must(dev_->create_buffer({std::as_bytes(std::span(kTriangle))}));
    const uint32_t idx[3] = {0, 1, 2};
    ib_ = must(dev_->create_buffer({std::as_bytes(std::span(idx))}));
  }
  PassDesc pass() const {
    PassDesc p;
    p.color[0] = {.texture = color_};
    return p;
  }
  DrawDesc draw_desc() const {
    DrawDesc d;
    d.vertex_buffers[0] = {vb_, 0};
    d.count = 3;
    d.uniforms = as_bytes(uniforms_);
    return d;
  }
  DrawDesc indexed_desc() const {
    DrawDesc d = draw_desc();
    d.index_buffer = ib_;
    d.index_type = IndexType::kUint32;
    return d;
  }
  Device& dev() { return *dev_; }

  std::optional<Device> dev_;
  Texture color_, depth_;
  Pipeline pipe_;
  Buffer vb_, ib_;
  TestUniforms uniforms_{};
};

TEST_F(Calls, ValidDrawSucceeds) {
  // The baseline every other test here changes one thing of.
  ASSERT_TRUE(dev().begin_pass(pass()).ok());
  EXPECT_TRUE(dev().draw(pipe_, draw_desc()).ok());
  EXPECT_TRUE(dev().draw(pipe_, indexed_desc()).ok());
  EXPECT_TRUE(dev().end_pass().ok());
  std::vector<std::byte> px(size_t(kSize) * kSize * 4);
  ASSERT_TRUE(dev().read_texture(color_, px).ok());
  EXPECT_EQ(rgba8_at(px, kSize, 32, 32), kRed);
}

TEST(DeviceDescValidation, BadTileSizesAreRejected) {
  for (uint32_t t : {17u, 200u, 8u, 15u, 144u, 1u}) {
    SCOPED_TRACE("tile size " + std::to_string(t));
    EXPECT_TRUE(fails_with(Device::create({.threads = 1, .tile_size = t}), ErrorCode::kInvalidArgument,
                           "tile size"));
  }
  for (uint32_t t : {16u, 128u, 64u}) EXPECT_TRUE(Device::create({.threads = 1, .tile_size = t}).ok());
}

TEST(DeviceDescValidation, AbsurdThreadCountIsRejected) {
  for (uint32_t n : {100000u, 257u, std::numeric_limits<uint32_t>::max()}) {
    SCOPED_TRACE("threads " + std::to_string(n));
    EXPECT_TRUE(fails_with(Device::create({.threads = n}), ErrorCode::kInvalidArgument, "threads"));
  }
}

TEST(DeviceDescValidation, TinyBinMemoryIsRejected) {
  EXPECT_TRUE(fails_with(Device::create({.threads = 1, .bin_memory = 1}), ErrorCode::kInvalidArgument,
                         "bin memory"));
}

TEST(DeviceDescValidation, SimdTargetAbsentOnThisCpuIsUnsupported) {
#if defined(__x86_64__) || defined(_M_X64) || defined(__i386__)
  const SimdTarget absent = SimdTarget::kNEON;
#elif defined(__aarch64__) || defined(__arm__)
  const SimdTarget absent = SimdTarget::kAVX2;
#else
  GTEST_SKIP() << "no SIMD target is known to be absent on this architecture";
  const SimdTarget absent = SimdTarget::kBest;
#endif
  EXPECT_TRUE(fails_with(Device::create({.threads = 1, .simd = absent}), ErrorCode::kUnsupported,
                         to_string(absent)));
  // A value outside the enum names no target at all.
  EXPECT_TRUE(fails_with(Device::create({.threads = 1, .simd = SimdTarget(77)}), ErrorCode::kUnsupported,
                         "simd"));
  // The best target is a concrete one.
  Device best = make_device({.threads = 1});
  EXPECT_NE(best.simd_target(), SimdTarget::kBest);
}

TEST_F(Calls, BadTextureSizesAreRejected) {
  const std::pair<uint32_t, uint32_t> sizes[] = {{0, 0}, {16385, 1}, {1, 16385}, {0, 64}, {64, 0},
                                                 {0xFFFFFFFFu, 0xFFFFFFFFu}};
  for (auto [w, h] : sizes) {
    SCOPED_TRACE(std::to_string(w) + " x " + std::to_string(h));
    EXPECT_TRUE(fails_with(dev().create_texture({.width = w, .height = h}), ErrorCode::kInvalidSize,
                           std::to_string(w) + "x" + std::to_string(h)));
  }
  // The limits themselves are fine (thin, so they stay small).
  EXPECT_TRUE(dev().create_texture({.width = 16384, .height = 1, .format = Format::kR8_UNORM}).ok());
  EXPECT_TRUE(dev().create_texture({.width = 1, .height = 16384, .format = Format::kR8_UNORM}).ok());
  EXPECT_TRUE(fails_with(dev().create_texture({.width = 4, .height = 4, .format = Format::kUndefined}),
                         ErrorCode::kInvalidArgument, "format"));
}

TEST_F(Calls, EmptyBufferAndOutOfRangeUpdatesAreRejected) {
  EXPECT_TRUE(fails_with(dev().create_buffer({}), ErrorCode::kInvalidSize, "byte"));
  const std::byte four[4] = {};
  EXPECT_TRUE(fails_with(dev().update_buffer(vb_, kTriangle.size() * 4 - 2, four), ErrorCode::kInvalidSize,
                         "do not fit"));
  EXPECT_TRUE(fails_with(dev().update_buffer(vb_, std::numeric_limits<size_t>::max(), four),
                         ErrorCode::kInvalidSize, "do not fit"));
  EXPECT_TRUE(dev().update_buffer(vb_, kTriangle.size() * 4 - 4, four).ok());
}

TEST_F(Calls, VertexBufferTooSmallForOneElementIsRejected) {
  const float pos_only[4] = {0, 0, 0, 1};  // ClipColor reads 32 bytes per vertex
  const Buffer small = must(dev().create_buffer({std::as_bytes(std::span(pos_only))}));
  ASSERT_TRUE(dev().begin_pass(pass()).ok());
  DrawDesc d = draw_desc();
  d.vertex_buffers[0] = {small, 0};
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidSize, "too small"));
  // An offset that leaves less than one element.
  d.vertex_buffers[0] = {vb_, kTriangle.size() * 4 - 16};
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidSize, "too small"));
  d.vertex_buffers[0] = {vb_, std::numeric_limits<size_t>::max() - 15};
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidSize, "too small"));
  // No buffer at all for the binding the attributes read.
  d.vertex_buffers[0] = {};
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidSize, "no vertex buffer"));
  EXPECT_TRUE(dev().end_pass().ok());
}

TEST_F(Calls, IndexRangePastTheIndexBufferIsRejected) {
  ASSERT_TRUE(dev().begin_pass(pass()).ok());
  DrawDesc d = indexed_desc();
  d.count = 6;
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidSize, "index buffer"));
  d.count = 3, d.first = 1;
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidSize, "index buffer"));
  d.first = 0xFFFFFFFFu;
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidSize, "index buffer"));
  d.first = 0, d.index_offset = 4;
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidSize, "index buffer"));
  d.index_offset = 0, d.index_type = IndexType::kUint16, d.count = 7;
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidSize, "index buffer"));
  EXPECT_TRUE(dev().end_pass().ok());
}

TEST_F(Calls, IndexOffsetThatOverflowsIsRejected) {
  // offset + 12 bytes wraps around to 8: still past the end of the buffer.
  ASSERT_TRUE(dev().begin_pass(pass()).ok());
  DrawDesc d = indexed_desc();
  d.index_offset = std::numeric_limits<size_t>::max() - 3;
  const Status s = dev().draw(pipe_, d);
  EXPECT_TRUE(fails_with(s, ErrorCode::kInvalidSize, "index buffer"));
  // An accepted draw would read before the buffer when the pass runs; the
  // device is dropped with the pass open instead, which runs nothing.
  if (!s.ok()) {
    EXPECT_TRUE(dev().end_pass().ok());
  }
}

TEST_F(Calls, HugeVertexRangeIsRejected) {
  ASSERT_TRUE(dev().begin_pass(pass()).ok());
  DrawDesc d = draw_desc();
  d.first = 0xFFFFFFF0u, d.count = 0x20;
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidSize, "2^32"));
  EXPECT_TRUE(dev().end_pass().ok());
}

// More vertex outputs than a pass can index: a clear error from end_pass,
// never an allocation failure escaping the library.
TEST_F(Calls, HugeInstanceCountIsRejectedAtEndPass) {
  ASSERT_TRUE(dev().begin_pass(pass()).ok());
  DrawDesc d = draw_desc();
  d.instance_count = 0x40000000u;
  ASSERT_TRUE(dev().draw(pipe_, d).ok());
  EXPECT_TRUE(fails_with(dev().end_pass(), ErrorCode::kInvalidSize, "instances"));
}

TEST_F(Calls, UniformsOfTheWrongSizeAreRejected) {
  ASSERT_TRUE(dev().begin_pass(pass()).ok());
  DrawDesc d = draw_desc();
  const std::byte few[8] = {};
  d.uniforms = few;
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidArgument, "uniforms"));
  d.uniforms = {};
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidArgument, "uniforms"));
  std::vector<std::byte> more(sizeof(TestUniforms) + 4);
  d.uniforms = more;
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidArgument,
                         std::to_string(sizeof(TestUniforms)) + " bytes"));
  EXPECT_TRUE(dev().end_pass().ok());
}

TEST_F(Calls, DestroyedResourcesAreStale) {
  const Buffer vb2 = must(dev().create_buffer({std::as_bytes(std::span(kTriangle))}));
  const Pipeline pipe2 = must(dev().create_pipeline(ClipColor_program(), {}));
  const Texture tex2 = must(dev().create_texture({.width = kSize, .height = kSize}));
  ASSERT_TRUE(dev().destroy(vb2).ok());
  ASSERT_TRUE(dev().destroy(pipe2).ok());
  ASSERT_TRUE(dev().destroy(tex2).ok());

  EXPECT_TRUE(fails_with(dev().destroy(vb2), ErrorCode::kInvalidHandle, "buffer"));
  EXPECT_TRUE(fails_with(dev().destroy(pipe2), ErrorCode::kInvalidHandle, "pipeline"));
  EXPECT_TRUE(fails_with(dev().destroy(tex2), ErrorCode::kInvalidHandle, "texture"));
  const std::byte four[4] = {};
  EXPECT_TRUE(fails_with(dev().update_buffer(vb2, 0, four), ErrorCode::kInvalidHandle, "buffer"));
  std::vector<std::byte> px(size_t(kSize) * kSize * 4);
  EXPECT_TRUE(fails_with(dev().read_texture(tex2, px), ErrorCode::kInvalidHandle, "texture"));
  EXPECT_TRUE(fails_with(dev().read_image(tex2), ErrorCode::kInvalidHandle, "texture"));

  PassDesc p = pass();
  p.color[0].texture = tex2;
  EXPECT_TRUE(fails_with(dev().begin_pass(p), ErrorCode::kInvalidHandle, "colour attachment 0"));
  p = pass();
  p.depth.texture = tex2;
  EXPECT_TRUE(fails_with(dev().begin_pass(p), ErrorCode::kInvalidHandle, "depth attachment"));

  ASSERT_TRUE(dev().begin_pass(pass()).ok());
  EXPECT_TRUE(fails_with(dev().draw(pipe2, draw_desc()), ErrorCode::kInvalidHandle, "pipeline"));
  DrawDesc d = draw_desc();
  d.vertex_buffers[0] = {vb2, 0};
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidHandle, "vertex buffer 0"));
  d = indexed_desc();
  d.index_buffer = vb2;
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidHandle, "index buffer"));
  EXPECT_TRUE(dev().end_pass().ok());
}

TEST_F(Calls, ReusedSlotDoesNotRevivePreviousHandle) {
  const Buffer old_buf = must(dev().create_buffer({std::as_bytes(std::span(kTriangle))}));
  ASSERT_TRUE(dev().destroy(old_buf).ok());
  const Buffer new_buf = must(dev().create_buffer({std::as_bytes(std::span(kTriangle))}));
  EXPECT_NE(new_buf, old_buf);
  const std::byte four[4] = {};
  EXPECT_TRUE(fails_with(dev().update_buffer(old_buf, 0, four), ErrorCode::kInvalidHandle, "buffer"));
  EXPECT_TRUE(dev().update_buffer(new_buf, 0, four).ok());

  const Texture old_tex = must(dev().create_texture({.width = 4, .height = 4}));
  ASSERT_TRUE(dev().destroy(old_tex).ok());
  const Texture new_tex = must(dev().create_texture({.width = 8, .height = 8}));
  std::vector<std::byte> px16(4 * 4 * 4);
  EXPECT_TRUE(fails_with(dev().read_texture(old_tex, px16), ErrorCode::kInvalidHandle, "texture"));
  std::vector<std::byte> px64(8 * 8 * 4);
  EXPECT_TRUE(dev().read_texture(new_tex, px64).ok());
}

TEST_F(Calls, DefaultConstructedHandlesAreRejected) {
  EXPECT_TRUE(fails_with(dev().destroy(Buffer{}), ErrorCode::kInvalidHandle, "buffer"));
  EXPECT_TRUE(fails_with(dev().destroy(Texture{}), ErrorCode::kInvalidHandle, "texture"));
  EXPECT_TRUE(fails_with(dev().destroy(Pipeline{}), ErrorCode::kInvalidHandle, "pipeline"));
  std::vector<std::byte> px(4);
  EXPECT_TRUE(fails_with(dev().read_texture(Texture{}, px), ErrorCode::kInvalidHandle, "texture"));
  EXPECT_TRUE(fails_with(dev().read_image(Texture{}), ErrorCode::kInvalidHandle, "texture"));
  const std::byte four[4] = {};
  EXPECT_TRUE(fails_with(dev().update_buffer(Buffer{}, 0, four), ErrorCode::kInvalidHandle, "buffer"));
  PassDesc p = pass();
  p.color[0].texture = Texture{};
  EXPECT_TRUE(fails_with(dev().begin_pass(p), ErrorCode::kInvalidHandle, "colour attachment 0"));

  ASSERT_TRUE(dev().begin_pass(pass()).ok());
  EXPECT_TRUE(fails_with(dev().draw(Pipeline{}, draw_desc()), ErrorCode::kInvalidHandle, "pipeline"));
  DrawDesc d = indexed_desc();
  d.index_buffer = Buffer{};
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidHandle, "index buffer"));
  EXPECT_TRUE(dev().end_pass().ok());
}

TEST_F(Calls, HandlesFromAnotherDeviceAreRejected) {
  // The other device holds nothing, so no slot matches.
  Device other = make_device({.threads = 1});
  EXPECT_TRUE(fails_with(other.destroy(vb_), ErrorCode::kInvalidHandle, "buffer"));
  std::vector<std::byte> px(size_t(kSize) * kSize * 4);
  EXPECT_TRUE(fails_with(other.read_texture(color_, px), ErrorCode::kInvalidHandle, "texture"));
  PassDesc p = pass();
  EXPECT_TRUE(fails_with(other.begin_pass(p), ErrorCode::kInvalidHandle, "colour attachment 0"));
}

TEST_F(Calls, HandlesFromAnotherDeviceAreRejectedWhenItsSlotsAreTaken) {
  // The other device creates the same kinds of resources in the same order,
  // so its tables have live entries at the indices this device's handles
  // name. A handle still belongs to the device that made it: using it on
  // another is a foreign handle (ErrorCode::kInvalidHandle), not silently
  // that device's own resource.
  Device other = make_device({.threads = 1});
  const Texture other_color = must(other.create_texture({.width = kSize, .height = kSize}));
  (void)must(other.create_texture({.width = kSize, .height = kSize, .format = Format::kD32_FLOAT}));
  (void)must(other.create_pipeline(ClipColor_program(), {}));
  (void)must(other.create_buffer({std::as_bytes(std::span(kTriangle))}));

  std::vector<std::byte> px(size_t(kSize) * kSize * 4);
  EXPECT_TRUE(fails_with(other.read_texture(color_, px), ErrorCode::kInvalidHandle, "texture"));
  const std::byte four[4] = {};
  EXPECT_TRUE(fails_with(other.update_buffer(vb_, 0, four), ErrorCode::kInvalidHandle, "buffer"));
  PassDesc p;
  p.color[0] = {.texture = other_color};
  ASSERT_TRUE(other.begin_pass(p).ok());
  EXPECT_TRUE(fails_with(other.draw(pipe_, draw_desc()), ErrorCode::kInvalidHandle, "pipeline"));
  EXPECT_TRUE(other.end_pass().ok());
}

// Creating resources while a pass is open is allowed (only destroy and
// update_buffer are refused), so draws recorded before must survive the
// device's resource tables growing. Run in a child process: the failure this
// guards against is a use after free that can crash the whole binary.
[[noreturn]] void draw_while_creating_resources_mid_pass() {
  bool ok = false;
  try {
    Device dev = make_device({.threads = 1});
    const Texture color = must(dev.create_texture({.width = kSize, .height = kSize}));
    const Buffer vb = must(dev.create_buffer({std::as_bytes(std::span(kTriangle))}));
    const Pipeline first = must(dev.create_pipeline(ClipColor_program(), {}));
    const TestUniforms u{};
    DrawDesc d;
    d.vertex_buffers[0] = {vb, 0};
    d.count = 3;
    d.uniforms = as_bytes(u);
    PassDesc p;
    p.color[0] = {.texture = color};
    ok = dev.begin_pass(p).ok() && dev.draw(first, d).ok();
    for (int i = 0; i < 16; ++i) {
      (void)must(dev.create_pipeline(ClipColor_program(), {}));
      (void)must(dev.create_texture({.width = 4, .height = 4}));
      (void)must(dev.create_buffer({std::as_bytes(std::span(kTriangle))}));
    }
    ok = ok && dev.end_pass().ok();
    std::vector<std::byte> px(size_t(kSize) * kSize * 4);
    ok = ok && dev.read_texture(color, px).ok();
    ok = ok && rgba8_at(px, kSize, 32, 32) == kRed && rgba8_at(px, kSize, 0, 0) == 0xFF000000u;
    if (!ok) std::fprintf(stderr, "the draw recorded before the new resources did not render\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
  }
  std::exit(ok ? 0 : 1);
}

TEST(ResourceLifetime, CreatingResourcesInsideAPassKeepsRecordedDrawsValid) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(draw_while_creating_resources_mid_pass(), ::testing::ExitedWithCode(0), "");
}

TEST_F(Calls, CallsOutOfOrderAreInvalidState) {
  EXPECT_TRUE(fails_with(dev().draw(pipe_, draw_desc()), ErrorCode::kInvalidState, "no pass"));
  EXPECT_TRUE(fails_with(dev().end_pass(), ErrorCode::kInvalidState, "no pass"));
  ASSERT_TRUE(dev().begin_pass(pass()).ok());
  EXPECT_TRUE(fails_with(dev().begin_pass(pass()), ErrorCode::kInvalidState, "already"));
  // Resources in use by the open pass stay put.
  EXPECT_TRUE(fails_with(dev().destroy(vb_), ErrorCode::kInvalidState, "inside a pass"));
  EXPECT_TRUE(fails_with(dev().destroy(color_), ErrorCode::kInvalidState, "inside a pass"));
  EXPECT_TRUE(fails_with(dev().destroy(pipe_), ErrorCode::kInvalidState, "inside a pass"));
  const std::byte four[4] = {};
  EXPECT_TRUE(fails_with(dev().update_buffer(vb_, 0, four), ErrorCode::kInvalidState, "inside a pass"));
  // The first pass is still open and works.
  EXPECT_TRUE(dev().draw(pipe_, draw_desc()).ok());
  EXPECT_TRUE(dev().end_pass().ok());
  EXPECT_TRUE(fails_with(dev().end_pass(), ErrorCode::kInvalidState, "no pass"));
  // A pass that failed to begin is not open.
  PassDesc bad = pass();
  bad.color_count = 0;
  EXPECT_FALSE(dev().begin_pass(bad).ok());
  EXPECT_TRUE(fails_with(dev().draw(pipe_, draw_desc()), ErrorCode::kInvalidState, "no pass"));
}

TEST_F(Calls, AttachmentsOfDifferentSizesAreRejected) {
  const Texture small_depth =
      must(dev().create_texture({.width = 32, .height = 64, .format = Format::kD32_FLOAT}));
  const Texture small_color = must(dev().create_texture({.width = 64, .height = 32}));
  PassDesc p = pass();
  p.depth.texture = small_depth;
  EXPECT_TRUE(fails_with(dev().begin_pass(p), ErrorCode::kInvalidSize, "differ in size"));
  p = pass();
  p.color_count = 2;
  p.color[1] = {.texture = small_color};
  EXPECT_TRUE(fails_with(dev().begin_pass(p), ErrorCode::kInvalidSize, "differ in size"));
}

TEST_F(Calls, AttachmentFormatsMustFitTheirRole) {
  PassDesc p = pass();
  p.color[0].texture = depth_;
  EXPECT_TRUE(fails_with(dev().begin_pass(p), ErrorCode::kInvalidArgument, "colour attachment 0 has format"));
  const Texture d24 =
      must(dev().create_texture({.width = kSize, .height = kSize, .format = Format::kD24_UNORM_S8_UINT}));
  p.color[0].texture = d24;
  EXPECT_TRUE(fails_with(dev().begin_pass(p), ErrorCode::kInvalidArgument, "D24_UNORM_S8_UINT"));
  p = pass();
  p.depth.texture = color_;
  EXPECT_TRUE(fails_with(dev().begin_pass(p), ErrorCode::kInvalidArgument, "depth attachment has format"));
}

TEST_F(Calls, PassWithoutAttachmentsIsRejected) {
  PassDesc p;
  p.color_count = 0;
  EXPECT_TRUE(fails_with(dev().begin_pass(p), ErrorCode::kInvalidArgument, "at least one attachment"));
  p.color_count = 9;
  EXPECT_TRUE(fails_with(dev().begin_pass(p), ErrorCode::kInvalidArgument, "colour attachments"));
  // One colour attachment declared but none given.
  EXPECT_TRUE(fails_with(dev().begin_pass(PassDesc{}), ErrorCode::kInvalidHandle, "colour attachment 0"));
}

TEST_F(Calls, DepthOnlyPassWorks) {
  PassDesc p;
  p.color_count = 0;
  p.depth = {.texture = depth_, .clear = true, .clear_depth = 1.0f};
  ASSERT_TRUE(dev().begin_pass(p).ok());
  PipelineDesc pd;
  pd.depth = {.test = true, .write = true, .compare = Compare::kLess};
  const Pipeline pipe = must(dev().create_pipeline(ClipColor_program(), pd));
  EXPECT_TRUE(dev().draw(pipe, draw_desc()).ok());
  EXPECT_TRUE(dev().end_pass().ok());
  std::vector<float> depth(size_t(kSize) * kSize);
  ASSERT_TRUE(dev().read_texture(depth_, std::as_writable_bytes(std::span(depth))).ok());
  EXPECT_EQ(depth[size_t(32) * kSize + 32], 0.5f);  // z = 0 -> depth 0.5
  EXPECT_EQ(depth[0], 1.0f);
}

TEST_F(Calls, BadClearDepthIsRejected) {
  for (float d : {kNaN, -0.5f, 2.0f, kInf}) {
    PassDesc p = pass();
    p.depth = {.texture = depth_, .clear = true, .clear_depth = d};
    EXPECT_TRUE(fails_with(dev().begin_pass(p), ErrorCode::kInvalidArgument, "clear depth"));
  }
}

TEST_F(Calls, BadViewportsAreRejected) {
  const Viewport bad[] = {
      {.x = kNaN, .y = 0, .width = 64, .height = 64},
      {.x = 0, .y = 0, .width = kNaN, .height = 64},
      {.x = 0, .y = 0, .width = 64, .height = kNaN},
      {.x = 0, .y = 0, .width = 0, .height = 64},   // zero width, height given
      {.x = 0, .y = 0, .width = 64, .height = 0},
      {.x = 0, .y = 0, .width = -64, .height = 64},
      {.x = 0, .y = 0, .width = 64, .height = -1},
      {.x = 0, .y = 0, .width = 1e9f, .height = 64},
      {.x = 0, .y = 0, .width = 64, .height = 1e9f},
      {.x = 1e9f, .y = 0, .width = 64, .height = 64},
      {.x = 0, .y = -1e9f, .width = 64, .height = 64},
      {.x = 0, .y = 0, .width = kInf, .height = 64},
  };
  for (const Viewport& vp : bad) {
    SCOPED_TRACE("viewport " + std::to_string(vp.x) + ", " + std::to_string(vp.y) + ", " +
                 std::to_string(vp.width) + " x " + std::to_string(vp.height));
    PassDesc p = pass();
    p.viewport = vp;
    EXPECT_TRUE(fails_with(dev().begin_pass(p), ErrorCode::kInvalidArgument, "viewport"));
  }
  const Viewport bad_depth[] = {
      {.min_depth = -1, .max_depth = 1},
      {.min_depth = 0, .max_depth = 2},
      {.min_depth = kNaN, .max_depth = 1},
  };
  for (const Viewport& vp : bad_depth) {
    PassDesc p = pass();
    p.viewport = vp;
    EXPECT_TRUE(fails_with(dev().begin_pass(p), ErrorCode::kInvalidArgument, "depth range"));
  }
  // A viewport hanging off the target is fine.
  PassDesc p = pass();
  p.viewport = {.x = -100, .y = 30, .width = 200, .height = 300};
  ASSERT_TRUE(dev().begin_pass(p).ok());
  EXPECT_TRUE(dev().draw(pipe_, draw_desc()).ok());
  EXPECT_TRUE(dev().end_pass().ok());
}

TEST_F(Calls, BadPipelineDescsAreRejected) {
  const Program prog = ClipColor_program();
  PipelineDesc pd;
  pd.clip_plane_count = 9;
  EXPECT_TRUE(fails_with(dev().create_pipeline(prog, pd), ErrorCode::kInvalidArgument, "clip planes"));
  pd = {};
  pd.clip_plane_count = 8;
  EXPECT_TRUE(dev().create_pipeline(prog, pd).ok());

  pd = {};
  pd.attribute_count = 1;  // ClipColor has two attributes
  pd.bindings[0].stride = 32;
  EXPECT_TRUE(fails_with(dev().create_pipeline(prog, pd), ErrorCode::kInvalidArgument, "2 attributes"));
  pd.attribute_count = 17;
  EXPECT_TRUE(fails_with(dev().create_pipeline(prog, pd), ErrorCode::kInvalidArgument, "attributes"));

  pd = {};
  pd.attribute_count = 2;
  pd.bindings[0].stride = 32;
  pd.attributes[0] = {.binding = 0, .format = VertexFormat::kFloat32x4, .offset = 0};
  pd.attributes[1] = {.binding = 9, .format = VertexFormat::kFloat32x4, .offset = 16};
  EXPECT_TRUE(fails_with(dev().create_pipeline(prog, pd), ErrorCode::kInvalidArgument, "binding 9"));
  pd.attributes[1] = {.binding = 0, .format = VertexFormat(42), .offset = 16};
  EXPECT_TRUE(fails_with(dev().create_pipeline(prog, pd), ErrorCode::kInvalidArgument, "format"));

  for (float size : {0.0f, kNaN, -1.0f, kInf, 2000.0f}) {
    SCOPED_TRACE("point size " + std::to_string(size));
    pd = {};
    pd.point_size = size;
    EXPECT_TRUE(fails_with(dev().create_pipeline(prog, pd), ErrorCode::kInvalidArgument, "point size"));
  }

  pd = {};
  pd.topology = Topology(42);
  EXPECT_TRUE(fails_with(dev().create_pipeline(prog, pd), ErrorCode::kInvalidArgument, "enum"));
  pd = {};
  pd.depth.compare = Compare(9);
  EXPECT_TRUE(fails_with(dev().create_pipeline(prog, pd), ErrorCode::kInvalidArgument, "enum"));
  EXPECT_TRUE(fails_with(dev().create_pipeline(Program{}, {}), ErrorCode::kInvalidArgument, "program"));
}

TEST_F(Calls, ReadTextureNeedsTheExactSize) {
  const size_t need = size_t(kSize) * kSize * 4;
  for (size_t n : {size_t(0), need - 1, need + 1, need / 2}) {
    std::vector<std::byte> out(n);
    EXPECT_TRUE(fails_with(dev().read_texture(color_, out), ErrorCode::kInvalidSize,
                           "needs " + std::to_string(need) + " bytes"));
  }
  std::vector<std::byte> out(need);
  EXPECT_TRUE(dev().read_texture(color_, out).ok());
}

TEST_F(Calls, ReadImageOfDepthTextureIsRejected) {
  EXPECT_TRUE(fails_with(dev().read_image(depth_), ErrorCode::kInvalidArgument, "D32_FLOAT"));
  const Texture d24 =
      must(dev().create_texture({.width = 8, .height = 8, .format = Format::kD24_UNORM_S8_UINT}));
  EXPECT_TRUE(fails_with(dev().read_image(d24), ErrorCode::kInvalidArgument, "read_texture"));
  EXPECT_TRUE(dev().read_image(color_).ok());
}

TEST_F(Calls, EmptyDrawsAreAcceptedAndDrawNothing) {
  ASSERT_TRUE(dev().begin_pass(pass()).ok());
  DrawDesc d = draw_desc();
  d.count = 0;
  EXPECT_TRUE(dev().draw(pipe_, d).ok());
  d = draw_desc();
  d.instance_count = 0;
  EXPECT_TRUE(dev().draw(pipe_, d).ok());
  d = draw_desc();
  d.count = 2;  // not even one triangle
  EXPECT_TRUE(dev().draw(pipe_, d).ok());
  EXPECT_TRUE(dev().end_pass().ok());
  std::vector<std::byte> px(size_t(kSize) * kSize * 4);
  ASSERT_TRUE(dev().read_texture(color_, px).ok());
  EXPECT_EQ(count_pixels(px, 0xFF000000u), size_t(kSize) * kSize);  // cleared to (0, 0, 0, 1)
}

}  // namespace
}  // namespace tessera::test
