// Image comparison for tests: differences, PSNR, golden files and exact
// equality (see image_compare.hpp). Golden files go through save_png and
// load_png, so these checks also exercise the PNG code on every golden test.
#include "support/image_compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <sstream>
#include <system_error>

namespace tessera::test {
namespace {

namespace fs = std::filesystem;

// Amplification of differences in the diff image: 8 makes a difference of
// 1/255 visible as 8/255 grey, and saturates at 32.
constexpr int kDiffGain = 8;

std::string describe_size(const Image& image) {
  return std::to_string(image.width) + " x " + std::to_string(image.height) + " x " +
         std::to_string(image.channels);
}

// Empty when `image` is well formed, else what is wrong with it.
std::string check_layout(const Image& image, const char* which) {
  if (image.channels != 1 && image.channels != 3 && image.channels != 4) {
    return std::string(which) + " image has " + std::to_string(image.channels) +
           " channels (expected 1, 3 or 4)";
  }
  const size_t expected = size_t(image.width) * image.height * image.channels;
  if (image.pixels.size() != expected) {
    return std::string(which) + " image is " + describe_size(image) + " but holds " +
           std::to_string(image.pixels.size()) + " bytes instead of " + std::to_string(expected);
  }
  return {};
}

struct Rgba {
  int c[4];
};

Rgba rgba_at(const Image& image, size_t pixel) {
  const uint8_t* p = image.pixels.data() + pixel * image.channels;
  switch (image.channels) {
    case 1:
      return {{p[0], p[0], p[0], 255}};
    case 3:
      return {{p[0], p[1], p[2], 255}};
    default:
      return {{p[0], p[1], p[2], p[3]}};
  }
}

// The number of pixels a tolerance lets through, rounding share * total
// down; the epsilon keeps 0.01 * 100 from becoming 0.999... and allowing 0.
size_t allowed_over(Tolerance tol, size_t total) {
  return size_t(std::floor(tol.max_share_over * double(total) + 1e-9));
}

std::string format_psnr(double psnr) {
  if (std::isinf(psnr)) return "inf";
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(2);
  s << psnr;
  return s.str();
}

std::string format_percent(double share) {
  std::ostringstream s;
  s.precision(4);
  s << share * 100.0 << "%";
  return s.str();
}

// Saves `image` at `path`, creating folders; returns a line for the failure
// message either way, so a failure to write never hides the original one.
std::string write_output(const Image& image, const fs::path& path, const char* label) {
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  if (ec) {
    return std::string("\n  ") + label + ": cannot create folder '" +
           path.parent_path().string() + "': " + ec.message();
  }
  Status saved = save_png(image, path.string());
  if (!saved) return std::string("\n  ") + label + ": not written: " + saved.error().message;
  return std::string("\n  ") + label + ": " + path.string();
}

bool update_requested() {
  const char* value = std::getenv("TESSERA_UPDATE_GOLDENS");
  return value != nullptr && std::string(value) == "1";
}

}  // namespace

size_t ImageDiff::count_over(int threshold) const {
  if (!comparable) return size_t(width) * height;
  return size_t(std::count_if(pixel_max_diff.begin(), pixel_max_diff.end(),
                              [threshold](uint8_t d) { return int(d) > threshold; }));
}

double ImageDiff::share_over(int threshold) const {
  if (!comparable) return 1.0;
  if (pixel_max_diff.empty()) return 0.0;
  return double(count_over(threshold)) / double(pixel_max_diff.size());
}

ImageDiff compare_images(const Image& a, const Image& b) {
  ImageDiff diff;
  diff.width = a.width;
  diff.height = a.height;
  diff.max_channel_diff = 255;
  if (std::string bad = check_layout(a, "first"); !bad.empty()) {
    diff.mismatch = bad;
    return diff;
  }
  if (std::string bad = check_layout(b, "second"); !bad.empty()) {
    diff.mismatch = bad;
    return diff;
  }
  if (a.width != b.width || a.height != b.height) {
    diff.mismatch = "sizes differ: " + std::to_string(a.width) + " x " + std::to_string(a.height) +
                    " vs " + std::to_string(b.width) + " x " + std::to_string(b.height);
    return diff;
  }

  diff.comparable = true;
  diff.max_channel_diff = 0;
  const size_t count = size_t(a.width) * a.height;
  diff.pixel_max_diff.resize(count);
  // Sum of squared 8-bit differences: at most 3 * 255^2 per pixel, so a
  // double holds it exactly up to 2^53 / 195075 (over 4e10) pixels.
  double sum_sq = 0.0;
  for (size_t i = 0; i < count; ++i) {
    const Rgba pa = rgba_at(a, i);
    const Rgba pb = rgba_at(b, i);
    int largest = 0;
    for (int c = 0; c < 4; ++c) {
      const int d = std::abs(pa.c[c] - pb.c[c]);
      largest = std::max(largest, d);
      if (c < 3) sum_sq += double(d) * d;
    }
    diff.pixel_max_diff[i] = uint8_t(largest);
    diff.max_channel_diff = std::max(diff.max_channel_diff, largest);
  }
  if (sum_sq == 0.0) {
    diff.psnr = std::numeric_limits<double>::infinity();
  } else {
    const double mse = sum_sq / (3.0 * double(count));
    diff.psnr = 10.0 * std::log10(255.0 * 255.0 / mse);
  }
  return diff;
}

bool within_tolerance(const ImageDiff& diff, Tolerance tol) {
  if (!diff.comparable) return false;
  return diff.count_over(tol.max_channel_diff) <= allowed_over(tol, diff.pixel_max_diff.size());
}

Image make_diff_image(const ImageDiff& diff, Tolerance tol) {
  Image image;
  image.channels = 3;
  if (!diff.comparable) return image;
  image.width = diff.width;
  image.height = diff.height;
  image.pixels.resize(diff.pixel_max_diff.size() * 3);
  for (size_t i = 0; i < diff.pixel_max_diff.size(); ++i) {
    const int d = diff.pixel_max_diff[i];
    const uint8_t grey = uint8_t(std::min(255, d * kDiffGain));
    uint8_t* p = image.pixels.data() + i * 3;
    if (d > tol.max_channel_diff) {
      // Never darker than 96 so that a pixel just over a loose tolerance is
      // still plainly red.
      p[0] = std::max<uint8_t>(grey, 96);
      p[1] = 0;
      p[2] = 0;
    } else {
      p[0] = p[1] = p[2] = grey;
    }
  }
  return image;
}

::testing::AssertionResult matches_golden_file(const Image& actual, const fs::path& golden_path,
                                               const fs::path& output_dir, const std::string& name,
                                               Tolerance tol) {
  const fs::path actual_path = output_dir / (name + ".actual.png");
  const fs::path diff_path = output_dir / (name + ".diff.png");
  std::error_code ec;
  const bool golden_exists = fs::exists(golden_path, ec);

  if (update_requested()) {
    // A golden still within tolerance is kept, so regenerating on another
    // machine does not churn files whose differences the test accepts.
    if (golden_exists) {
      Result<Image> old = load_png(golden_path.string());
      if (old && within_tolerance(compare_images(actual, *old), tol)) {
        std::cout << "[ golden   ] kept " << golden_path.string() << " (within tolerance)\n";
        return ::testing::AssertionSuccess();
      }
    }
    fs::create_directories(golden_path.parent_path(), ec);
    Status saved = save_png(actual, golden_path.string());
    if (!saved) {
      return ::testing::AssertionFailure()
             << "golden '" << name << "': cannot write " << golden_path.string() << ": "
             << saved.error().message;
    }
    std::cout << "[ golden   ] wrote " << golden_path.string() << "\n";
    return ::testing::AssertionSuccess();
  }

  if (!golden_exists) {
    return ::testing::AssertionFailure()
           << "golden '" << name << "' is missing: " << golden_path.string()
           << "\n  create it by running this test with TESSERA_UPDATE_GOLDENS=1 in the"
              " environment, then review the image before committing it"
           << write_output(actual, actual_path, "actual");
  }
  Result<Image> golden = load_png(golden_path.string());
  if (!golden) {
    return ::testing::AssertionFailure()
           << "golden '" << name << "' cannot be read: " << golden.error().message
           << write_output(actual, actual_path, "actual");
  }

  const ImageDiff diff = compare_images(actual, *golden);
  if (!diff.comparable) {
    return ::testing::AssertionFailure()
           << "golden '" << name << "': actual (" << describe_size(actual) << ") vs golden ("
           << describe_size(*golden) << "): " << diff.mismatch << "\n  golden: "
           << golden_path.string() << write_output(actual, actual_path, "actual");
  }
  if (within_tolerance(diff, tol)) return ::testing::AssertionSuccess();

  const size_t total = diff.pixel_max_diff.size();
  return ::testing::AssertionFailure()
         << "golden '" << name << "' differs: PSNR " << format_psnr(diff.psnr)
         << " dB, max channel diff " << diff.max_channel_diff << ", "
         << diff.count_over(tol.max_channel_diff) << " of " << total << " pixels ("
         << format_percent(diff.share_over(tol.max_channel_diff)) << ") differ by more than "
         << tol.max_channel_diff << ", allowed " << allowed_over(tol, total) << " ("
         << format_percent(tol.max_share_over) << ")"
         << "\n  golden: " << golden_path.string()
         << write_output(actual, actual_path, "actual")
         << write_output(make_diff_image(diff, tol), diff_path, "diff");
}

::testing::AssertionResult matches_golden(const Image& actual, const std::string& name,
                                          Tolerance tol) {
  const fs::path golden_path = fs::path(TESSERA_GOLDEN_DIR) / (name + ".png");
  return matches_golden_file(actual, golden_path, fs::path(TESSERA_TEST_OUTPUT_DIR), name, tol);
}

::testing::AssertionResult images_identical(const Image& a, const Image& b) {
  if (std::string bad = check_layout(a, "first"); !bad.empty()) {
    return ::testing::AssertionFailure() << bad;
  }
  if (std::string bad = check_layout(b, "second"); !bad.empty()) {
    return ::testing::AssertionFailure() << bad;
  }
  if (a.width != b.width || a.height != b.height || a.channels != b.channels) {
    return ::testing::AssertionFailure()
           << "images differ in size: " << describe_size(a) << " vs " << describe_size(b);
  }
  const auto [ia, ib] = std::mismatch(a.pixels.begin(), a.pixels.end(), b.pixels.begin());
  if (ia == a.pixels.end()) return ::testing::AssertionSuccess();

  const size_t pixel = size_t(ia - a.pixels.begin()) / a.channels;
  const size_t x = pixel % a.width;
  const size_t y = pixel / a.width;
  auto values = [&](const Image& image) {
    std::string s = "(";
    for (uint32_t c = 0; c < image.channels; ++c) {
      if (c) s += ", ";
      s += std::to_string(image.pixels[pixel * image.channels + c]);
    }
    return s + ")";
  };
  size_t differing = 0;
  for (size_t p = 0; p < size_t(a.width) * a.height; ++p) {
    if (!std::equal(a.pixels.begin() + p * a.channels, a.pixels.begin() + (p + 1) * a.channels,
                    b.pixels.begin() + p * b.channels)) {
      ++differing;
    }
  }
  return ::testing::AssertionFailure()
         << "images differ first at pixel (" << x << ", " << y << "): " << values(a) << " vs "
         << values(b) << "; " << differing << " of " << size_t(a.width) * a.height
         << " pixels differ";
}

}  // namespace tessera::test
