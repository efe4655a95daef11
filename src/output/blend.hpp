// Stage 12's blending as a scalar reference: one pixel's colour after the
// blend state of types.hpp, with the float operations of the fragment
// kernel's blend_color (include/tessera/shader.hpp) in the same order, so
// tests can require equal bits. Also the UNORM conversions both use.
#pragma once

#include <cstdint>

#include "tessera/detail/contract.hpp"
#include "tessera/types.hpp"

namespace tessera::detail {

// [0, 1] with NaN as 0.
float clamp_unit(float x);
// A UNORM byte to [0, 1]: b * kInv255 (contract.hpp), as blending reads it.
float unorm8_to_float(uint8_t b);
// [0, 1] to a UNORM byte: clamp (NaN to 0), x * 255 + 0.5, truncate: round
// half up, within half a step of the exact value.
uint8_t float_to_unorm8(float x);

// out = blend of src (and src1, for the Src1 factors) over dst under `b`;
// `unorm` clamps src, src1 and the constant to [0, 1] first, as UNORM
// targets do. dst is what the target holds (UNORM: already in [0, 1]).
// With blending off out is src (clamped on UNORM). The write mask is not
// applied here: a masked channel keeps dst's stored value.
void blend_reference(const BlendState& b, bool unorm, const float src[4], const float src1[4], const float dst[4],
                     const float constant[4], float out[4]);

// A logic op on stored bits (all bits of the word; callers mask).
uint32_t logic_op_reference(LogicOp op, uint32_t s, uint32_t d);

// Whether the state uses the shader's second output.
bool uses_dual_source(const BlendState& b);
// FragmentState::blend_fast (contract.hpp) for a target, 0 when the state
// is not one of the forms it covers; `rgba8_plain`: the target is RGBA8
// with no encoding and no logic op applies.
uint8_t blend_fast_form(const BlendState& b, bool rgba8_plain);

}  // namespace tessera::detail
