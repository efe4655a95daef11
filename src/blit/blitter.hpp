// Stage 13, blit: what happens to a texture's texels outside a pass. Read
// and write of texels (whole textures or regions, depth with stencil
// interleaved), 8-bit images read back, mip chains generated from level 0,
// multisampled textures resolved and the accumulation buffer. Device's
// calls of the same names check handles and the pass state, then call these.
#pragma once

#include <cstddef>
#include <span>

#include "core/texture_storage.hpp"
#include "tessera/image.hpp"
#include "tessera/result.hpp"
#include "tessera/types.hpp"

namespace tessera::detail {

class ThreadPool;

// Texels in read_texture's layout (types.hpp): the whole texture, every
// sample of it, or one region of one level and layer.
Status read_texels(const TextureStorage& t, std::span<std::byte> out);
Status read_texels(const TextureStorage& t, const TextureRegion& region, std::span<std::byte> out);
// The same layout written in; float depth outside [0, 1] is refused before
// anything is written.
Status write_texels(TextureStorage& t, std::span<const std::byte> data);
Status write_texels(TextureStorage& t, const TextureRegion& region, std::span<const std::byte> data);

// Level 0 of a one-sample 8-bit colour texture as an Image: RGBA, or grey
// for R8 (texel_copy.cpp, as the texel read-backs are).
Result<Image> read_image(const TextureStorage& t);

// Every level below 0 of every layer, each from the one above (mipmaps.cpp),
// on the pool's threads when given.
Status generate_mipmaps(TextureStorage& t, ThreadPool* pool = nullptr);

// One accumulation-buffer operation of OpenGL's glAccum on an RGBA32F
// texture and a colour texture of its size (accumulate.cpp). The operation
// and value are valid (Device::accumulate checks them).
Status accumulate(AccumOp op, TextureStorage& accum, TextureStorage& color, float value);

// The mean of each pixel's samples into a one-sample texture of the same
// format and size (resolve.cpp), on the pool's threads with the kernels of
// Highway target `target`; the same bytes for any thread count and target.
Status resolve(const TextureStorage& src, TextureStorage& dst, ThreadPool& pool, int64_t target);

}  // namespace tessera::detail
