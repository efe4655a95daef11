// The viewer's overlay (viewer_overlay.hpp): its lines formatted, then
// drawn with text.hpp's font over a panel that darkens what is behind it.
#include "viewer_overlay.hpp"

#include <algorithm>
#include <cstdio>

#include "tessera/text.hpp"

namespace tessera::viewer {

namespace {

std::string format(const char* fmt, auto... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

// 1234567 as "1,234,567".
std::string grouped(uint64_t n) {
  const std::string digits = std::to_string(n);
  std::string s;
  for (size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) s += ',';
    s += digits[i];
  }
  return s;
}

}  // namespace

std::vector<std::string> overlay_lines(const OverlayInfo& info) {
  const ViewerSettings& s = info.settings;
  const FrameStats& st = info.stats;
  // Rates over the frame's own time: what the pipeline sustains.
  const double seconds = info.frame_ms > 0.0 ? info.frame_ms / 1000.0 : 0.0;
  const double mpixels = seconds > 0.0 ? double(st.pixels_written) / seconds * 1e-6 : 0.0;
  const double mtexels = seconds > 0.0 ? double(st.texels_fetched) / seconds * 1e-6 : 0.0;
  std::vector<std::string> lines;
  lines.push_back(format("%s  %ux%u  %u thread%s  %s", info.scene.c_str(), s.width, s.height, info.threads,
                         info.threads == 1 ? "" : "s", to_string(info.simd)));
  lines.push_back(format("%.1f fps  %.1f ms a frame: front end %.1f ms, back end %.1f ms", info.fps, info.frame_ms,
                         st.front_end_ms, st.back_end_ms));
  lines.push_back(format("%.1f Mpixels/s  %.1f Mtexels/s  %s triangles", mpixels, mtexels,
                         grouped(info.triangles).c_str()));
  std::string settings = format("filter %s  shading %s  MSAA %ux  wireframe %s  %s", kFilterNames[s.filter],
                                scene::to_string(kShadingCycle[s.shading]), s.samples, s.wireframe ? "on" : "off",
                                s.affine ? "affine" : "perspective-correct");
  if (info.animated) settings += format("  t %.2f s%s", double(info.time), s.paused ? " (paused)" : "");
  lines.push_back(settings);
  lines.push_back("F filter  S shading  M MSAA  W wireframe  A affine  H hide  P screenshot  R reset  Q quit");
  lines.push_back("drag orbit  right-drag pan  wheel zoom  arrows orbit  shift+arrows pan  +/- zoom  space pause");
  if (!info.message.empty()) lines.push_back(info.message);
  return lines;
}

void draw_overlay(Image& image, const OverlayInfo& info) {
  const uint32_t scale = image.width >= 1024 ? 2 : 1;
  const std::vector<std::string> lines = overlay_lines(info);
  std::string text;
  for (const std::string& l : lines) text += (text.empty() ? "" : "\n") + l;
  const TextExtent extent = measure_text(text, scale);
  const int32_t margin = int32_t(4 * scale);
  fill_rect(image, 0, 0, extent.width + uint32_t(2 * margin), extent.height + uint32_t(2 * margin), {0, 0, 0, 150});
  draw_text(image, margin, margin, text, {.color = {255, 255, 255, 255}, .scale = scale, .shadow = false});
}

}  // namespace tessera::viewer
