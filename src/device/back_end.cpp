// The back end of a pass: one job per screen tile. The worker that takes a
// tile clears or loads its buffers, replays the tile's bins batch by batch
// in submission order (rasterize, then the draw's fragment kernel on the
// covered blocks), and stores the tile back: the last chunk also writes the
// colour attachments' outputs (resolved, tone mapped, encoded) from the
// tile. No locks: a tile has one owner.
#include <algorithm>

#include "device/device_impl.hpp"
#include "texture/sampler.hpp"

namespace tessera::detail {

namespace {

// Sample s of a multisampled target: the planes follow one another.
TargetPlane sample_plane(TargetPlane p, uint32_t s) {
  p.data += size_t(p.width) * p.height * p.bytes_per_pixel * s;
  return p;
}

}  // namespace

void DeviceImpl::run_back_end(PassState& p, const TileGrid& grid, size_t batch_count, bool first_chunk,
                              bool last_chunk) {
  pool.run(grid.count(), [&](uint32_t tile, uint32_t worker) {
    process_tile(p, grid, tile, batch_count, first_chunk, last_chunk, worker);
  });
}

void DeviceImpl::process_tile(PassState& p, const TileGrid& grid, uint32_t tile, size_t batch_count,
                              bool first_chunk, bool last_chunk, uint32_t worker) {
  bool has_work = false;
  for (size_t b = 0; b < batch_count && !has_work; ++b)
    has_work = bins_[b].tile_start[tile + 1] > bins_[b].tile_start[tile];
  const int32_t x0 = int32_t((tile % grid.tiles_x) * grid.tile_size);
  const int32_t y0 = int32_t((tile / grid.tiles_x) * grid.tile_size);
  // The part of the clear rectangle in this tile (within the target), in
  // pixels from the tile's origin; whole when it covers all the tile holds.
  const int32_t size = int32_t(grid.tile_size);
  const int32_t in_x1 = std::min(x0 + size, int32_t(p.width)), in_y1 = std::min(y0 + size, int32_t(p.height));
  const int32_t cx0 = std::max(p.clear_rect.x0, x0), cy0 = std::max(p.clear_rect.y0, y0);
  const int32_t cx1 = std::min(p.clear_rect.x1, in_x1), cy1 = std::min(p.clear_rect.y1, in_y1);
  const bool clear_any = cx0 < cx1 && cy0 < cy1;
  const bool clear_all = clear_any && cx0 == x0 && cy0 == y0 && cx1 == in_x1 && cy1 == in_y1;
  bool clears = false;
  if (first_chunk && clear_any) {
    for (uint32_t i = 0; i < p.desc.color_count; ++i) clears = clears || p.desc.color[i].clear;
    clears = clears || (p.depth != nullptr && p.desc.depth.clear);
  }
  // A last chunk writes every tile's outputs, from what earlier chunks
  // stored when this one brings nothing.
  if (!has_work && !clears && !(last_chunk && p.any_output)) return;

  TileStore& ts = tile_stores_[worker];
  ts.begin_tile(x0, y0);
  if (!has_work && clear_all && first_chunk && last_chunk && p.outputs_only) {
    // Only the clear colours: what the outputs hold is known already.
    for (uint32_t i = 0; i < p.desc.color_count; ++i) ts.fill_output(p.output_plane[i], p.output_clear[i], true);
    return;
  }
  const auto rx0 = uint32_t(cx0 - x0), ry0 = uint32_t(cy0 - y0), rx1 = uint32_t(cx1 - x0), ry1 = uint32_t(cy1 - y0);
  for (uint32_t s = 0; s < p.samples; ++s) {
    ts.select_sample(s);
    for (uint32_t i = 0; i < p.desc.color_count; ++i) {
      const bool clear = first_chunk && clear_any && p.desc.color[i].clear;
      if (clear && clear_all) {
        ts.clear_color(i, p.desc.color[i].clear_color.data());
      } else {
        ts.load_color(i, sample_plane(p.color_plane[i], s));
        if (clear) ts.clear_color_rect(i, p.desc.color[i].clear_color.data(), rx0, ry0, rx1, ry1);
      }
    }
    if (p.depth != nullptr) {
      TargetPlane stencil = sample_plane(p.stencil_plane, s);
      const TargetPlane* sp = p.depth->has_stencil_plane() ? &stencil : nullptr;
      const bool clear = first_chunk && clear_any && p.desc.depth.clear;
      if (clear && clear_all) {
        ts.clear_depth(p.desc.depth.clear_depth, p.desc.depth.clear_stencil);
      } else {
        ts.load_depth(sample_plane(p.depth_plane, s), sp);
        if (clear) ts.clear_depth_rect(p.desc.depth.clear_depth, p.desc.depth.clear_stencil, rx0, ry0, rx1, ry1);
      }
    }
  }

  TileRect rect{x0, y0, grid.tile_size / kBlockSize, grid.tile_size / kBlockSize};
  Block* blocks = block_scratch_[worker].data();
  SampleScratch& sc = sample_scratch_[worker];
  const SamplePosition* positions = sample_positions(p.samples);
  WorkerStats& stats = worker_stats_[worker];
  TileBuffers& tile_buffers = ts.buffers();
  RasterCounters counters;
  size_t last_batch = 0;  // the last batch with triangles in this tile
  for (size_t b = 0; b < batch_count; ++b)
    if (bins_[b].tile_start[tile + 1] > bins_[b].tile_start[tile]) last_batch = b;
  for (size_t b = 0; b < batch_count; ++b) {
    const BinBatch& batch = bins_[b];
    const uint32_t begin = batch.tile_start[tile], end = batch.tile_start[tile + 1];
    if (begin == end) continue;
    const DrawRecord& rec = p.draws[batch.draw];
    HizView hiz;
    if (p.depth != nullptr) {
      hiz.test = rec.hiz_test;
      hiz.max = tile_buffers.hiz_max;
      hiz.min = tile_buffers.hiz_min;
    }
    FragmentJob job;
    job.tile = &tile_buffers;
    job.uniforms = p.uniforms.data() + rec.uniform_offset;
    job.state = &rec.fragment_state;
    job.stats = &stats;
    job.textures = p.textures.data() + rec.binding_offset;
    job.samplers = p.samplers.data() + rec.binding_offset;
    for (uint32_t e = begin; e < end; ++e) {
      const TriangleSetup& tri = batch.triangle(batch.entries[e]);
      const uint32_t n = p.samples == 1 ? rasterize_tile_(tri, rect, hiz, blocks, &counters)
                                        : rasterize_samples(tri, rect, positions, p.samples, sc, blocks);
      if (n == 0) continue;
      job.tri = &tri;
      job.blocks = blocks;
      job.block_count = n;
      job.sample_masks = p.samples == 1 ? nullptr : sc.masks.data();
      job.refresh_hiz = b != last_batch || e + 1 != end;
      rec.fragment(job);
    }
  }
  stats.fragments_depth_rejected += counters.hiz_rejected_samples;
  stats.texels_fetched += take_texel_count();

  // The last chunk's stores bypass the caches: nothing reads the tile again
  // this pass, while an earlier chunk's tile is loaded again by the next
  // (so it is stored even for a transient attachment, store == false).
  if (last_chunk && p.any_output)
    for (uint32_t i = 0; i < p.desc.color_count; ++i)
      if (p.output[i] != nullptr)
        ts.store_output(i, p.output_plane[i], p.output_uniforms[i], p.desc.color[i].clear ? p.tile_clear[i] : nullptr,
                        p.output_clear[i], true);
  for (uint32_t s = 0; s < p.samples; ++s) {
    ts.select_sample(s);
    for (uint32_t i = 0; i < p.desc.color_count; ++i)
      if (p.desc.color[i].store || !last_chunk) ts.store_color(i, sample_plane(p.color_plane[i], s), last_chunk);
    if (p.depth != nullptr && (p.desc.depth.store || !last_chunk)) {
      TargetPlane stencil = sample_plane(p.stencil_plane, s);
      ts.store_depth(sample_plane(p.depth_plane, s),
                     p.depth->has_stencil_plane() ? &stencil : nullptr, last_chunk);
    }
  }
}

// Each sample's coverage is the triangle moved by minus the sample's offset
// from the pixel centre, rasterized at pixel centres: edge E(x + o) =
// E(x) + A o_x + B o_y, so C grows by A o_x + B o_y (exact integers; the
// top-left rule folded into C is kept). The rasterizer reads only the
// setup's edges and bounds (hierarchical depth is off with several
// samples), so a copy of the fixed part is enough. The per-sample block
// lists are merged into `out` in order of first appearance, their masks
// into sc.masks.
uint32_t DeviceImpl::rasterize_samples(const TriangleSetup& tri, const TileRect& rect,
                                       const SamplePosition* positions, uint32_t samples, SampleScratch& sc,
                                       Block* out) {
  const HizView no_hiz;
  RasterCounters counters;
  uint32_t n = 0;
  for (uint32_t s = 0; s < samples; ++s) {
    TriangleSetup moved = tri;
    const int64_t ox = positions[s].x - kSubpixelScale / 2, oy = positions[s].y - kSubpixelScale / 2;
    for (int i = 0; i < 3; ++i) moved.edge_c[i] += int64_t(tri.edge_a[i]) * ox + int64_t(tri.edge_b[i]) * oy;
    const uint32_t m = rasterize_tile_(moved, rect, no_hiz, sc.blocks.data(), &counters);
    for (uint32_t i = 0; i < m; ++i) {
      const Block& b = sc.blocks[i];
      int32_t& slot = sc.slot[size_t(b.by) * rect.blocks_x + b.bx];
      if (slot < 0) {
        slot = int32_t(n);
        out[n] = Block{b.bx, b.by, 0};
        std::fill_n(sc.masks.data() + size_t(n) * samples, samples, uint16_t(0));
        ++n;
      }
      out[slot].mask = uint16_t(out[slot].mask | b.mask);
      sc.masks[size_t(slot) * samples + s] = b.mask;
    }
  }
  for (uint32_t i = 0; i < n; ++i) sc.slot[size_t(out[i].by) * rect.blocks_x + out[i].bx] = -1;
  return n;
}

}  // namespace tessera::detail
