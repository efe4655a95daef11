// Google Benchmark micro-benchmarks of the pipeline's hot stages: vertex
// shading, triangle setup (scalar and SIMD), binning, tile rasterization and
// fragment shading, each called directly on a fixed batch shaped like the
// reference scenes' work, a whole small frame through the Device, and the
// MSAA resolve. Each stage group has a do-nothing baseline: the same loop
// over the same input with an empty body, so the harness's own cost is
// visible. texel_order compares
// linear and tiled texel storage (micro_texel_order.cpp). Run by hand
// (tessera_micro), never by ctest; whole scenes are `tessera bench`'s job.
#include <benchmark/benchmark.h>

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "bin/binner.hpp"
#include "core/simd_targets.hpp"
#include "output/tile_buffer.hpp"
#include "raster/rasterizer.hpp"
#include "setup/setup_simd.hpp"
#include "setup/triangle_setup.hpp"
#include "tessera/device.hpp"
#include "tessera/math.hpp"
#include "tessera/program.hpp"

#include "bench_shaders.hpp"
#include "micro_texel_order.hpp"

// The benchmark scenes' shader (apps/tessera/bench_shaders.cpp): attributes
// {Vec3 pos, Vec4 color}, uniforms the mvp, colour interpolated.
static_assert(sizeof(tessera::bench::BenchUniforms) == sizeof(tessera::Mat4f));

namespace {

using namespace tessera;
using namespace tessera::detail;

// The benchmark scenes' target (docs/benchmarks.md) and the tile size a pass with
// RGBA8 colour and D32F depth gets (front_end.cpp: 8 bytes a pixel in 64 KiB).
constexpr uint32_t kWidth = 1920, kHeight = 1080;
constexpr uint32_t kTileSize = 64;
constexpr uint32_t kTileBlocks = kTileSize / kBlockSize;
constexpr uint32_t kVaryings = 4;        // VertexColor's colour
constexpr uint32_t kDeviceBatch = 1024;  // vertices or primitives per front-end job, as in the device

// The vertex layout VertexColor reads.
struct Vertex {
  float x, y, z;
  float r, g, b, a;
};

// Vertex (i, j) of many_tris' 1001 x 501 grid (docs/benchmarks.md), in world space.
Vertex many_tris_vertex(int i, int j) {
  const double x = -1.6 + 3.2 * i / 1000.0, y = -0.9 + 1.8 * j / 500.0;
  const double z = -2.0 + 0.05 * tessera::sin(10 * x) * tessera::cos(10 * y);
  return {float(x), float(y), float(z), float(i) / 1000.0f, float(j) / 500.0f, 128.0f / 255.0f, 1.0f};
}

Mat4f many_tris_mvp() { return perspective(radians(48.455f), 16.0f / 9.0f, 0.1f, 10.0f); }

SetupParams window_params(Cull cull) {
  static const Interp interp[kVaryings] = {Interp::kSmooth, Interp::kSmooth, Interp::kSmooth, Interp::kSmooth};
  SetupParams p;
  p.viewport = {.scale_x = kWidth * 0.5f, .offset_x = kWidth * 0.5f, .scale_y = -(kHeight * 0.5f),
                .offset_y = kHeight * 0.5f, .scale_z = 0.5f, .offset_z = 0.5f};
  p.scissor = {0, 0, int32_t(kWidth), int32_t(kHeight)};
  p.cull = cull;
  p.front_face = FrontFace::kCounterClockwise;
  p.varying_count = kVaryings;
  p.interp = interp;
  return p;
}

std::string target_name(int64_t t) { return to_string(simd_target_of(t)); }

// Checks that a benchmark measures what it claims to (every triangle set
// up, every pixel written, ...); a failed one stops it and names the reason.
bool require(benchmark::State& state, bool ok, const char* what) {
  if (!ok) state.SkipWithError(what);
  return ok;
}

// ---- Vertex shading -----------------------------------------------------------

// 64K vertices of many_tris, shaded in the device's batches of 1024.
struct VertexInput {
  static constexpr uint32_t kCount = 65536;
  std::vector<Vertex> vertices;
  AttributeSource attributes[2];
  Mat4f mvp = many_tris_mvp();
  size_t out_stride = kCount + 16;  // room for a whole vector past the end, as the device leaves
  std::vector<float> out;

  VertexInput() : vertices(kCount), out(out_stride * (4 + kVaryings)) {
    for (uint32_t k = 0; k < kCount; ++k) vertices[k] = many_tris_vertex(int(k % 1001), int(k / 1001));
    const auto* base = reinterpret_cast<const std::byte*>(vertices.data());
    attributes[0] = {.base = base, .stride = sizeof(Vertex), .format = VertexFormat::kFloat32x3, .count = kCount};
    attributes[1] = {.base = base + offsetof(Vertex, r), .stride = sizeof(Vertex),
                     .format = VertexFormat::kFloat32x4, .count = kCount};
  }
  VertexJob job(uint32_t first) {
    return {.attributes = attributes, .uniforms = reinterpret_cast<const std::byte*>(&mvp), .first = first,
            .count = kDeviceBatch, .out = out.data(), .out_stride = out_stride, .out_first = first};
  }
};

void BM_VertexShade(benchmark::State& state, int64_t target) {
  VertexInput in;
  const TargetKernels* kernels = bench::VertexColor_program().kernels_for(target);
  if (!require(state, kernels != nullptr && kernels->vertex != nullptr, "no vertex kernel for this target")) return;
  for (auto _ : state) {
    for (uint32_t first = 0; first < VertexInput::kCount; first += kDeviceBatch) kernels->vertex(in.job(first));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * VertexInput::kCount);
}

void BM_VertexShade_Baseline(benchmark::State& state) {
  VertexInput in;
  for (auto _ : state) {
    for (const Vertex& v : in.vertices) benchmark::DoNotOptimize(v);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * VertexInput::kCount);
}

// ---- Triangle setup -----------------------------------------------------------

// One front-end batch of many_tris: 1024 triangles of about 2 pixels, cells
// 244..755 of the middle row (j = 250), away from the screen edges where
// the wave's slivers are culled, so every one is set up. Vertices are shaded
// on the host into the SoA layout the vertex kernel leaves (posClip x, y, z,
// w, then the colour), and into AoS rows for the scalar path.
struct SetupInput {
  static constexpr uint32_t kCells = kDeviceBatch / 2;
  static constexpr uint32_t kFirstCell = 244, kRow = 250;
  static constexpr uint32_t kRowVertices = kCells + 1;
  static constexpr uint32_t kStride = 8;  // components a vertex: posClip and colour
  static constexpr size_t kSoaStride = 2 * kRowVertices + 16;  // a whole vector of padding, as the device
  std::vector<float> soa;
  std::vector<float> aos;
  uint32_t slots[kDeviceBatch][3];
  SetupParams params = window_params(Cull::kBack);

  SetupInput() : soa(kSoaStride * kStride), aos(size_t(2 * kRowVertices) * kStride) {
    const Mat4f mvp = many_tris_mvp();
    for (uint32_t row = 0; row < 2; ++row) {
      for (uint32_t i = 0; i < kRowVertices; ++i) {
        const Vertex v = many_tris_vertex(int(kFirstCell + i), int(kRow + row));
        const Vec4f pos = mvp * Vec4f{v.x, v.y, v.z, 1.0f};
        const float comps[kStride] = {pos.x, pos.y, pos.z, pos.w, v.r, v.g, v.b, v.a};
        const uint32_t slot = row * kRowVertices + i;
        for (uint32_t c = 0; c < kStride; ++c) {
          soa[c * kSoaStride + slot] = comps[c];
          aos[slot * kStride + c] = comps[c];
        }
      }
    }
    // Cell i with corners a = (i, j), b = (i+1, j), c = (i+1, j+1), d = (i, j+1)
    // is the triangles (a, b, c) and (a, c, d).
    for (uint32_t i = 0; i < kCells; ++i) {
      const uint32_t a = i, b = i + 1, c = kRowVertices + i + 1, d = kRowVertices + i;
      const uint32_t tris[2][3] = {{a, b, c}, {a, c, d}};
      for (uint32_t t = 0; t < 2; ++t)
        for (uint32_t k = 0; k < 3; ++k) slots[2 * i + t][k] = tris[t][k];
    }
  }
  const float* vertex(uint32_t slot) const { return aos.data() + size_t(slot) * kStride; }
};

size_t record_bytes() { return setup_bytes(kVaryings); }

void BM_SetupScalar(benchmark::State& state) {
  const SetupInput in;
  std::vector<std::byte> out(kDeviceBatch * record_bytes());
  uint32_t emitted = 0;
  for (auto _ : state) {
    emitted = 0;
    for (uint32_t t = 0; t < kDeviceBatch; ++t) {
      WinVertex win[3];
      for (int k = 0; k < 3; ++k) {
        const float* v = in.vertex(in.slots[t][k]);
        win[k] = to_window(v, in.params.viewport, v + 4);
      }
      auto* tri = reinterpret_cast<TriangleSetup*>(out.data() + t * record_bytes());
      emitted += setup_triangle(win, in.params, true, in.vertex(in.slots[t][0]) + 4, tri) == SetupResult::kEmitted;
    }
    benchmark::DoNotOptimize(emitted);
    benchmark::ClobberMemory();
  }
  require(state, emitted == kDeviceBatch, "many_tris' triangles all face the camera; some were culled");
  state.SetItemsProcessed(int64_t(state.iterations()) * kDeviceBatch);
}

void BM_SetupSimd(benchmark::State& state, int64_t target) {
  const SetupInput in;
  const SetupGroupFn setup = setup_group_for(target);
  if (!require(state, setup != nullptr, "no SIMD setup for this target")) return;
  std::vector<SetupGroup> groups(kDeviceBatch / kSetupGroup);
  for (uint32_t g = 0; g < groups.size(); ++g) {
    groups[g].vertices = in.soa.data();
    groups[g].stride = SetupInput::kSoaStride;
    groups[g].count = kSetupGroup;
    for (uint32_t i = 0; i < kSetupGroup; ++i)
      for (int k = 0; k < 3; ++k) groups[g].slots[i][k] = in.slots[g * kSetupGroup + i][k];
  }
  std::vector<std::byte> out(kDeviceBatch * record_bytes());
  std::vector<SetupResult> results(kDeviceBatch);
  for (auto _ : state) {
    for (uint32_t g = 0; g < groups.size(); ++g)
      setup(groups[g], in.params, out.data() + g * kSetupGroup * record_bytes(), record_bytes(),
            results.data() + g * kSetupGroup);
    benchmark::ClobberMemory();
  }
  uint32_t emitted = 0;
  for (SetupResult r : results) emitted += r == SetupResult::kEmitted;
  require(state, emitted == kDeviceBatch, "many_tris' triangles all face the camera; some were culled");
  state.SetItemsProcessed(int64_t(state.iterations()) * kDeviceBatch);
}

void BM_Setup_Baseline(benchmark::State& state) {
  const SetupInput in;
  for (auto _ : state) {
    for (const auto& tri : in.slots) benchmark::DoNotOptimize(tri);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * kDeviceBatch);
}

// ---- Binning ------------------------------------------------------------------

TileGrid screen_grid() {
  return {.tile_size = kTileSize, .tiles_x = (kWidth + kTileSize - 1) / kTileSize,
          .tiles_y = (kHeight + kTileSize - 1) / kTileSize};
}

// Appends the setup of window-space triangle v to b (dropped if it has no area).
void add_window_triangle(BinBatch& b, const WinVertex (&v)[3]) {
  const SetupParams params = window_params(Cull::kNone);
  TriangleSetup* tri = b.next_triangle();
  if (setup_triangle(v, params, false, nullptr, tri) == SetupResult::kEmitted) b.commit_triangle();
}

// SetupInput's batch, set up: 1024 triangles along a screen row, touching
// some 16 tiles.
BinBatch many_tris_batch() {
  const SetupInput in;
  BinBatch b;
  b.reset(0, record_bytes());
  for (uint32_t t = 0; t < kDeviceBatch; ++t) {
    WinVertex win[3];
    for (int k = 0; k < 3; ++k) {
      const float* v = in.vertex(in.slots[t][k]);
      win[k] = to_window(v, in.params.viewport, v + 4);
    }
    TriangleSetup* tri = b.next_triangle();
    if (setup_triangle(win, in.params, true, in.vertex(in.slots[t][0]) + 4, tri) == SetupResult::kEmitted)
      b.commit_triangle();
  }
  return b;
}

const float kRed[4] = {1, 0, 0, 1}, kGreen[4] = {0, 1, 0, 1}, kBlue[4] = {0, 0, 1, 1}, kWhite[4] = {1, 1, 1, 1};

// The fill scenes' 8 full-screen quads as 16 window-space triangles
// (c0, c1, c2) and (c0, c2, c3), corners coloured as fill_gouraud's.
BinBatch fill_batch() {
  BinBatch b;
  b.reset(0, record_bytes());
  const float w = float(kWidth), h = float(kHeight);
  for (int k = 0; k < 8; ++k) {
    const float z = 0.5f * (0.5f - 0.05f * float(k)) + 0.5f;
    const WinVertex c[4] = {{0, h, z, 1, kRed}, {w, h, z, 1, kGreen}, {w, 0, z, 1, kBlue}, {0, 0, z, 1, kWhite}};
    add_window_triangle(b, {c[0], c[1], c[2]});
    add_window_triangle(b, {c[0], c[2], c[3]});
  }
  return b;
}

void BM_Bin(benchmark::State& state, BinBatch (*make)()) {
  BinBatch batch = make();
  const TileGrid grid = screen_grid();
  if (!require(state, batch.triangle_count > 0, "no triangle survived setup")) return;
  for (auto _ : state) {
    bin_triangles(batch, grid);
    benchmark::DoNotOptimize(batch.entries.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * batch.triangle_count);
  state.counters["entries"] = double(batch.tile_start.back());  // triangle-tile pairs a batch yields
}

void BM_Bin_Baseline(benchmark::State& state) {
  const BinBatch batch = many_tris_batch();
  for (auto _ : state) {
    for (uint32_t i = 0; i < batch.triangle_count; ++i) benchmark::DoNotOptimize(batch.triangle(i));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * batch.triangle_count);
}

// ---- Tile rasterization -------------------------------------------------------

// Triangles and the tile each is rasterized in; `setups` owns the records.
struct RasterInput {
  BinBatch setups;
  std::vector<std::pair<uint32_t, TileRect>> jobs;  // triangle index, tile
};

TileRect tile_at(int32_t x, int32_t y) {
  return {x - x % int32_t(kTileSize), y - y % int32_t(kTileSize), kTileBlocks, kTileBlocks};
}

// Small: many_tris' batch (about 2 pixels a triangle, one or two blocks),
// each triangle in the tile holding the top-left corner of its bounds.
RasterInput small_triangles() {
  RasterInput in;
  in.setups = many_tris_batch();
  for (uint32_t i = 0; i < in.setups.triangle_count; ++i) {
    const TriangleSetup& t = in.setups.triangle(i);
    in.jobs.push_back({i, tile_at(t.min_x, t.min_y)});
  }
  return in;
}

// Small and irregular: many_tris-sized cells (1.92 x 2.16 pixels, two
// triangles each) over a 256 x 256 pixel region, 64 tiles, with every
// vertex jittered by up to 0.4 pixel and given its own depth and w (as
// many_tris' wave does, so interpolation is perspective-correct): some
// 31000 triangles, none like the next, in submission order, with many_tris'
// share of triangles over two blocks (1.27 blocks a call).
RasterInput jittered_small_triangles() {
  RasterInput in;
  in.setups.reset(0, record_bytes());
  constexpr int kCols = 133, kRows = 118;  // 256 / 1.92, 256 / 2.16
  std::vector<WinVertex> v(size_t(kCols + 1) * (kRows + 1));
  uint64_t seed = 12345;
  auto jitter = [&] {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return (float((seed >> 40) & 0xFFFF) / 65535.0f - 0.5f) * 0.8f;
  };
  static const float kColour[4] = {0.5f, 0.25f, 0.75f, 1};
  for (int j = 0; j <= kRows; ++j)
    for (int i = 0; i <= kCols; ++i)
      v[size_t(j) * (kCols + 1) + i] = {512 + 1.92f * float(i) + jitter(), 256 + 2.16f * float(j) + jitter(),
                                        0.5f + 0.01f * jitter(), 1.0f / (2.0f + 0.1f * jitter()), kColour};
  for (int j = 0; j < kRows; ++j) {
    for (int i = 0; i < kCols; ++i) {
      const WinVertex& a = v[size_t(j) * (kCols + 1) + i];
      const WinVertex& b = v[size_t(j) * (kCols + 1) + i + 1];
      const WinVertex& c = v[size_t(j + 1) * (kCols + 1) + i + 1];
      const WinVertex& d = v[size_t(j + 1) * (kCols + 1) + i];
      add_window_triangle(in.setups, {a, b, c});
      add_window_triangle(in.setups, {a, c, d});
    }
  }
  for (uint32_t i = 0; i < in.setups.triangle_count; ++i) {
    const TriangleSetup& t = in.setups.triangle(i);
    in.jobs.push_back({i, tile_at(t.min_x, t.min_y)});
  }
  return in;
}

// Medium: 64 triangles of about 450 pixels (legs of some 30 pixels) from an
// 8 x 8 lattice over one tile, so many run past its edges.
RasterInput medium_triangles() {
  RasterInput in;
  in.setups.reset(0, record_bytes());
  const float x0 = 640, y0 = 384;
  for (int k = 0; k < 64; ++k) {
    const float ox = x0 + float(k % 8) * 8 + 0.37f, oy = y0 + float(k / 8) * 8 + 0.61f;
    add_window_triangle(in.setups, {{ox, oy, 0.5f, 1, kRed}, {ox + 31.3f, oy + 4.7f, 0.5f, 1, kGreen},
                                    {ox + 6.2f, oy + 29.9f, 0.5f, 1, kBlue}});
  }
  for (uint32_t i = 0; i < in.setups.triangle_count; ++i) in.jobs.push_back({i, tile_at(int32_t(x0), int32_t(y0))});
  return in;
}

// Large: a full-screen quad's two triangles, in a tile wholly inside each
// and in a tile their shared diagonal crosses.
RasterInput large_triangles() {
  RasterInput in;
  in.setups.reset(0, record_bytes());
  const float w = float(kWidth), h = float(kHeight);
  const WinVertex c[4] = {{0, h, 0.5f, 1, kRed}, {w, h, 0.5f, 1, kGreen}, {w, 0, 0.5f, 1, kBlue},
                          {0, 0, 0.5f, 1, kWhite}};
  add_window_triangle(in.setups, {c[0], c[1], c[2]});  // lower right
  add_window_triangle(in.setups, {c[0], c[2], c[3]});  // upper left
  in.jobs = {{0, tile_at(1280, 640)}, {1, tile_at(0, 0)}, {0, tile_at(960, 512)}, {1, tile_at(960, 512)}};
  return in;
}

void BM_Raster(benchmark::State& state, RasterInput (*make)(), int64_t target) {
  const RasterInput in = make();
  const RasterizeTileFn raster = rasterize_tile_for(target);
  if (!require(state, raster != nullptr, "no rasterizer for this target")) return;
  if (!require(state, !in.jobs.empty(), "no triangle survived setup")) return;
  std::vector<Block> blocks(kTileBlocks * kTileBlocks);
  RasterCounters counters;
  uint64_t pixels = 0;
  for (const auto& [tri, tile] : in.jobs) {
    const uint32_t n = raster(in.setups.triangle(tri), tile, HizView{}, blocks.data(), &counters);
    for (uint32_t b = 0; b < n; ++b) pixels += uint64_t(std::popcount(blocks[b].mask));
  }
  for (auto _ : state) {
    uint32_t total = 0;
    for (const auto& [tri, tile] : in.jobs)
      total += raster(in.setups.triangle(tri), tile, HizView{}, blocks.data(), &counters);
    benchmark::DoNotOptimize(total);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(in.jobs.size()));
  state.counters["pixels"] = benchmark::Counter(double(pixels), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Raster_Baseline(benchmark::State& state) {
  const RasterInput in = small_triangles();
  for (auto _ : state) {
    for (const auto& [tri, tile] : in.jobs) {
      benchmark::DoNotOptimize(in.setups.triangle(tri));
      benchmark::DoNotOptimize(tile);
    }
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(in.jobs.size()));
}

// ---- Fragment shading ---------------------------------------------------------

// A triangle with legs of `leg` pixels from the tile's origin covers all
// 256 blocks of the 64 x 64 tile. Legs of 128 pixels keep its edge values
// in 32 bits (exact barycentrics, the path of many_tris' small triangles);
// 256 pixels take the plane path the fill scenes' large triangles take.
struct FragmentInput {
  BinBatch setup;
  std::vector<Block> blocks;
  TileStore store;
  FragmentState state;
  Mat4f uniforms;
  WorkerStats stats;

  FragmentInput(float leg, DepthLayout depth) {
    setup.reset(0, record_bytes());
    add_window_triangle(setup, {{0, 0, 0.5f, 1, kRed}, {leg, 0, 0.5f, 1, kGreen}, {0, leg, 0.5f, 1, kBlue}});
    blocks.resize(kTileBlocks * kTileBlocks);
    RasterCounters counters;
    const TileRect rect{0, 0, kTileBlocks, kTileBlocks};
    if (setup.triangle_count == 1)
      blocks.resize(rasterize_tile(setup.triangle(0), rect, HizView{}, blocks.data(), &counters));
    store.prepare({.color_count = 1, .color_bytes = 4, .depth = depth, .tile_size = kTileSize});
    store.begin_tile(0, 0);
    const float black[4] = {0, 0, 0, 1};
    store.clear_color(0, black);
    if (depth != DepthLayout::kNone) store.clear_depth(1.0f, 0);
    // LESS_EQUAL, so every repetition passes and writes as the first did.
    state = FragmentState{};
    state.color_count = 1;
    state.depth_test = state.depth_write = depth != DepthLayout::kNone;
    state.depth_less = state.depth_equal = true;
  }
  bool full_tile() const {
    if (blocks.size() != kTileBlocks * kTileBlocks) return false;
    for (const Block& b : blocks)
      if (b.mask != 0xFFFF) return false;
    return true;
  }
  FragmentJob job() {
    return {.tri = &setup.triangle(0), .blocks = blocks.data(), .block_count = uint32_t(blocks.size()),
            .tile = &store.buffers(), .uniforms = reinterpret_cast<const std::byte*>(&uniforms), .state = &state,
            .stats = &stats};
  }
};

void BM_Fragment(benchmark::State& state, float leg, DepthLayout depth, int64_t target) {
  FragmentInput in(leg, depth);
  if (!require(state, in.full_tile(), "the triangle does not cover the whole tile")) return;
  const bool exact = (in.setup.triangle(0).flags & kTriangleExactBarycentrics) != 0;
  if (!require(state, exact == (leg <= 128), "the triangle takes the other interpolation path")) return;
  const TargetKernels* kernels = bench::VertexColor_program().kernels_for(target);
  const FragmentKernel kernel =
      kernels == nullptr ? nullptr : kernels->fragment[size_t(ColorLayout::kRGBA8)][size_t(depth)];
  if (!require(state, kernel != nullptr, "no fragment kernel for this target")) return;
  const FragmentJob job = in.job();
  for (auto _ : state) {
    kernel(job);
    benchmark::ClobberMemory();
  }
  require(state, in.stats.pixels_written == uint64_t(state.iterations()) * in.blocks.size() * kBlockPixels,
          "not every pixel was written");
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(in.blocks.size()) * kBlockPixels);
}

// many_tris' small triangles (small_triangles()), each shaded over the
// blocks the rasterizer gives it in its tile, depth LESS_EQUAL into D32F:
// the per-call cost of the fragment kernel on triangles of a pixel or two.
void BM_FragmentSmall(benchmark::State& state, RasterInput (*make)(), int64_t target, uint32_t copies,
                      bool with_raster) {
  RasterInput in = make();
  // Copies of the records at other addresses: many copies stream the records
  // from memory, as a large mesh's do, instead of finding them in cache.
  {
    const uint32_t n = in.setups.triangle_count;
    const std::vector<std::byte> one(in.setups.setups.begin(), in.setups.setups.begin() + size_t(n) * in.setups.setup_stride);
    const auto jobs = in.jobs;
    for (uint32_t c = 1; c < copies; ++c) {
      auto* dst = reinterpret_cast<std::byte*>(in.setups.reserve(n));
      std::memcpy(dst, one.data(), one.size());
      for (uint32_t i = 0; i < n; ++i) in.setups.commit_triangle();
      for (const auto& [tri, tile] : jobs) in.jobs.push_back({tri + c * n, tile});
    }
  }
  struct Call {
    uint32_t tri, first_block, block_count;
    TileRect tile;
  };
  std::vector<Call> calls;
  std::vector<Block> blocks, scratch(kTileBlocks * kTileBlocks);
  RasterCounters counters;
  for (const auto& [tri, tile] : in.jobs) {
    const uint32_t n = rasterize_tile(in.setups.triangle(tri), tile, HizView{}, scratch.data(), &counters);
    if (n == 0) continue;
    calls.push_back({tri, uint32_t(blocks.size()), n, tile});
    blocks.insert(blocks.end(), scratch.begin(), scratch.begin() + n);
  }
  if (!require(state, !calls.empty(), "no triangle covers a block")) return;
  const TargetKernels* kernels = bench::VertexColor_program().kernels_for(target);
  const FragmentKernel kernel =
      kernels == nullptr ? nullptr : kernels->fragment[size_t(ColorLayout::kRGBA8)][size_t(DepthLayout::kD32F)];
  if (!require(state, kernel != nullptr, "no fragment kernel for this target")) return;
  TileStore store;
  store.prepare({.color_count = 1, .color_bytes = 4, .depth = DepthLayout::kD32F, .tile_size = kTileSize});
  store.begin_tile(0, 0);
  const float black[4] = {0, 0, 0, 1};
  store.clear_color(0, black);
  store.clear_depth(1.0f, 0);
  const FragmentState fs{.color_count = 1, .depth_test = true, .depth_write = true, .depth_less = true,
                         .depth_equal = true};
  const Mat4f uniforms{};
  WorkerStats stats;
  FragmentJob job{.tile = &store.buffers(), .uniforms = reinterpret_cast<const std::byte*>(&uniforms),
                  .state = &fs, .stats = &stats};
  const RasterizeTileFn raster = rasterize_tile_for(target);
  for (auto _ : state) {
    if (with_raster) {
      // As the back end runs them: rasterize, then shade what it listed.
      for (const auto& [tri, tile] : in.jobs) {
        job.tri = &in.setups.triangle(tri);
        job.block_count = raster(*job.tri, tile, HizView{}, scratch.data(), &counters);
        if (job.block_count == 0) continue;
        store.buffers().x0 = tile.x0;
        store.buffers().y0 = tile.y0;
        job.blocks = scratch.data();
        kernel(job);
      }
    } else {
      for (const Call& c : calls) {
        store.buffers().x0 = c.tile.x0;
        store.buffers().y0 = c.tile.y0;
        job.tri = &in.setups.triangle(c.tri);
        job.blocks = blocks.data() + c.first_block;
        job.block_count = c.block_count;
        kernel(job);
      }
    }
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(calls.size()));
  state.counters["blocks_per_call"] = double(blocks.size()) / double(calls.size());
}

void BM_Fragment_Baseline(benchmark::State& state) {
  const FragmentInput in(128, DepthLayout::kNone);
  for (auto _ : state) {
    for (const Block& b : in.blocks) benchmark::DoNotOptimize(b);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(in.blocks.size()) * kBlockPixels);
}

// ---- A whole frame through the Device -----------------------------------------

// A 256 x 256 frame on one thread: clear, the draws, the pass to completion.
struct FrameScene {
  static constexpr uint32_t kSize = 256;
  std::vector<Vertex> vertices;
  std::vector<uint32_t> indices;
  PipelineDesc pipeline;
  bool depth = false;
  uint64_t items = 0;
  const char* unit = "";
};

// many_tris' grid shrunk to 64 x 64 cells over the whole frame (8192
// triangles of 8 pixels), in NDC with a wave in depth; depth LESS, back
// faces culled.
FrameScene grid_frame() {
  FrameScene s;
  constexpr int kCells = 64;
  for (int j = 0; j <= kCells; ++j) {
    for (int i = 0; i <= kCells; ++i) {
      const double x = -1.0 + 2.0 * i / kCells, y = -1.0 + 2.0 * j / kCells;
      const double z = 0.05 * tessera::sin(10 * x) * tessera::cos(10 * y);
      s.vertices.push_back({float(x), float(y), float(z), float(i) / kCells, float(j) / kCells, 0.5f, 1.0f});
    }
  }
  for (uint32_t j = 0; j < kCells; ++j) {
    for (uint32_t i = 0; i < kCells; ++i) {
      const uint32_t a = j * (kCells + 1) + i, b = a + 1, c = a + kCells + 2, d = a + kCells + 1;
      s.indices.insert(s.indices.end(), {a, b, c, a, c, d});
    }
  }
  s.pipeline.depth = {.test = true, .write = true, .compare = Compare::kLess};
  s.pipeline.cull = Cull::kBack;
  s.depth = true;
  s.items = s.indices.size() / 3;
  s.unit = "triangles";
  return s;
}

// fill_flat's 8 full-screen quads; no depth.
FrameScene fill_frame() {
  FrameScene s;
  for (int k = 0; k < 8; ++k) {
    const float z = 0.5f - 0.05f * float(k);
    const float r = float(32 * k + 31) / 255.0f, g = float(255 - 32 * k) / 255.0f, b = 128.0f / 255.0f;
    const Vertex c[4] = {{-1, -1, z, r, g, b, 1}, {1, -1, z, r, g, b, 1}, {1, 1, z, r, g, b, 1},
                         {-1, 1, z, r, g, b, 1}};
    for (int i : {0, 1, 2, 0, 2, 3}) s.vertices.push_back(c[i]);
  }
  s.items = 8ull * FrameScene::kSize * FrameScene::kSize;
  s.unit = "pixels";
  return s;
}

// The do-nothing frame: clear and store, no draw.
FrameScene empty_frame() {
  FrameScene s;
  s.depth = true;
  s.items = 1;
  s.unit = "frames";
  return s;
}

void BM_Frame(benchmark::State& state, FrameScene (*make)(), int64_t target) {
  const FrameScene scene = make();
  auto device = Device::create({.threads = 1, .simd = simd_target_of(target)});
  if (!require(state, device.ok(), "cannot create the device")) return;
  Device& dev = *device;
  auto color = dev.create_texture({.width = FrameScene::kSize, .height = FrameScene::kSize});
  auto depth = dev.create_texture(
      {.width = FrameScene::kSize, .height = FrameScene::kSize, .format = Format::kD32_FLOAT});
  auto pipe = dev.create_pipeline(bench::VertexColor_program(), scene.pipeline);
  if (!require(state, color.ok() && depth.ok() && pipe.ok(), "cannot create the frame's resources")) return;
  Buffer vb{}, ib{};
  if (!scene.vertices.empty()) {
    auto b = dev.create_buffer({std::as_bytes(std::span(scene.vertices))});
    if (!require(state, b.ok(), "cannot create the vertex buffer")) return;
    vb = *b;
  }
  if (!scene.indices.empty()) {
    auto b = dev.create_buffer({std::as_bytes(std::span(scene.indices))});
    if (!require(state, b.ok(), "cannot create the index buffer")) return;
    ib = *b;
  }
  const bench::BenchUniforms mvp{};  // the scenes are in NDC
  PassDesc pass;
  pass.color[0] = {.texture = *color, .clear = true, .clear_color = {0, 0, 0, 1}};
  if (scene.depth) pass.depth = {.texture = *depth, .clear = true, .clear_depth = 1.0f};
  DrawDesc draw;
  draw.vertex_buffers[0] = {vb, 0};
  if (!scene.indices.empty()) {
    draw.index_buffer = ib;
    draw.index_type = IndexType::kUint32;
    draw.count = uint32_t(scene.indices.size());
  } else {
    draw.count = uint32_t(scene.vertices.size());
  }
  draw.uniforms = as_bytes(mvp);
  auto frame = [&]() {
    Status s = dev.begin_pass(pass);
    if (s && !scene.vertices.empty()) s = dev.draw(*pipe, draw);
    if (s) s = dev.end_pass();
    return s;
  };
  // Two warm-up frames, as tessera bench: the device's work lists reach size.
  for (int w = 0; w < 2; ++w)
    if (!require(state, frame().ok(), "the frame failed")) return;
  for (auto _ : state) {
    if (!frame()) {
      state.SkipWithError("the frame failed");
      break;
    }
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(scene.items));
  state.SetLabel(scene.unit);
}

// ---- Resolve ----------------------------------------------------------------------

// Device::resolve of a 1920 x 1080 texture of `samples` samples in format
// f (what the scene renderer resolves at the end of a multisampled frame),
// on `threads` threads; items are pixels.
void BM_Resolve(benchmark::State& state, Format f, uint32_t samples, uint32_t threads, int64_t target) {
  auto device = Device::create({.threads = threads, .simd = simd_target_of(target)});
  if (!require(state, device.ok(), "cannot create the device")) return;
  Device& dev = *device;
  auto ms = dev.create_texture({.width = 1920, .height = 1080, .format = f, .samples = samples});
  auto one = dev.create_texture({.width = 1920, .height = 1080, .format = f});
  if (!require(state, ms.ok() && one.ok(), "cannot create the textures")) return;
  std::vector<uint8_t> data(size_t(1920) * 1080 * bytes_per_pixel(f) * samples);
  for (size_t i = 0; i < data.size(); ++i) data[i] = uint8_t(i * 2654435761u >> 24) & 0x3F;  // finite halves
  if (!require(state, dev.write_texture(*ms, std::as_bytes(std::span(data))).ok(), "cannot fill the texture"))
    return;
  for (auto _ : state) {
    if (!dev.resolve(*ms, *one)) {
      state.SkipWithError("the resolve failed");
      break;
    }
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * 1920 * 1080);
  state.SetLabel("pixels");
}

// ---- Texel order ------------------------------------------------------------------

// micro_texel_order.cpp: a frame of nearest reads, linear against 4 x 4
// tiles, at `scale` texels a pixel along a floor turned by half a radian.
void BM_TexelOrder(benchmark::State& state, bool tiled, float scale, int32_t size) {
  std::vector<uint32_t> texels(size_t(size) * size);
  for (size_t i = 0; i < texels.size(); ++i) texels[i] = uint32_t(i * 2654435761u);
  const float c = 0.87758256f * scale, s = 0.47942554f * scale;  // cos, sin of 0.5
  for (auto _ : state) benchmark::DoNotOptimize(tessera::bench::read_frame(texels.data(), size, tiled, c, s));
  state.counters["texels/s"] = benchmark::Counter(1920.0 * 1080.0, benchmark::Counter::kIsIterationInvariantRate);
}

// ---- Registration -------------------------------------------------------------

void register_all() {
  using benchmark::RegisterBenchmark;
  const std::vector<int64_t> ts = runnable_targets();
  for (int64_t t : ts) RegisterBenchmark(("vertex/" + target_name(t)).c_str(), BM_VertexShade, t);
  RegisterBenchmark("vertex/baseline", BM_VertexShade_Baseline);

  RegisterBenchmark("setup/scalar", BM_SetupScalar);
  for (int64_t t : ts) RegisterBenchmark(("setup/simd/" + target_name(t)).c_str(), BM_SetupSimd, t);
  RegisterBenchmark("setup/baseline", BM_Setup_Baseline);

  RegisterBenchmark("bin/small", BM_Bin, many_tris_batch);
  RegisterBenchmark("bin/fullscreen", BM_Bin, fill_batch);
  RegisterBenchmark("bin/baseline", BM_Bin_Baseline);

  struct Size {
    const char* name;
    RasterInput (*make)();
  };
  for (const Size& size : {Size{"small", small_triangles}, Size{"medium", medium_triangles},
                           Size{"large", large_triangles}})
    for (int64_t t : ts)
      RegisterBenchmark(("raster/" + std::string(size.name) + "/" + target_name(t)).c_str(), BM_Raster, size.make, t);
  RegisterBenchmark("raster/baseline", BM_Raster_Baseline);

  struct Variant {
    const char* name;
    float leg;
    DepthLayout depth;
  };
  for (const Variant& v : {Variant{"rgba8/exact", 128, DepthLayout::kNone},
                           Variant{"rgba8/plane", 256, DepthLayout::kNone},
                           Variant{"rgba8_d32f/exact", 128, DepthLayout::kD32F},
                           Variant{"rgba8_d32f/plane", 256, DepthLayout::kD32F}})
    for (int64_t t : ts)
      RegisterBenchmark(("fragment/" + std::string(v.name) + "/" + target_name(t)).c_str(), BM_Fragment, v.leg,
                        v.depth, t);
  for (int64_t t : ts)
    RegisterBenchmark(("fragment/small_tris/" + target_name(t)).c_str(), BM_FragmentSmall, small_triangles, t, 1u, false);
  RegisterBenchmark(("fragment/small_tris_streamed/" + target_name(ts.front())).c_str(), BM_FragmentSmall,
                    small_triangles, ts.front(), 256u, false);
  RegisterBenchmark(("raster+fragment/small_tris/" + target_name(ts.front())).c_str(), BM_FragmentSmall,
                    small_triangles, ts.front(), 1u, true);
  RegisterBenchmark(("raster+fragment/small_tris_streamed/" + target_name(ts.front())).c_str(), BM_FragmentSmall,
                    small_triangles, ts.front(), 256u, true);
  RegisterBenchmark(("raster+fragment/jittered_tris/" + target_name(ts.front())).c_str(), BM_FragmentSmall,
                    jittered_small_triangles, ts.front(), 1u, true);
  RegisterBenchmark(("fragment/jittered_tris/" + target_name(ts.front())).c_str(), BM_FragmentSmall,
                    jittered_small_triangles, ts.front(), 1u, false);
  RegisterBenchmark("fragment/baseline", BM_Fragment_Baseline);

  for (int64_t t : ts) {
    RegisterBenchmark(("frame/grid_8k_tris/" + target_name(t)).c_str(), BM_Frame, grid_frame, t);
    RegisterBenchmark(("frame/fill_8_quads/" + target_name(t)).c_str(), BM_Frame, fill_frame, t);
  }
  RegisterBenchmark("frame/baseline_empty", BM_Frame, empty_frame, ts.front());

  for (uint32_t threads : {1u, 2u}) {
    for (int64_t t : ts)
      RegisterBenchmark(("resolve/rgba16f_4x/" + target_name(t) + "/threads:" + std::to_string(threads)).c_str(),
                        BM_Resolve, Format::kRGBA16_FLOAT, 4u, threads, t);
    RegisterBenchmark(("resolve/rgba8_4x/" + target_name(ts.front()) + "/threads:" + std::to_string(threads)).c_str(),
                      BM_Resolve, Format::kRGBA8_UNORM, 4u, threads, ts.front());
  }

  for (int32_t size : {256, 2048})
    for (float scale : {1.0f, 2.0f, 4.0f, 8.0f})
      for (bool tiled : {false, true})
        RegisterBenchmark(("texel_order/" + std::string(tiled ? "tiled4x4" : "linear") + "/" +
                           std::to_string(int(scale)) + "_per_pixel/" + std::to_string(size))
                              .c_str(),
                          BM_TexelOrder, tiled, scale, size);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
