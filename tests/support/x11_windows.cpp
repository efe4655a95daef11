// x11_drive's connection to the server and its windows: one-line failures,
// argument parsing, X errors recorded rather than fatal, finding a viewable
// window by title (waiting for it), preparing it for XTEST input, and the
// wait, close and resize commands. The other x11_*.cpp commands use these
// through x11_drive.hpp.
#include "x11_drive.hpp"

#include <X11/Xatom.h>
#include <X11/extensions/XTest.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace x11_drive {

int fail(const std::string& message) {
  std::fprintf(stderr, "x11_drive: %s\n", message.c_str());
  return 1;
}

void sleep_ms(int ms) {
  if (ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(ms));
}

std::optional<long> parse_int(std::string_view text, long lo, long hi) {
  long value = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || value < lo || value > hi) return std::nullopt;
  return value;
}

std::optional<double> parse_seconds(const std::string& text) {
  char* end = nullptr;
  double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(value) || value < 0 || value > 86400) return std::nullopt;
  return value;
}

std::optional<std::pair<int, int>> parse_size(const std::string& text) {
  size_t x = text.find('x');
  if (x == std::string::npos) return std::nullopt;
  auto w = parse_int(std::string_view(text).substr(0, x), 1, 8192);
  auto h = parse_int(std::string_view(text).substr(x + 1), 1, 8192);
  if (!w || !h) return std::nullopt;
  return std::pair<int, int>(int(*w), int(*h));
}

std::string hex_id(Window id) {
  char text[32];
  std::snprintf(text, sizeof text, "0x%lx", static_cast<unsigned long>(id));
  return text;
}

// Xlib's default error handler exits the process; a window can vanish between
// listing it and asking about it, and a bad request should become one clear
// line. Xlib calls the handler with no user pointer, hence the global.
int g_x_error = 0;

namespace {

int record_x_error(Display*, XErrorEvent* event) {
  g_x_error = event->error_code;
  return 0;
}
// A text property as raw bytes: _NET_WM_NAME is UTF-8, WM_NAME usually
// Latin-1; a substring match needs no decoding of either.
std::string text_property(Display* display, Window window, Atom property) {
  Atom type = 0;
  int format = 0;
  unsigned long count = 0, after = 0;
  unsigned char* data = nullptr;
  std::string text;
  if (XGetWindowProperty(display, window, property, 0, 4096, False, AnyPropertyType, &type, &format, &count,
                         &after, &data) == Success &&
      data && format == 8) {
    text.assign(reinterpret_cast<const char*>(data), count);
  }
  if (data) XFree(data);
  return text;
}

// Depth first from `window`, children bottom to top as XQueryTree lists them.
// Under Xvfb there is no window manager, so the application's window is a
// direct child of root; under one it sits inside a frame, hence the descent.
// An unviewable window's descendants are unviewable too, so they are skipped.
std::optional<Target> search_tree(Display* display, Window window, std::string_view title, Atom net_wm_name) {
  XWindowAttributes attributes{};
  g_x_error = 0;
  if (!XGetWindowAttributes(display, window, &attributes) || g_x_error) return std::nullopt;
  bool is_root = attributes.root == window;
  if (!is_root && attributes.map_state != IsViewable) return std::nullopt;
  if (!is_root && attributes.width > 0 && attributes.height > 0) {
    std::string name = text_property(display, window, net_wm_name);
    if (name.find(title) == std::string::npos) name = text_property(display, window, XA_WM_NAME);
    if (name.find(title) != std::string::npos) {
      return Target{.id = window,
                    .width = attributes.width,
                    .height = attributes.height,
                    .screen = XScreenNumberOfScreen(attributes.screen),
                    .root = attributes.root};
    }
  }
  Window root_return = 0, parent = 0;
  Window* children = nullptr;
  unsigned int count = 0;
  g_x_error = 0;
  if (!XQueryTree(display, window, &root_return, &parent, &children, &count) || g_x_error) return std::nullopt;
  std::vector<Window> list(children, children + count);
  if (children) XFree(children);
  for (Window child : list) {
    if (auto found = search_tree(display, child, title, net_wm_name)) return found;
  }
  return std::nullopt;
}

}  // namespace

Display* open_display() {
  XSetErrorHandler(record_x_error);
  return XOpenDisplay(nullptr);
}

std::string display_name() {
  const char* name = std::getenv("DISPLAY");
  return name && *name ? name : "(DISPLAY unset)";
}
std::optional<Target> find_window(Display* display, std::string_view title) {
  Atom net_wm_name = XInternAtom(display, "_NET_WM_NAME", False);
  for (int s = 0; s < ScreenCount(display); ++s) {
    if (auto found = search_tree(display, RootWindow(display, s), title, net_wm_name)) return found;
  }
  return std::nullopt;
}

std::optional<Target> wait_for_window(Display* display, std::string_view title, double timeout_s) {
  auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    if (auto found = find_window(display, title)) return found;
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    sleep_ms(50);
  }
}

std::string not_found(const std::string& title) {
  return "no viewable window titled '" + title + "' on " + display_name();
}

bool has_xtest(Display* display) {
  int event_base = 0, error_base = 0, major = 0, minor = 0;
  return XTestQueryExtension(display, &event_base, &error_base, &major, &minor);
}

// Window-relative coordinates to the root's, where XTEST's motion lives.
std::pair<int, int> to_root(Display* display, const Target& target, int x, int y) {
  int rx = 0, ry = 0;
  Window child = 0;
  XTranslateCoordinates(display, target.id, target.root, x, y, &rx, &ry, &child);
  return {rx, ry};
}

void move_pointer(Display* display, const Target& target, int x, int y) {
  auto [rx, ry] = to_root(display, target, x, y);
  XTestFakeMotionEvent(display, target.screen, rx, ry, CurrentTime);
  XSync(display, False);
}

// XTEST input goes where real input would: the pointer's window for buttons,
// the focus window for keys. Without a window manager nobody sets focus, and
// the server's initial focus is PointerRoot (keys go to the window under the
// pointer), so the pointer is moved in as well as the focus set. Raising the
// window makes sure it, and not a window over it, is under the pointer.
bool prepare_input(Display* display, const Target& target) {
  g_x_error = 0;
  XRaiseWindow(display, target.id);
  move_pointer(display, target, target.width / 2, target.height / 2);
  XSetInputFocus(display, target.id, RevertToPointerRoot, CurrentTime);
  XSync(display, False);
  return g_x_error == 0;
}
// Parses `[--delay MS] [--hold MS] TITLE ARGS...`.
std::optional<Session> parse_session(int argc, char** argv, int first, std::string& error) {
  Session session;
  int i = first;
  for (; i < argc; i += 2) {
    std::string_view option = argv[i];
    if (option != "--delay" && option != "--hold") break;
    if (i + 1 >= argc) {
      error = std::string(option) + " takes a number of milliseconds";
      return std::nullopt;
    }
    auto ms = parse_int(argv[i + 1], 0, 60000);
    if (!ms) {
      error = std::string(option) + " takes milliseconds from 0 to 60000, not '" + argv[i + 1] + "'";
      return std::nullopt;
    }
    (option == "--delay" ? session.delay_ms : session.hold_ms) = int(*ms);
  }
  if (i >= argc) {
    error = "missing TITLE";
    return std::nullopt;
  }
  session.title = argv[i];
  session.args.assign(argv + i + 1, argv + argc);
  return session;
}

// ---- wait --------------------------------------------------------------

int run_wait(int argc, char** argv) {
  if (argc < 3 || argc > 4) return fail("wait takes TITLE [TIMEOUT_S]");
  double timeout_s = 10;
  if (argc == 4) {
    auto parsed = parse_seconds(argv[3]);
    if (!parsed) return fail(std::string("TIMEOUT_S takes seconds, not '") + argv[3] + "'");
    timeout_s = *parsed;
  }
  Connection x(open_display());
  if (!x.display) return fail("cannot open display " + display_name());
  auto target = wait_for_window(x.display, argv[2], timeout_s);
  if (!target) {
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%g", timeout_s);
    return fail(not_found(argv[2]) + " after " + seconds + " s");
  }
  std::printf("%s %dx%d\n", hex_id(target->id).c_str(), target->width, target->height);
  return 0;
}

// ---- close -------------------------------------------------------------

int run_close(int argc, char** argv) {
  if (argc != 3) return fail("close takes TITLE");
  Connection x(open_display());
  if (!x.display) return fail("cannot open display " + display_name());
  auto target = find_window(x.display, argv[2]);
  if (!target) return fail(not_found(argv[2]));
  Atom wm_protocols = XInternAtom(x.display, "WM_PROTOCOLS", False);
  Atom wm_delete = XInternAtom(x.display, "WM_DELETE_WINDOW", False);
  Atom* protocols = nullptr;
  int count = 0;
  bool polite = false;
  if (XGetWMProtocols(x.display, target->id, &protocols, &count)) {
    polite = std::find(protocols, protocols + count, wm_delete) != protocols + count;
    XFree(protocols);
  }
  g_x_error = 0;
  if (polite) {
    // What a window manager sends for the title bar's close button (ICCCM
    // 4.2.8.1); clients accept it although it is a synthetic event.
    XEvent event{};
    event.xclient.type = ClientMessage;
    event.xclient.window = target->id;
    event.xclient.message_type = wm_protocols;
    event.xclient.format = 32;
    event.xclient.data.l[0] = long(wm_delete);
    event.xclient.data.l[1] = CurrentTime;
    XSendEvent(x.display, target->id, False, NoEventMask, &event);
  } else {
    XDestroyWindow(x.display, target->id);
  }
  XSync(x.display, False);
  if (g_x_error) return fail("cannot close window " + hex_id(target->id));
  std::printf("%s %s\n", hex_id(target->id).c_str(), polite ? "sent WM_DELETE_WINDOW" : "destroyed");
  return 0;
}

// ---- resize ------------------------------------------------------------

// As a user dragging the window's corner would: without a window manager
// the request takes effect at once, and the client sees a ConfigureNotify.
int run_resize(int argc, char** argv) {
  if (argc != 4) return fail("resize takes TITLE WxH");
  const auto size = parse_size(argv[3]);
  if (!size) return fail("resize takes WxH, not '" + std::string(argv[3]) + "'");
  Connection x(open_display());
  if (!x.display) return fail("cannot open display " + display_name());
  auto target = find_window(x.display, argv[2]);
  if (!target) return fail(not_found(argv[2]));
  g_x_error = 0;
  XResizeWindow(x.display, target->id, unsigned(size->first), unsigned(size->second));
  XSync(x.display, False);
  if (g_x_error) return fail("cannot resize window " + hex_id(target->id));
  std::printf("%s %dx%d\n", hex_id(target->id).c_str(), size->first, size->second);
  return 0;
}

}  // namespace x11_drive
