// The device layer: the only code that sees every stage. Holds resources,
// records a pass's draws, and runs them: vertex shading, then front-end
// batches (assemble, clip, setup, bin) and back-end tiles (raster, shade,
// output), alternating whenever the bins fill (front_end.cpp, back_end.cpp).
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "assemble/assembler.hpp"
#include "bin/binner.hpp"
#include "clip/clipper.hpp"
#include "clip/outcode_simd.hpp"
#include "core/texture_storage.hpp"
#include "core/thread_pool.hpp"
#include "output/tile_buffer.hpp"
#include "raster/rasterizer.hpp"
#include "setup/setup_simd.hpp"
#include "setup/triangle_setup.hpp"
#include "tessera/device.hpp"
#include "vertex/vertex_fetch.hpp"

namespace tessera::detail {

// A table of resources addressed by typed handles with generations. Each
// resource has a stable address, so records of an open pass may point at
// them while more resources are created.
template <class T, class Tag>
class ResourceTable {
 public:
  explicit ResourceTable(uint32_t device_tag) : device_(device_tag) {}
  uint32_t tag() const { return device_; }

  Handle<Tag> add(T value) {
    uint32_t index;
    if (!free_.empty()) {
      index = free_.back();
      free_.pop_back();
      items_[index] = std::make_unique<T>(std::move(value));
    } else {
      index = uint32_t(items_.size());
      items_.push_back(std::make_unique<T>(std::move(value)));
      generations_.push_back(0);
    }
    generations_[index] = generations_[index] + 1 == 0 ? 1 : generations_[index] + 1;
    return Handle<Tag>{index, generations_[index], device_};
  }
  T* get(Handle<Tag> h) {
    if (!h.valid() || h.device != device_ || h.index >= items_.size() || generations_[h.index] != h.generation ||
        !items_[h.index])
      return nullptr;
    return items_[h.index].get();
  }
  const T* get(Handle<Tag> h) const { return const_cast<ResourceTable*>(this)->get(h); }
  bool remove(Handle<Tag> h) {
    if (get(h) == nullptr) return false;
    items_[h.index].reset();
    free_.push_back(h.index);
    return true;
  }

 private:
  uint32_t device_;
  std::vector<std::unique_ptr<T>> items_;
  std::vector<uint32_t> generations_;
  std::vector<uint32_t> free_;
};

struct BufferResource {
  std::vector<std::byte> data;
};

// A texture's storage (core/texture_storage.hpp) and the render-target
// views of it that a pass renders into.
struct TextureResource : TextureStorage {
  TargetPlane target_plane(uint32_t level = 0, uint32_t layer = 0) {
    return TargetPlane{plane.data() + pixel_offset(level, layer) * bpp(), level_width(level), level_height(level),
                       bpp()};
  }
  TargetPlane stencil_plane(uint32_t level = 0, uint32_t layer = 0) {
    return TargetPlane{stencil.data() + pixel_offset(level, layer), level_width(level), level_height(level), 1};
  }
};

struct SamplerResource {
  SamplerDesc desc;
};

struct PipelineResource {
  Program program;
  const TargetKernels* kernels = nullptr;
  PipelineDesc desc;
};

// A colour tile layout's name, for messages.
inline const char* layout_text(ColorLayout l) {
  return l == ColorLayout::kR8 ? "R8" : l == ColorLayout::kRGBA32F ? "float RGBA" : "8-bit RGBA";
}

// A recorded draw, resolved at draw() time.
struct DrawRecord {
  const PipelineResource* pipe = nullptr;
  size_t uniform_offset = 0;        // into the pass's uniform arena
  size_t binding_offset = 0;        // into the pass's texture and sampler bindings
  FetchLayout fetch;
  IndexSource indices;
  std::unique_ptr<Assembly> assembly;
  uint32_t instance_count = 1, first_instance = 0;
  // Filled when the pass runs:
  uint32_t vertex_lo = 0, vertex_span = 0;  // shaded ids [lo, lo + span) per instance
  // Output slots per instance: span rounded up to whole vectors, so a
  // kernel's full-vector stores past an instance's last vertex land in its
  // own padding, never in the next instance's (shaded concurrently).
  size_t instance_stride = 0;
  uint64_t primitive_count = 0;             // all instances
  uint32_t primitives_per_instance = 0;
  size_t vertex_out = 0;                    // float offset of its outputs in the arena
  size_t vertex_stride = 0;                 // floats between output components
  size_t outcode_offset = 0;                // of its vertices' clip outcodes
  ClipPlanes planes;                        // the pass's fixed planes and the pipeline's user planes
  FragmentKernel fragment = nullptr;
  FragmentState fragment_state;
  SetupParams setup;
  HizView::Test hiz_test = HizView::Test::kNone;
  bool depth_bias = false;                  // apply pipe->desc.depth.bias to each set-up triangle
  uint32_t depth_unorm_bits = 0;            // 24 (D24), 16 (D16), 0 (D32F: float depth)
};

struct PassState {
  PassDesc desc;
  uint32_t width = 0, height = 0;
  uint32_t samples = 1;  // of every attachment
  ColorLayout color_layout = ColorLayout::kRGBA8;
  DepthLayout depth_layout = DepthLayout::kNone;
  TextureResource* color[kMaxColorTargets] = {};
  TextureResource* depth = nullptr;
  // The level and layer of each attachment the pass renders into.
  TargetPlane color_plane[kMaxColorTargets] = {};
  // Colour attachments' outputs (types.hpp): the texture, its plane, the
  // transform's uniforms, and the output of a tile that holds only the
  // attachment's clear colour.
  TextureResource* output[kMaxColorTargets] = {};
  TargetPlane output_plane[kMaxColorTargets] = {};
  ToneMapUniforms output_uniforms[kMaxColorTargets] = {};
  uint32_t output_clear[kMaxColorTargets] = {};
  float tile_clear[kMaxColorTargets][4] = {};  // the clear colour as the tile holds it
  bool any_output = false;
  // Every colour attachment has an output and is cleared and not stored,
  // and any depth attachment is cleared and not stored: a tile no draw
  // touches is its outputs' clear values alone.
  bool outputs_only = false;
  TargetPlane depth_plane{}, stencil_plane{};
  ViewportTransform viewport;
  ClipPlanes clip_base;  // without user planes
  PixelRect scissor;
  PixelRect clear_rect;  // within the target
  float depth_range[2] = {0, 1};  // the viewport's min and max depth
  std::vector<DrawRecord> draws;
  std::vector<std::byte> uniforms;
  // Each draw's kMaxTextureBindings textures and samplers, from
  // DrawRecord::binding_offset.
  std::vector<TextureBinding> textures;
  std::vector<SamplerBinding> samplers;
};

// A range of vertices of one instance of a draw, shaded as one job.
struct VertexBatch {
  uint32_t draw, instance, first, count;
};

// A range of primitives of one draw processed as one front-end job.
inline constexpr uint32_t kOutcodeNonFinite = 1u << 31;

struct BatchRange {
  uint32_t draw = 0;
  uint64_t first = 0, count = 0;
};

class DeviceImpl {
 public:
  explicit DeviceImpl(const DeviceDesc& desc, uint32_t threads, int64_t target);

  DeviceDesc desc;
  int64_t target = 0;
  ThreadPool pool;
  ResourceTable<BufferResource, BufferTag> buffers;
  ResourceTable<TextureResource, TextureTag> textures;
  ResourceTable<SamplerResource, SamplerTag> samplers;
  ResourceTable<PipelineResource, PipelineTag> pipelines;
  std::optional<PassState> pass;
  uint32_t last_tile_size = 0;
  FrameStats totals;

  // Runs the recorded pass (front_end.cpp and back_end.cpp).
  Status execute_pass();

 private:
  Status shade_vertices(PassState& pass);
  void prepare_outputs(PassState& pass);
  void run_front_end(PassState& pass, const TileGrid& grid, const std::vector<BatchRange>& batches,
                     size_t first, size_t count);
  void process_batch(PassState& pass, const TileGrid& grid, const BatchRange& range, BinBatch& out,
                     WorkerStats& stats);
  // A pass's bins flush in chunks: the first clears tiles, the last is the
  // pass's final word on them.
  void run_back_end(PassState& pass, const TileGrid& grid, size_t batch_count, bool first_chunk, bool last_chunk);
  void process_tile(PassState& pass, const TileGrid& grid, uint32_t tile, size_t batch_count,
                    bool first_chunk, bool last_chunk, uint32_t worker);

  SetupGroupFn setup_group_ = nullptr;        // SIMD setup for the device's target
  RasterizeTileFn rasterize_tile_ = nullptr;  // and its rasterizer
  OutcodesFn outcodes_ = nullptr;             // and its clip outcodes
  TileSimd tile_simd_;  // and its tile stores and clears
  ToneMapTileFn tone_map_tile_ = nullptr;  // and its colour attachments' outputs
  std::vector<VertexBatch> vertex_batches_;
  std::vector<BatchRange> batch_ranges_;
  std::vector<float> vertex_outputs_;
  std::vector<uint32_t> vertex_outcodes_;  // per shaded vertex; kOutcodeNonFinite for NaN or inf
  std::vector<BinBatch> bins_;
  std::vector<TileStore> tile_stores_;
  std::vector<CacheAlignedVector<Block>> block_scratch_;
  // Multisampled passes, per worker: each sample's blocks, their merged
  // per-sample masks (FragmentJob::sample_masks), and per block of the tile
  // its place in the merged list (-1: none yet).
  struct SampleScratch {
    CacheAlignedVector<Block> blocks;
    std::vector<uint16_t> masks;
    std::vector<int32_t> slot;
  };
  std::vector<SampleScratch> sample_scratch_;
  uint32_t rasterize_samples(const TriangleSetup& tri, const TileRect& rect, const SamplePosition* positions,
                             uint32_t samples, SampleScratch& sc, Block* out);
  std::vector<WorkerStats> worker_stats_;
};

}  // namespace tessera::detail
