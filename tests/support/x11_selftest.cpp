// x11_drive's self-test window and its checker: `selftest` opens a window
// showing a known pattern on a chosen depth and visual and logs each event
// it receives on stdout, one line each, until it is closed or times out;
// `check-pattern` compares a capture of it with the pattern, exactly.
// tests/x11_drive_selftest.sh drives the two; main in x11_drive.cpp calls them.
#include <tessera/image.hpp>

// After tessera's headers: Xlib defines `Status`, `None` and `Bool` as macros.
#include "x11_drive.hpp"

#include <X11/Xutil.h>
#include <poll.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <tuple>
#include <vector>

namespace x11_drive {
namespace {

// The self-test window's pattern: red ramps left to right and green top to
// bottom over the full 0..255, so a flip, a shift or a swapped channel
// shows; blue is a 16-pixel checkerboard of two values, so an off-by-one
// crop shows at the squares' edges.
void pattern_rgb(int x, int y, int width, int height, uint8_t rgb[3]) {
  rgb[0] = uint8_t(width > 1 ? x * 255 / (width - 1) : 0);
  rgb[1] = uint8_t(height > 1 ? y * 255 / (height - 1) : 0);
  rgb[2] = ((x / 16 + y / 16) % 2) ? 200 : 40;
}

unsigned long to_pixel(const Visual* visual, unsigned long alpha_mask, const uint8_t rgb[3]) {
  auto place = [](unsigned long mask, uint8_t value) {
    Channel c = channel_of(mask);
    return (static_cast<unsigned long>(value) >> (8 - std::min(c.bits, 8)) << c.shift) & mask;
  };
  return place(visual->red_mask, rgb[0]) | place(visual->green_mask, rgb[1]) | place(visual->blue_mask, rgb[2]) |
         alpha_mask;
}

std::string state_text(unsigned int state) {
  std::string text;
  auto add = [&](unsigned int bit, const char* name) {
    if (state & bit) text += text.empty() ? name : std::string("+") + name;
  };
  add(ShiftMask, "shift");
  add(ControlMask, "ctrl");
  add(Mod1Mask, "mod1");
  add(Button1Mask, "button1");
  add(Button2Mask, "button2");
  add(Button3Mask, "button3");
  return text.empty() ? "none" : text;
}

struct SelftestOptions {
  std::string title = "x11_drive selftest";
  int width = 256, height = 160, depth = 24;
  bool wm_delete_protocol = true;
  bool direct = false;
  double timeout_s = 30;
};

// Parses `selftest [--OPTION VALUE]...`; 0, or the failure's exit status.
int parse_selftest_options(int argc, char** argv, SelftestOptions& o) {
  for (int i = 2; i < argc; i += 2) {
    std::string option = argv[i];
    if (i + 1 >= argc) return fail("selftest: " + option + " takes a value");
    std::string value = argv[i + 1];
    if (option == "--title") {
      o.title = value;
    } else if (option == "--size") {
      auto size = parse_size(value);
      if (!size) return fail("selftest: --size takes WxH, not '" + value + "'");
      std::tie(o.width, o.height) = *size;
    } else if (option == "--depth") {
      // 16 only to see capture refuse it.
      auto parsed = parse_int(value, 16, 32);
      if (!parsed || (*parsed != 16 && *parsed != 24 && *parsed != 32)) {
        return fail("selftest: --depth takes 16, 24 or 32");
      }
      o.depth = int(*parsed);
    } else if (option == "--visual") {
      if (value != "truecolor" && value != "directcolor") {
        return fail("selftest: --visual takes truecolor or directcolor");
      }
      o.direct = value == "directcolor";
    } else if (option == "--wm-delete") {
      if (value != "yes" && value != "no") return fail("selftest: --wm-delete takes yes or no");
      o.wm_delete_protocol = value == "yes";
    } else if (option == "--timeout") {
      auto parsed = parse_seconds(value);
      if (!parsed) return fail("selftest: --timeout takes seconds, not '" + value + "'");
      o.timeout_s = *parsed;
    } else {
      return fail("selftest: unknown option '" + option + "'");
    }
  }
  return 0;
}

// The window and what drawing and closing it need.
struct SelftestWindow {
  Window window = 0;
  XVisualInfo info{};
  Colormap colormap = 0;
  Atom wm_protocols = 0, wm_delete = 0;
  XImage* image = nullptr;
  GC gc = nullptr;
};

// Creates the window on the visual asked for, named, with or without
// WM_DELETE_WINDOW; 0, or the failure's exit status.
int create_window(Display* d, const SelftestOptions& o, SelftestWindow& w) {
  int screen = DefaultScreen(d);
  Window root = RootWindow(d, screen);
  XVisualInfo& info = w.info;
  if (!XMatchVisualInfo(d, screen, o.depth, o.direct ? DirectColor : TrueColor, &info)) {
    return fail("selftest: the server has no depth-" + std::to_string(o.depth) +
                (o.direct ? " DirectColor" : " TrueColor") + " visual");
  }
  // A visual other than the root's needs its own colormap and border pixel,
  // or XCreateWindow fails with BadMatch.
  XSetWindowAttributes set{};
  set.colormap = XCreateColormap(d, root, info.visual, o.direct ? AllocAll : AllocNone);
  w.colormap = set.colormap;
  if (o.direct) {
    // Inverted ramps, and pixels drawn inverted to match: the window shows
    // the pattern only to a reader that looks its fields up in the colormap.
    Channel r = channel_of(info.visual->red_mask), g = channel_of(info.visual->green_mask),
            b = channel_of(info.visual->blue_mask);
    std::vector<XColor> ramp(256);
    for (unsigned long i = 0; i < 256; ++i) {
      ramp[i].pixel = (i << r.shift) | (i << g.shift) | (i << b.shift);
      ramp[i].red = ramp[i].green = ramp[i].blue = static_cast<unsigned short>((255 - i) * 257);
      ramp[i].flags = DoRed | DoGreen | DoBlue;
    }
    XStoreColors(d, set.colormap, ramp.data(), 256);
  }
  set.border_pixel = 0;
  set.background_pixel = 0;
  set.event_mask = ExposureMask | KeyPressMask | KeyReleaseMask | ButtonPressMask | ButtonReleaseMask |
                   ButtonMotionMask | FocusChangeMask | StructureNotifyMask;
  w.window = XCreateWindow(d, root, 40, 30, unsigned(o.width), unsigned(o.height), 0, o.depth, InputOutput,
                           info.visual, CWColormap | CWBorderPixel | CWBackPixel | CWEventMask, &set);
  XStoreName(d, w.window, o.title.c_str());
  Atom utf8 = XInternAtom(d, "UTF8_STRING", False);
  XChangeProperty(d, w.window, XInternAtom(d, "_NET_WM_NAME", False), utf8, 8, PropModeReplace,
                  reinterpret_cast<const unsigned char*>(o.title.data()), int(o.title.size()));
  w.wm_protocols = XInternAtom(d, "WM_PROTOCOLS", False);
  w.wm_delete = XInternAtom(d, "WM_DELETE_WINDOW", False);
  if (o.wm_delete_protocol) XSetWMProtocols(d, w.window, &w.wm_delete, 1);
  return 0;
}

// The pattern in the window's own pixel layout, drawn on every Expose.
XImage* pattern_image(Display* d, const SelftestOptions& o, const XVisualInfo& info) {
  XImage* image = XCreateImage(d, info.visual, unsigned(o.depth), ZPixmap, 0, nullptr, unsigned(o.width),
                               unsigned(o.height), 32, 0);
  image->data = static_cast<char*>(std::malloc(size_t(image->bytes_per_line) * size_t(o.height)));
  unsigned long alpha_mask =
      o.depth == 32 ? 0xffffffffUL & ~(info.visual->red_mask | info.visual->green_mask | info.visual->blue_mask) : 0;
  for (int y = 0; y < o.height; ++y) {
    for (int px = 0; px < o.width; ++px) {
      uint8_t rgb[3];
      pattern_rgb(px, y, o.width, o.height, rgb);
      if (o.direct) {
        for (uint8_t& c : rgb) c = uint8_t(255 - c);
      }
      XPutPixel(image, px, y, to_pixel(info.visual, alpha_mask, rgb));
    }
  }
  return image;
}

// Logs one event as a line. False when the window is to stop: closed (the
// exit status becomes 0) or destroyed.
bool log_event(Display* d, SelftestWindow& w, const SelftestOptions& o, XEvent& event, bool& drawn,
               int& exit_code) {
  switch (event.type) {
    case Expose:
      XPutImage(d, w.window, w.gc, w.image, event.xexpose.x, event.xexpose.y, event.xexpose.x, event.xexpose.y,
                unsigned(event.xexpose.width), unsigned(event.xexpose.height));
      if (event.xexpose.count == 0) {
        XSync(d, False);
        if (!drawn) std::printf("drawn %s %dx%d depth %d\n", hex_id(w.window).c_str(), o.width, o.height, o.depth);
        drawn = true;
      }
      break;
    case KeyPress:
    case KeyRelease: {
      // XLookupString applies Shift, so Shift+equal logs as 'plus'.
      KeySym sym = NoSymbol;
      char text[16];
      XLookupString(&event.xkey, text, sizeof text, &sym, nullptr);
      const char* name = XKeysymToString(sym);
      std::printf("key %s %s keycode=%u state=%s synthetic=%d\n", event.type == KeyPress ? "press" : "release",
                  name ? name : "NoSymbol", event.xkey.keycode, state_text(event.xkey.state).c_str(),
                  event.xkey.send_event ? 1 : 0);
      break;
    }
    case ButtonPress:
    case ButtonRelease:
      std::printf("button %s %u at %d,%d state=%s synthetic=%d\n",
                  event.type == ButtonPress ? "press" : "release", event.xbutton.button, event.xbutton.x,
                  event.xbutton.y, state_text(event.xbutton.state).c_str(), event.xbutton.send_event ? 1 : 0);
      break;
    case MotionNotify:
      std::printf("motion %d,%d state=%s\n", event.xmotion.x, event.xmotion.y,
                  state_text(event.xmotion.state).c_str());
      break;
    case FocusIn:
    case FocusOut:
      // Only focus given to the window itself; the pointer crossing in
      // under PointerRoot focus reports NotifyPointer details too.
      if (event.xfocus.detail != NotifyPointer) std::printf("focus %s\n", event.type == FocusIn ? "in" : "out");
      break;
    case ClientMessage:
      if (event.xclient.message_type == w.wm_protocols && Atom(event.xclient.data.l[0]) == w.wm_delete) {
        std::printf("close\n");
        exit_code = 0;
        return false;
      }
      break;
    case DestroyNotify:
      std::printf("destroyed\n");
      w.window = 0;
      return false;
    default:
      break;
  }
  return true;
}

// Logs events until the window stops or the timeout passes; the exit status.
int run_events(Display* d, SelftestWindow& w, const SelftestOptions& o) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.timeout_s);
  bool drawn = false;
  int exit_code = 1;
  for (bool running = true; running;) {
    if (!XPending(d)) {
      auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) {
        fail("selftest: not closed within the timeout");
        break;
      }
      pollfd fd{.fd = ConnectionNumber(d), .events = POLLIN, .revents = 0};
      poll(&fd, 1, int(std::min<long long>(left.count(), 100)));
      continue;
    }
    XEvent event;
    XNextEvent(d, &event);
    running = log_event(d, w, o, event, drawn, exit_code);
  }
  return exit_code;
}

}  // namespace

int run_selftest(int argc, char** argv) {
  SelftestOptions o;
  if (int status = parse_selftest_options(argc, argv, o)) return status;
  Connection x(open_display());
  if (!x.display) return fail("cannot open display " + display_name());
  Display* d = x.display;
  SelftestWindow w;
  if (int status = create_window(d, o, w)) return status;
  w.image = pattern_image(d, o, w.info);
  w.gc = XCreateGC(d, w.window, 0, nullptr);
  XMapWindow(d, w.window);
  XFlush(d);
  const int exit_code = run_events(d, w, o);
  XDestroyImage(w.image);
  XFreeGC(d, w.gc);
  if (w.window) XDestroyWindow(d, w.window);
  XFreeColormap(d, w.colormap);
  return exit_code;
}

// Compares a capture of the self-test window with the pattern, exactly:
// 8-bit channels read back from an 8-bit visual lose nothing.
int run_check_pattern(int argc, char** argv) {
  if (argc != 4) return fail("check-pattern takes IMAGE.png WxH");
  auto size = parse_size(argv[3]);
  if (!size) return fail(std::string("check-pattern: WxH, not '") + argv[3] + "'");
  auto loaded = tessera::load_png(argv[2]);
  if (!loaded) return fail(loaded.error().message);
  const tessera::Image& image = loaded.value();
  auto [width, height] = *size;
  if (int(image.width) != width || int(image.height) != height || image.channels != 4) {
    return fail("check-pattern: " + std::string(argv[2]) + " is " + std::to_string(image.width) + "x" +
                std::to_string(image.height) + "x" + std::to_string(image.channels) + ", not " + argv[3] + "x4");
  }
  long wrong = 0;
  std::string first;
  for (int y = 0; y < height; ++y) {
    for (int px = 0; px < width; ++px) {
      uint8_t want[3];
      pattern_rgb(px, y, width, height, want);
      const uint8_t* got = image.row(uint32_t(y)) + size_t(px) * image.channels;
      bool same = got[0] == want[0] && got[1] == want[1] && got[2] == want[2] && got[3] == 255;
      if (!same && wrong++ == 0) {
        char text[128];
        std::snprintf(text, sizeof text, "(%d,%d) is %u,%u,%u,%u, not %u,%u,%u,255", px, y, got[0], got[1], got[2],
                      got[3], want[0], want[1], want[2]);
        first = text;
      }
    }
  }
  if (wrong) return fail("check-pattern: " + std::to_string(wrong) + " pixels differ; first " + first);
  std::printf("pattern matches (%dx%d)\n", width, height);
  return 0;
}

}  // namespace x11_drive
