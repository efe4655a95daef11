// The Device: owns resources (buffers, textures, pipelines), records passes
// and draws, and runs them through the pipeline's stages on its threads.
// Nothing here is global: two devices share nothing. Calls on one Device
// must come from one thread at a time.
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "tessera/image.hpp"
#include "tessera/program.hpp"
#include "tessera/result.hpp"
#include "tessera/types.hpp"

namespace tessera {

namespace detail {
class DeviceImpl;
}

class Device {
 public:
  // Fails for an impossible thread count or tile size, or a SIMD target
  // this CPU or build does not have.
  static Result<Device> create(const DeviceDesc& desc = {});

  Device(Device&&) noexcept;
  Device& operator=(Device&&) noexcept;
  ~Device();

  Result<Buffer> create_buffer(const BufferDesc& desc);
  Result<Texture> create_texture(const TextureDesc& desc);
  // Fails for a state outside SamplerDesc's ranges (NaN, lod_bias beyond
  // +-16, max_anisotropy outside 1..16, max_lod < min_lod, an unknown enum).
  Result<Sampler> create_sampler(const SamplerDesc& desc);
  // The program's Attributes fields must match desc's vertex attributes.
  Result<Pipeline> create_pipeline(const Program& program, const PipelineDesc& desc);
  Status destroy(Buffer buffer);
  Status destroy(Texture texture);
  Status destroy(Sampler sampler);
  Status destroy(Pipeline pipeline);
  // Replaces a buffer's contents; the size must stay within the buffer.
  Status update_buffer(Buffer buffer, size_t offset, std::span<const std::byte> data);

  // A pass renders draws into its attachments; end_pass runs it to completion.
  Status begin_pass(const PassDesc& desc);
  Status draw(Pipeline pipeline, const DrawDesc& desc);
  Status end_pass();

  // Texture contents, bytes_per_pixel(format) a pixel in the layout
  // types.hpp gives each format (RGBA8 4 bytes, R8 1, RGBA16F four halves,
  // D32F a float, D16 a uint16, D24S8 a uint32 depth << 8 | stencil,
  // D32F_S8 a float then a uint32 stencil), rows top to bottom. A
  // multisampled texture is its samples one after another, each a whole
  // image in that layout (sample 0 first).
  Status read_texture(Texture texture, std::span<std::byte> out) const;
  // Replaces a texture's contents, in read_texture's layout (not while a
  // pass is open; D32F and D32F_S8 depths must lie in [0, 1]).
  Status write_texture(Texture texture, std::span<const std::byte> data);
  // The same for a region of one level of one layer, rows tightly packed
  // (single-sample textures; not while a pass is open).
  Status write_texture(Texture texture, const TextureRegion& region, std::span<const std::byte> data);
  Status read_texture(Texture texture, const TextureRegion& region, std::span<std::byte> out) const;
  // Levels 1 .. mip_levels - 1 of every layer from level 0, each from the
  // one above: a 2 x 2 box where both sides halve exactly, and where a
  // side is odd, the box of the exact footprint (three texels weighted by
  // how much of each the smaller texel covers). sRGB is filtered in linear;
  // 8-bit UNORM channels round half up, (a + b + c + d + 2) / 4 for a 2 x 2
  // box. Colour formats only; run again after rendering into level 0.
  Status generate_mipmaps(Texture texture);
  // The accumulation buffer (types.hpp's AccumOp): `accum` is RGBA32F, the
  // same size as the colour texture `color`; `value` must be finite. Not
  // while a pass is open.
  Status accumulate(AccumOp op, Texture accum, Texture color, float value);
  // Averages each pixel's samples of the multisampled colour texture `src`
  // into the single-sample `dst` of the same size and format (a box filter:
  // UNORM channels, RGB565's fields included, as the rounded mean of their
  // stored values; sRGB colour averaged in linear and encoded again; float
  // ones as the sum in sample order times 1 / samples, RGBA16F rounded back
  // to halves). Not while a pass is open.
  Status resolve(Texture src, Texture dst);
  // An 8-bit colour texture as an image: R8 1 channel, the others RGBA
  // (BGRA8 reordered, sRGB bytes as stored, RGB565 and RG8 expanded to 8
  // bits, blue 0 and alpha 255 where the format has none). Float formats:
  // read_texture and image16_from_texels (image.hpp).
  Result<Image> read_image(Texture texture) const;
  // What a live texture was created with (mip_levels resolved, never 0),
  // so that passes built on the device (src/post) can check their inputs.
  Result<TextureDesc> texture_desc(Texture texture) const;

  // Statistics since the last reset_stats(), summed over all workers.
  FrameStats stats() const;
  void reset_stats();

  uint32_t thread_count() const;
  SimdTarget simd_target() const;
  // Tile size chosen for the last pass.
  uint32_t last_tile_size() const;

 private:
  explicit Device(std::unique_ptr<detail::DeviceImpl> impl);
  std::unique_ptr<detail::DeviceImpl> impl_;
};

}  // namespace tessera
