// Property checks for a texture sampler: rules that follow from the texel
// filtering chapter alone (a texel centre returns the texel, address modes
// at the edges, LOD against footprint size, odd mip sizes, cube seams,
// percentage-closer filtering). Each takes the sampler under test as a
// SampleFunc; tests/reference_sampler_test.cpp runs them on the reference
// sampler, and the SIMD sampler's tests run them on it.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <functional>

#include "support/reference_sampler.hpp"

namespace tessera::test {

// The sampler under test: one query's RGBA.
using SampleFunc = std::function<std::array<double, 4>(const RefTexture&, const SamplerDesc&, const RefQuery&)>;

// Each property passes when every value it checks is within `tolerance` of
// what it expects, scaled for large values: |got - want| <= tolerance *
// max(1, |want|). Suitable tolerances: 1e-9 for the reference, a few float
// ulps for a float sampler on float textures, about 1e-5 elsewhere. Seeded
// properties print their seed on failure; every failure message names the
// format, size, sampler and query, and up to eight failures are listed.

// A texel centre sampled with nearest or linear magnification (lambda 0 and
// below: kLod 0 and -1, kGrad with small and zero derivatives) returns the
// texel, for every colour and depth format, sizes 1x1, 3x5, 17x9, 64x64 and
// a 5x3 array of 3 layers. Every level holds random texels, so a sample
// that wrongly minifies reads another level and fails.
::testing::AssertionResult texel_centres_return_texels(const SampleFunc& sample, double tolerance,
                                                       uint64_t seed);

// Every address mode, on u (a 5x1 and a 4x1 texture) and on v (1x5 and
// 1x4), with nearest and linear filtering at u = 0, 1, -1, 2, -0.3, 1.7,
// -2.15, 2.63 and at the centres of texels up to two widths beyond both
// edges: the value the mode's texel (or the border) gives, and a different
// mode on the other axis that must not matter.
::testing::AssertionResult address_modes_exact_at_edges(const SampleFunc& sample, double tolerance);

// On a 64x64 texture whose level d is the constant d, the sampled value
// never decreases as the derivatives grow by 1.1^k (random directions,
// isotropic and 3:1 footprints, max_anisotropy 1 and 4, every mip mode and
// filter) or as the shader's bias grows; it starts at level 0, and ends at
// the last level (at 0 throughout for MipmapMode::kNone).
::testing::AssertionResult lod_monotone_in_scale(const SampleFunc& sample, double tolerance, uint64_t seed);

// A 7x5 texture with its full chain (7x5, 3x2, 1x1): kLod d (and kGrad
// with a footprint of 2^d texels) at each texel centre of level d returns
// that level's texel, for nearest and linear filtering and mip modes; an
// LOD beyond the chain gives the last level.
::testing::AssertionResult odd_mip_levels_exact(const SampleFunc& sample, double tolerance);

// Cubes (faces 4, 3 and 1 texels wide, every level) with one constant colour
// per face: a face centre gives its colour, a LINEAR sample at an edge's
// midpoint direction the mean of the two faces, and at a corner direction
// ((+-1, +-1, +-1) normalized) the mean of the three.
::testing::AssertionResult cube_edges_and_corners_blend(const SampleFunc& sample, double tolerance);

// Compare sampling on every depth format and operation: LINEAR at the
// corner shared by four texels gives the fraction of them passing
// `reference OP depth` (2 x 2 PCF), NEAREST at a texel centre 0 or 1; a
// reference outside [0, 1] is clamped for UNORM depth formats only.
::testing::AssertionResult compare_gives_fraction_passing(const SampleFunc& sample, double tolerance,
                                                          uint64_t seed);

}  // namespace tessera::test
