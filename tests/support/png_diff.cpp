// png_diff A.png B.png [--max-diff N] [--max-share S] [--diff OUT.png]:
// compares two PNGs of one size, RGB only (a window capture has no alpha),
// for the shell tests of `tessera view`. Passes (exit 0) when no more than
// share S of the pixels (default 0) differ by more than N (default 0) in
// some channel; prints the largest difference and how many pixels exceed
// it either way; exit 1 otherwise, 2 for unreadable files or mismatched
// sizes. --diff writes |A - B| scaled to be seen.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "tessera/image.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: png_diff A.png B.png [--max-diff N] [--max-share S] [--diff OUT.png]\n");
    return 2;
  }
  int max_diff = 0;
  double max_share = 0.0;
  std::string diff_path;
  for (int i = 3; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--max-diff") max_diff = std::atoi(argv[i + 1]);
    else if (a == "--max-share") max_share = std::atof(argv[i + 1]);
    else if (a == "--diff") diff_path = argv[i + 1];
    else {
      std::fprintf(stderr, "png_diff: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  auto a = tessera::load_png(argv[1]);
  auto b = tessera::load_png(argv[2]);
  if (!a || !b) {
    std::fprintf(stderr, "png_diff: %s\n", (!a ? a.error() : b.error()).message.c_str());
    return 2;
  }
  if (a->width != b->width || a->height != b->height) {
    std::fprintf(stderr, "png_diff: %s is %ux%u but %s is %ux%u\n", argv[1], a->width, a->height, argv[2], b->width,
                 b->height);
    return 2;
  }
  tessera::Image diff{.width = a->width, .height = a->height, .channels = 4};
  diff.pixels.assign(a->pixels.size(), 255);
  int largest = 0;
  size_t over = 0;
  const size_t pixels = size_t(a->width) * a->height;
  for (size_t i = 0; i < pixels; ++i) {
    int d = 0;
    for (int c = 0; c < 3; ++c) {
      const int e = std::abs(int(a->pixels[4 * i + c]) - int(b->pixels[4 * i + c]));
      d = std::max(d, e);
      diff.pixels[4 * i + c] = uint8_t(std::min(255, e * 16));
    }
    largest = std::max(largest, d);
    over += d > max_diff ? 1 : 0;
  }
  const double share = pixels ? double(over) / double(pixels) : 0.0;
  std::printf("png_diff: largest difference %d; %zu of %zu pixels (%.4f%%) differ by more than %d\n", largest, over,
              pixels, share * 100.0, max_diff);
  if (!diff_path.empty()) {
    if (tessera::Status s = tessera::save_png(diff, diff_path); !s)
      std::fprintf(stderr, "png_diff: %s\n", s.error().message.c_str());
  }
  return share <= max_share ? 0 : 1;
}
