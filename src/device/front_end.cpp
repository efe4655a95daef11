// The front end of a pass: vertex shading over fixed-size vertex batches,
// then primitive batches (assemble, clip, divide, setup, bin), each on any
// worker, each writing only its own output; and the pass loop that runs the
// back end whenever the bins reach their memory budget. Batch boundaries
// depend only on the draws, never on threads, so the image does not either.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include "device/device_impl.hpp"
#include "output/blend.hpp"

namespace tessera::detail {

namespace {

constexpr uint32_t kVertexBatch = 1024;
constexpr uint32_t kPrimitiveBatch = 1024;
constexpr uint32_t kTileCacheBudget = 64u << 10;

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

uint32_t choose_tile_size(const PassState& pass, uint32_t requested) {
  if (requested != 0) return requested;
  uint32_t bytes = 0;
  for (uint32_t i = 0; i < pass.desc.color_count; ++i)
    bytes += pass.color_layout == ColorLayout::kR8 ? 1 : pass.color_layout == ColorLayout::kRGBA32F ? 16 : 4;
  if (pass.depth != nullptr) bytes += pass.depth->has_stencil_plane() ? 5 : 4;
  bytes *= pass.samples;
  // A multisampled tile may take up to four times the budget: its samples
  // are touched together, and tiles of a quarter of the side would cost
  // more in binning and per-tile work than the cache they save (16-pixel
  // tiles at 4x made DamagedHelmet's frame 5% slower than 32-pixel ones).
  const uint32_t budget = kTileCacheBudget * std::min<uint32_t>(pass.samples, 4);
  uint32_t size = 128;
  while (size > 16 && size * size * bytes > budget) size /= 2;
  return size;
}

}  // namespace

// What an output holds where its tile holds only the attachment's clear
// colour: the kernel's result on one block of it, as the tile holds it
// (RGBA16F rounds the colour to halves), in every sample plane.
void DeviceImpl::prepare_outputs(PassState& p) {
  for (uint32_t i = 0; i < p.desc.color_count; ++i) {
    if (p.output[i] == nullptr || !p.desc.color[i].clear) continue;
    const bool half = p.color[i]->desc.format == Format::kRGBA16_FLOAT;
    for (int c = 0; c < 4; ++c) {
      const float v = p.desc.color[i].clear_color[size_t(c)];
      p.tile_clear[i][c] = half ? round_to_half(v) : v;
    }
    alignas(64) float block[kMaxSamples * 64];
    for (uint32_t s = 0; s < p.samples; ++s)
      for (int c = 0; c < 4; ++c) std::fill_n(block + s * 64 + c * 16, 16, p.tile_clear[i][c]);
    alignas(64) uint32_t out[kBlockPixels];
    tone_map_tile_(block, 64, p.samples, 1, half, p.output_uniforms[i], nullptr, 0, out);
    p.output_clear[i] = out[0];
  }
}

Status DeviceImpl::execute_pass() {
  PassState& p = *pass;
  const auto t_start = std::chrono::steady_clock::now();
  for (auto& s : worker_stats_) s = WorkerStats{};

  const uint32_t tile_size = choose_tile_size(p, desc.tile_size);
  last_tile_size = tile_size;
  TileGrid grid;
  grid.tile_size = tile_size;
  grid.tiles_x = (p.width + tile_size - 1) / tile_size;
  grid.tiles_y = (p.height + tile_size - 1) / tile_size;
  grid.sample_lo = sample_offset_min(p.samples);
  grid.sample_hi = sample_offset_max(p.samples);
  TileLayout layout;
  layout.color_count = p.desc.color_count;
  layout.color_bytes = p.color_layout == ColorLayout::kR8 ? 1 : p.color_layout == ColorLayout::kRGBA32F ? 16 : 4;
  for (uint32_t i = 0; i < p.desc.color_count; ++i) layout.color_format[i] = p.color[i]->desc.format;
  layout.depth = p.depth_layout;
  if (p.depth != nullptr) layout.depth_format = p.depth->desc.format;
  layout.tile_size = tile_size;
  layout.samples = p.samples;
  layout.store_blocks32 = tile_simd_.store_blocks32;
  layout.fill32 = tile_simd_.fill32;
  if (p.any_output) layout.tone_map_tile = tone_map_tile_;
  for (auto& ts : tile_stores_) ts.prepare(layout);
  prepare_outputs(p);
  const size_t tile_blocks = size_t(tile_size / kBlockSize) * (tile_size / kBlockSize);
  for (auto& b : block_scratch_) b.resize(tile_blocks);
  if (p.samples > 1) {
    for (auto& sc : sample_scratch_) {
      sc.blocks.resize(tile_blocks);
      sc.masks.resize(tile_blocks * p.samples);
      sc.slot.assign(tile_blocks, -1);
    }
  }

  if (Status s = shade_vertices(p); !s) return s;

  // Primitive batches, and the chunks of them whose bins fit the budget.
  // Work lists live in the device and keep their capacity: after the first
  // frame a pass allocates nothing here.
  std::vector<BatchRange>& batches = batch_ranges_;
  batches.clear();
  for (uint32_t d = 0; d < p.draws.size(); ++d) {
    const DrawRecord& rec = p.draws[d];
    for (uint64_t first = 0; first < rec.primitive_count; first += kPrimitiveBatch)
      batches.push_back({d, first, std::min<uint64_t>(kPrimitiveBatch, rec.primitive_count - first)});
  }
  double front_ms = ms_since(t_start), back_ms = 0;
  uint32_t flushes = 0;
  size_t next = 0;
  bool first_chunk = true;
  do {
    // A chunk takes batches until their estimated bin memory reaches the
    // budget (always at least one), so its size follows from the draws alone.
    size_t count = 0, estimate = 0;
    while (next + count < batches.size()) {
      const BatchRange& b = batches[next + count];
      const size_t bytes = b.count * (setup_bytes(p.draws[b.draw].setup.varying_count) + 16);
      if (count > 0 && estimate + bytes > desc.bin_memory) break;
      estimate += bytes;
      ++count;
    }
    auto t0 = std::chrono::steady_clock::now();
    run_front_end(p, grid, batches, next, count);
    front_ms += ms_since(t0);
    t0 = std::chrono::steady_clock::now();
    run_back_end(p, grid, count, first_chunk, next + count == batches.size());
    back_ms += ms_since(t0);
    ++flushes;
    first_chunk = false;
    next += count;
  } while (next < batches.size());

  for (const auto& s : worker_stats_) {
    totals.primitives_in += s.primitives_in;
    totals.primitives_culled += s.primitives_culled;
    totals.primitives_clipped += s.primitives_clipped;
    totals.vertices_shaded += s.vertices_shaded;
    totals.fragments_shaded += s.fragments_shaded;
    totals.fragments_depth_rejected += s.fragments_depth_rejected;
    totals.fragments_alpha_rejected += s.fragments_alpha_rejected;
    totals.fragments_chroma_rejected += s.fragments_chroma_rejected;
    totals.fragments_stencil_rejected += s.fragments_stencil_rejected;
    totals.fragments_tested += s.fragments_tested;
    totals.fragments_blended += s.fragments_blended;
    totals.pixels_written += s.pixels_written;
    totals.texels_fetched += s.texels_fetched;
  }
  totals.front_end_ms += front_ms;
  totals.back_end_ms += back_ms;
  totals.flushes += flushes;
  return {};
}

Status DeviceImpl::shade_vertices(PassState& p) {
  std::vector<VertexBatch>& jobs = vertex_batches_;
  jobs.clear();
  size_t total = 0, total_outcodes = 0;
  for (uint32_t d = 0; d < p.draws.size(); ++d) {
    DrawRecord& rec = p.draws[d];
    const ShaderInfo& info = rec.pipe->program.info();
    uint32_t lo = 0, hi = 0;
    rec.primitives_per_instance = rec.assembly->primitive_count();
    bool any = rec.primitives_per_instance > 0 && rec.assembly->vertex_range(&lo, &hi);
    // Ids past what every per-vertex attribute can read belong to dropped
    // primitives; they are not shaded.
    if (any && rec.fetch.vertex_limit != 0xFFFFFFFFu) {
      if (lo >= rec.fetch.vertex_limit) any = false;
      hi = std::min(hi, rec.fetch.vertex_limit - 1);
    }
    if (!any) {
      rec.primitive_count = 0;
      continue;
    }
    rec.vertex_lo = lo;
    rec.vertex_span = hi - lo + 1;
    rec.primitive_count = uint64_t(rec.primitives_per_instance) * rec.instance_count;
    rec.instance_stride = (size_t(rec.vertex_span) + 15) & ~size_t(15);
    // Vertex slots are 32-bit (gathers index them): a pass holds under 2^31.
    if (double(rec.instance_stride) * rec.instance_count > double(1u << 31) - 64)
      return Error{ErrorCode::kInvalidSize, "draw " + std::to_string(d) + ": " + std::to_string(rec.vertex_span) +
                                                " vertices x " + std::to_string(rec.instance_count) +
                                                " instances exceed the 2^31 vertex outputs a pass holds"};
    const size_t per_component = rec.instance_stride * rec.instance_count;
    rec.vertex_stride = (per_component + 16 + 15) & ~size_t(15);
    rec.vertex_out = total;
    total += rec.vertex_stride * (4 + info.varying_count);
    rec.outcode_offset = total_outcodes;
    total_outcodes += per_component;
    const PipelineDesc& pd = rec.pipe->desc;
    rec.planes = p.clip_base;
    for (uint32_t i = 0; i < pd.clip_plane_count; ++i) {
      const auto& u = pd.clip_planes[i];
      rec.planes.planes[kClipFirstUser + i] = ClipPlane{u[0], u[1], u[2], u[3]};
    }
    rec.planes.count = kClipFirstUser + int(pd.clip_plane_count);
    if (pd.depth.clamp) {
      // No near or far clipping: both planes become w >= 0, which the w
      // plane already implies.
      rec.planes.planes[kClipNear] = ClipPlane{0, 0, 0, 1};
      rec.planes.planes[kClipFar] = ClipPlane{0, 0, 0, 1};
    }
    for (uint32_t i = 0; i < rec.instance_count; ++i)
      for (uint32_t v = 0; v < rec.vertex_span; v += kVertexBatch)
        jobs.push_back({d, i, v, std::min(kVertexBatch, rec.vertex_span - v)});
  }
  try {
    if (vertex_outputs_.size() < total) vertex_outputs_.resize(total);
    if (vertex_outcodes_.size() < total_outcodes) vertex_outcodes_.resize(total_outcodes);
  } catch (const std::bad_alloc&) {
    return Error{ErrorCode::kOutOfMemory, "not enough memory for the pass's " + std::to_string(total) +
                                              " shaded vertex components"};
  }
  pool.run(uint32_t(jobs.size()), [&](uint32_t j, uint32_t worker) {
    const VertexBatch& b = jobs[j];
    const DrawRecord& rec = p.draws[b.draw];
    VertexJob job;
    job.attributes = rec.fetch.sources;
    job.uniforms = p.uniforms.data() + rec.uniform_offset;
    job.first = rec.vertex_lo + b.first;
    job.count = b.count;
    job.instance = rec.first_instance + b.instance;
    job.out = vertex_outputs_.data() + rec.vertex_out;
    job.out_stride = rec.vertex_stride;
    job.out_first = size_t(b.instance) * rec.instance_stride + b.first;
    rec.pipe->kernels->vertex(job);
    worker_stats_[worker].vertices_shaded += b.count;
    // Outcodes once per vertex rather than once per primitive using it.
    uint32_t* codes = vertex_outcodes_.data() + rec.outcode_offset + job.out_first;
    if (outcodes_ != nullptr) {
      outcodes_(job.out + job.out_first, job.out_stride, b.count, rec.planes, codes);
      return;
    }
    for (uint32_t i = 0; i < b.count; ++i) {
      float pos[4];
      for (int c = 0; c < 4; ++c) pos[c] = job.out[size_t(c) * job.out_stride + job.out_first + i];
      const bool finite = std::isfinite(pos[0]) && std::isfinite(pos[1]) && std::isfinite(pos[2]) &&
                          std::isfinite(pos[3]);
      codes[i] = finite ? clip_outcode(pos, rec.planes) : kOutcodeNonFinite;
    }
  });
  return {};
}

void DeviceImpl::run_front_end(PassState& p, const TileGrid& grid, const std::vector<BatchRange>& batches,
                               size_t first, size_t count) {
  if (bins_.size() < count) bins_.resize(count);
  pool.run(uint32_t(count), [&](uint32_t j, uint32_t worker) {
    process_batch(p, grid, batches[first + j], bins_[j], worker_stats_[worker]);
  });
}

void DeviceImpl::process_batch(PassState& p, const TileGrid& grid, const BatchRange& range, BinBatch& out,
                               WorkerStats& stats) {
  const DrawRecord& rec = p.draws[range.draw];
  const PipelineDesc& pd = rec.pipe->desc;
  const uint32_t nvary = rec.setup.varying_count;
  const int stride = int(4 + nvary);
  out.reset(range.draw, setup_bytes(nvary));

  const ClipPlanes& planes = rec.planes;
  const uint32_t* outcodes = vertex_outcodes_.data() + rec.outcode_offset;

  const uint32_t per = vertices_per_primitive(pd.topology);
  const float* vout = vertex_outputs_.data() + rec.vertex_out;
  const bool triangles = per == 3;
  const bool fill = pd.polygon_mode == PolygonMode::kFill;

  // Vertices of the current primitive in AoS (posClip then varyings).
  float verts[3][kMaxClipStride];
  float poly[kMaxClipVertices * kMaxClipStride];
  WinVertex win[kMaxClipVertices];
  bool emitted = false;

  auto emit = [&](const WinVertex v[3], bool cull, const float* provoking) {
    TriangleSetup* tri = out.next_triangle();
    if (setup_triangle(v, rec.setup, cull, provoking, tri) == SetupResult::kEmitted) {
      // Bias moves polygons (in any polygon mode), not line or point primitives.
      if (rec.depth_bias && triangles) apply_depth_bias(tri, pd.depth.bias, rec.depth_unorm_bits);
      out.commit_triangle();
      emitted = true;
    }
  };
  // The quads of lines and points face as their primitive does: front for
  // line and point primitives, the polygon's way in the line and point
  // polygon modes (so two-sided stencil and front_facing see it), whatever
  // way the quad's own triangles wind.
  auto emit_quad = [&](const WinVertex q[6], const float* provoking, bool front) {
    for (int h = 0; h < 2; ++h) {
      TriangleSetup* tri = out.next_triangle();
      if (setup_triangle(q + 3 * h, rec.setup, false, provoking, tri) != SetupResult::kEmitted) continue;
      tri->flags = front ? tri->flags | kTriangleFrontFacing : tri->flags & ~kTriangleFrontFacing;
      if (rec.depth_bias && triangles) apply_depth_bias(tri, pd.depth.bias, rec.depth_unorm_bits);
      out.commit_triangle();
      emitted = true;
    }
  };
  auto emit_line = [&](const WinVertex& a, const WinVertex& b, const float* provoking, bool front = true) {
    WinVertex q[6];
    line_quad(a, b, q);
    emit_quad(q, provoking, front);
  };
  auto emit_point = [&](const WinVertex& v, const float* provoking, bool front = true) {
    WinVertex q[6];
    point_quad(v, pd.point_size, q);
    emit_quad(q, provoking, front);
  };
  // A polygon of n window vertices (a fan) as the polygon mode draws it;
  // culling uses its first triangle, which has the polygon's orientation.
  auto emit_polygon = [&](const WinVertex* w, int n, const float* provoking) {
    if (fill) {
      for (int k = 1; k + 1 < n; ++k) {
        const WinVertex t[3] = {w[0], w[k], w[k + 1]};
        emit(t, true, provoking);
      }
      return;
    }
    bool front = true;
    if (cull_triangle(w, rec.setup, &front) != SetupResult::kEmitted) return;
    for (int k = 0; k < n; ++k) {
      if (pd.polygon_mode == PolygonMode::kLine) {
        emit_line(w[k], w[(k + 1) % n], provoking, front);
      } else {
        emit_point(w[k], provoking, front);
      }
    }
  };

  // Filled triangles that need no clipping are set up SIMD-wide, a group at
  // a time; a group is flushed before any other primitive so that the
  // batch's order stays the submission order.
  SetupGroup group;
  group.vertices = vout;
  group.stride = rec.vertex_stride;
  const size_t record = setup_bytes(nvary);
  SetupResult results[kSetupGroup];
  // Set up straight into the batch, then close the gaps culled ones leave.
  auto flush_group = [&]() {
    if (group.count == 0) return;
    auto* base = reinterpret_cast<std::byte*>(out.reserve(group.count));
    setup_group_(group, rec.setup, base, record, results);
    uint32_t kept = 0;
    for (uint32_t i = 0; i < group.count; ++i) {
      if (results[i] != SetupResult::kEmitted) {
        ++stats.primitives_culled;
        continue;
      }
      if (kept != i) std::memcpy(base + kept * record, base + i * record, record);
      ++kept;
    }
    if (rec.depth_bias)
      for (uint32_t i = 0; i < kept; ++i)
        apply_depth_bias(reinterpret_cast<TriangleSetup*>(base + i * record), pd.depth.bias, rec.depth_unorm_bits);
    for (uint32_t i = 0; i < kept; ++i) out.commit_triangle();
    group.count = 0;
  };

  // Vertex ids a run of primitives of one instance at a time.
  uint32_t run_ids[kPrimitiveBatch * 3];
  uint64_t run_end = range.first;
  const uint32_t* ids = run_ids;
  stats.primitives_in += range.count;
  // The instance and the primitive within it, stepped rather than divided.
  uint32_t instance = uint32_t(range.first / rec.primitives_per_instance);
  uint32_t local = uint32_t(range.first % rec.primitives_per_instance);
  for (uint64_t prim = range.first; prim < range.first + range.count;
       ++prim, ids += per, local = local + 1 == rec.primitives_per_instance ? (++instance, 0) : local + 1) {
    emitted = false;
    if (prim == run_end) {
      const uint32_t n = uint32_t(std::min<uint64_t>(range.first + range.count - prim,
                                                     rec.primitives_per_instance - local));
      rec.assembly->vertices(local, n, run_ids);
      ids = run_ids;
      run_end = prim + n;
    }
    bool valid = true;
    uint32_t oc_and = 0xFFFFFFFFu, oc_or = 0;
    uint32_t slots[3] = {0, 0, 0};
    for (uint32_t k = 0; k < per && valid; ++k) {
      // Ids outside the shaded range read past a vertex buffer: drop.
      if (ids[k] == kInvalidVertex || ids[k] < rec.vertex_lo || ids[k] - rec.vertex_lo >= rec.vertex_span) {
        valid = false;
        break;
      }
      slots[k] = uint32_t(size_t(instance) * rec.instance_stride + (ids[k] - rec.vertex_lo));
      const uint32_t oc = outcodes[slots[k]];
      valid = valid && !(oc & kOutcodeNonFinite);
      oc_and &= oc;
      oc_or |= oc;
    }
    if (!valid || oc_and != 0) {
      ++stats.primitives_culled;
      continue;
    }
    if (triangles && fill && oc_or == 0 && setup_group_ != nullptr) {
      for (int k = 0; k < 3; ++k) group.slots[group.count][k] = slots[k];
      if (++group.count == kSetupGroup) flush_group();
      continue;
    }
    flush_group();
    for (uint32_t k = 0; k < per; ++k)
      for (int c = 0; c < stride; ++c) verts[k][c] = vout[size_t(c) * rec.vertex_stride + slots[k]];
    const float* provoking = verts[0] + 4;
    if (oc_or != 0) ++stats.primitives_clipped;
    if (triangles) {
      if (oc_or == 0) {
        for (int k = 0; k < 3; ++k) win[k] = to_window(verts[k], rec.setup.viewport, verts[k] + 4);
        emit_polygon(win, 3, provoking);
      } else {
        const int n = clip_triangle(verts[0], verts[1], verts[2], stride, planes, oc_or, poly);
        for (int k = 0; k < n; ++k)
          win[k] = to_window(poly + k * stride, rec.setup.viewport, poly + k * stride + 4);
        if (n >= 3) emit_polygon(win, n, provoking);
      }
    } else if (per == 2) {
      float a[kMaxClipStride], b[kMaxClipStride];
      const float* pa = verts[0];
      const float* pb = verts[1];
      if (oc_or != 0) {
        if (!clip_line(verts[0], verts[1], stride, planes, oc_or, a, b)) {
          ++stats.primitives_culled;
          continue;
        }
        pa = a, pb = b;
      }
      emit_line(to_window(pa, rec.setup.viewport, pa + 4), to_window(pb, rec.setup.viewport, pb + 4), provoking);
    } else {
      // A point outside any plane is dropped whole, as OpenGL clips points.
      if (oc_or == 0) emit_point(to_window(verts[0], rec.setup.viewport, verts[0] + 4), provoking);
    }
    if (!emitted) ++stats.primitives_culled;
  }
  flush_group();
  bin_triangles(out, grid);
}

}  // namespace tessera::detail
