// Image comparison for tests: per-pixel differences and PSNR between two
// images, golden-image checks with a stated tolerance (writing the actual and
// a diff image on failure), and a byte-exact check for determinism tests.
// Used by the golden and property tests; see tests/golden for the images.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "tessera/image.hpp"

namespace tessera::test {

// The difference between two images, both taken as RGBA (grey expands to
// RGB, a missing alpha is 255), so a 3-channel render compares against a
// golden that load_png returns as RGBA.
struct ImageDiff {
  // False when sizes differ or an image's pixel buffer does not match its
  // size; `mismatch` then says which, and no pixel was compared.
  bool comparable = false;
  std::string mismatch;

  uint32_t width = 0;
  uint32_t height = 0;
  // 10 * log10(255^2 / MSE) over R, G and B; infinity when they are equal.
  double psnr = 0.0;
  // Largest difference of any channel, alpha included, over all pixels.
  int max_channel_diff = 0;
  // Per pixel (row-major) the largest difference of its four channels.
  std::vector<uint8_t> pixel_max_diff;

  // Pixels whose largest channel difference exceeds `threshold`.
  size_t count_over(int threshold) const;
  // The same as a share of all pixels, 0..1 (1 when not comparable, 0 for
  // two empty images).
  double share_over(int threshold) const;
};

ImageDiff compare_images(const Image& a, const Image& b);

// Pixels whose largest channel difference exceeds max_channel_diff may be at
// most max_share_over (0..1) of all pixels. The default demands equality.
struct Tolerance {
  int max_channel_diff = 0;
  double max_share_over = 0.0;
};

bool within_tolerance(const ImageDiff& diff, Tolerance tol);

// The diff image of `diff`: per pixel the largest channel difference times 8
// as grey, and pixels over `tol.max_channel_diff` in red, so the failing
// pixels stand out from noise that the tolerance allows.
Image make_diff_image(const ImageDiff& diff, Tolerance tol);

// Checks `actual` against TESSERA_GOLDEN_DIR "/" name ".png". With
// TESSERA_UPDATE_GOLDENS=1 in the environment it writes the golden instead
// and succeeds. On failure it writes name.actual.png and name.diff.png to
// TESSERA_TEST_OUTPUT_DIR and names them in the message.
::testing::AssertionResult matches_golden(const Image& actual, const std::string& name,
                                          Tolerance tol);

// The same with the golden file and output folder given, for testing the
// check itself; `name` only names the output files.
::testing::AssertionResult matches_golden_file(const Image& actual,
                                               const std::filesystem::path& golden_path,
                                               const std::filesystem::path& output_dir,
                                               const std::string& name, Tolerance tol);

// Byte-for-byte equality of size, channel count and pixels; a failure names
// the first differing pixel and both its values.
::testing::AssertionResult images_identical(const Image& a, const Image& b);

}  // namespace tessera::test
