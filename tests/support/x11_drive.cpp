// x11_drive: drives a real X window for the window tests (`tessera view`
// under xvfb-run): finds a window by title, sends it keys, drags and wheel
// clicks through XTEST as if a person typed them, captures it to a PNG and
// asks it to close. `x11_drive selftest` opens a window with a known pattern
// that logs what it receives, and `check-pattern` compares a capture of it;
// tests/x11_drive_selftest.sh drives the two. Run `x11_drive` for the usage.
#include <tessera/image.hpp>

// After tessera's headers: Xlib defines `Status`, `None` and `Bool` as macros.
#include <X11/Xatom.h>
#include <X11/Xlib.h>
#include <X11/Xutil.h>
#include <X11/extensions/XTest.h>
#include <X11/keysym.h>
#include <poll.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <tuple>
#include <vector>

namespace {

constexpr const char* kUsage =
    "usage: x11_drive wait TITLE [TIMEOUT_S]\n"
    "       x11_drive key [--delay MS] [--hold MS] TITLE KEY...   (KEY: keysym name, shift+/ctrl+ prefixes)\n"
    "       x11_drive drag [--delay MS] TITLE BUTTON X0 Y0 X1 Y1 [STEPS]\n"
    "       x11_drive scroll [--delay MS] TITLE UP|DOWN N\n"
    "       x11_drive capture TITLE OUT.png\n"
    "       x11_drive close TITLE\n"
    "       x11_drive resize TITLE WxH\n"
    "       x11_drive selftest [--title T] [--size WxH] [--depth 16|24|32] [--visual truecolor|directcolor]\n"
    "                          [--wm-delete yes|no] [--timeout S]\n"
    "       x11_drive check-pattern IMAGE.png WxH\n"
    "TITLE matches any viewable window whose WM_NAME or _NET_WM_NAME contains it; DISPLAY names the server.\n"
    "--delay: between keys (default 50 ms), drag steps (15) or wheel clicks (30); --hold: each key down (20).";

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
int record_x_error(Display*, XErrorEvent* event) {
  g_x_error = event->error_code;
  return 0;
}

struct Connection {
  Display* display = nullptr;
  explicit Connection(Display* d) : display(d) {}
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;
  ~Connection() {
    if (display) XCloseDisplay(display);
  }
};

Display* open_display() {
  XSetErrorHandler(record_x_error);
  return XOpenDisplay(nullptr);
}

std::string display_name() {
  const char* name = std::getenv("DISPLAY");
  return name && *name ? name : "(DISPLAY unset)";
}

struct Target {
  Window id = 0;
  int width = 0;
  int height = 0;
  int screen = 0;
  Window root = 0;
};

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

struct Session {
  std::string title;
  int delay_ms = -1;  // -1: the command's own default
  int hold_ms = 20;
  std::vector<std::string> args;  // after TITLE
};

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

// ---- key ---------------------------------------------------------------

struct KeyStroke {
  KeyCode code = 0;
  bool shift = false;
  bool ctrl = false;
};

// Finds the keycode that types `sym`: in column 0 of the core keymap it needs
// no modifier, in column 1 it needs Shift ('plus' is Shift+equal on a US
// layout, which Xvfb's default keymap is). Unshifted matches win.
std::optional<KeyStroke> keystroke_for(Display* display, KeySym sym) {
  int min_code = 0, max_code = 0;
  XDisplayKeycodes(display, &min_code, &max_code);
  int per_code = 0;
  KeySym* map = XGetKeyboardMapping(display, KeyCode(min_code), max_code - min_code + 1, &per_code);
  if (!map) return std::nullopt;
  std::optional<KeyStroke> found;
  for (int column = 0; column < std::min(per_code, 2) && !found; ++column) {
    for (int code = min_code; code <= max_code; ++code) {
      if (map[(code - min_code) * per_code + column] == sym) {
        found = KeyStroke{.code = KeyCode(code), .shift = column == 1};
        break;
      }
    }
  }
  XFree(map);
  return found;
}

std::optional<KeyStroke> parse_key(Display* display, std::string_view spec, std::string& error) {
  bool shift = false, ctrl = false;
  for (;;) {
    auto prefixed = [&](std::string_view prefix) {
      if (spec.size() <= prefix.size()) return false;
      for (size_t i = 0; i < prefix.size(); ++i) {
        if (std::tolower(static_cast<unsigned char>(spec[i])) != prefix[i]) return false;
      }
      spec.remove_prefix(prefix.size());
      return true;
    };
    if (prefixed("shift+")) {
      shift = true;
    } else if (prefixed("ctrl+")) {
      ctrl = true;
    } else {
      break;
    }
  }
  std::string name(spec);
  KeySym sym = XStringToKeysym(name.c_str());
  // A printable ASCII character's keysym is its code ("+" for 'plus').
  if (sym == NoSymbol && name.size() == 1 && name[0] > 0x20 && name[0] < 0x7f) sym = KeySym(name[0]);
  if (sym == NoSymbol) {
    error = "unknown key '" + name + "' (X keysym names: Right, h, plus, F12, Escape, space, ...)";
    return std::nullopt;
  }
  auto stroke = keystroke_for(display, sym);
  if (!stroke) {
    error = "key '" + name + "' is not on the server's keyboard map, unshifted or shifted";
    return std::nullopt;
  }
  stroke->shift = stroke->shift || shift;
  stroke->ctrl = ctrl;
  return stroke;
}

int run_key(int argc, char** argv) {
  std::string error;
  auto session = parse_session(argc, argv, 2, error);
  if (!session) return fail("key: " + error);
  if (session->args.empty()) return fail("key takes [--delay MS] [--hold MS] TITLE KEY...");
  // SDL2 takes a key's release and its next press in the same millisecond
  // for autorepeat (a repeat press, no release), so the default keeps well
  // clear of it; --delay 0 is allowed for apps that do not care.
  int delay_ms = session->delay_ms < 0 ? 50 : session->delay_ms;
  Connection x(open_display());
  if (!x.display) return fail("cannot open display " + display_name());
  if (!has_xtest(x.display)) return fail("the X server on " + display_name() + " has no XTEST extension");
  std::vector<KeyStroke> strokes;
  for (const std::string& spec : session->args) {
    auto stroke = parse_key(x.display, spec, error);
    if (!stroke) return fail(error);
    strokes.push_back(*stroke);
  }
  auto target = find_window(x.display, session->title);
  if (!target) return fail(not_found(session->title));
  if (!prepare_input(x.display, *target)) return fail("cannot focus window " + hex_id(target->id));
  KeyCode shift_code = XKeysymToKeycode(x.display, XK_Shift_L);
  KeyCode ctrl_code = XKeysymToKeycode(x.display, XK_Control_L);
  auto send = [&](KeyCode code, bool press) {
    XTestFakeKeyEvent(x.display, code, press, CurrentTime);
    XSync(x.display, False);
  };
  for (size_t i = 0; i < strokes.size(); ++i) {
    const KeyStroke& stroke = strokes[i];
    if ((stroke.shift && !shift_code) || (stroke.ctrl && !ctrl_code)) {
      return fail("the server's keyboard map has no Shift_L or Control_L for '" + session->args[i] + "'");
    }
    if (i > 0) sleep_ms(delay_ms);
    if (stroke.ctrl) send(ctrl_code, true);
    if (stroke.shift) send(shift_code, true);
    send(stroke.code, true);
    // Held a little so that an application polling key state once a frame
    // (rather than reading events) sees the key down.
    sleep_ms(session->hold_ms);
    send(stroke.code, false);
    if (stroke.shift) send(shift_code, false);
    if (stroke.ctrl) send(ctrl_code, false);
  }
  return 0;
}

// ---- drag and scroll ---------------------------------------------------

int run_drag(int argc, char** argv) {
  std::string error;
  auto session = parse_session(argc, argv, 2, error);
  if (!session) return fail("drag: " + error);
  const auto& a = session->args;
  if (a.size() != 5 && a.size() != 6) return fail("drag takes [--delay MS] TITLE BUTTON X0 Y0 X1 Y1 [STEPS]");
  auto button = parse_int(a[0], 1, 3);
  if (!button) return fail("BUTTON takes 1 (left), 2 (middle) or 3 (right), not '" + a[0] + "'");
  int coords[4];
  for (int i = 0; i < 4; ++i) {
    auto value = parse_int(a[size_t(i) + 1], -32768, 32767);
    if (!value) return fail("X0 Y0 X1 Y1 take whole numbers, not '" + a[size_t(i) + 1] + "'");
    coords[i] = int(*value);
  }
  long steps = 10;
  if (a.size() == 6) {
    auto parsed = parse_int(a[5], 1, 10000);
    if (!parsed) return fail("STEPS takes a whole number from 1 to 10000, not '" + a[5] + "'");
    steps = *parsed;
  }
  int delay_ms = session->delay_ms < 0 ? 15 : session->delay_ms;
  Connection x(open_display());
  if (!x.display) return fail("cannot open display " + display_name());
  if (!has_xtest(x.display)) return fail("the X server on " + display_name() + " has no XTEST extension");
  auto target = find_window(x.display, session->title);
  if (!target) return fail(not_found(session->title));
  if (!prepare_input(x.display, *target)) return fail("cannot focus window " + hex_id(target->id));
  move_pointer(x.display, *target, coords[0], coords[1]);
  sleep_ms(delay_ms);
  XTestFakeButtonEvent(x.display, unsigned(*button), True, CurrentTime);
  XSync(x.display, False);
  for (long i = 1; i <= steps; ++i) {
    sleep_ms(delay_ms);
    // Rounded to nearest along the segment; the last step lands exactly.
    int px = coords[0] + int(std::lround(double(coords[2] - coords[0]) * double(i) / double(steps)));
    int py = coords[1] + int(std::lround(double(coords[3] - coords[1]) * double(i) / double(steps)));
    move_pointer(x.display, *target, px, py);
  }
  sleep_ms(delay_ms);
  XTestFakeButtonEvent(x.display, unsigned(*button), False, CurrentTime);
  XSync(x.display, False);
  return 0;
}

int run_scroll(int argc, char** argv) {
  std::string error;
  auto session = parse_session(argc, argv, 2, error);
  if (!session) return fail("scroll: " + error);
  const auto& a = session->args;
  if (a.size() != 2) return fail("scroll takes [--delay MS] TITLE UP|DOWN N");
  std::string direction = a[0];
  for (char& c : direction) c = char(std::toupper(static_cast<unsigned char>(c)));
  if (direction != "UP" && direction != "DOWN") return fail("scroll direction is UP or DOWN, not '" + a[0] + "'");
  auto clicks = parse_int(a[1], 1, 1000);
  if (!clicks) return fail("N takes a whole number of wheel clicks from 1 to 1000, not '" + a[1] + "'");
  // The core protocol's wheel: button 4 scrolls up, 5 down.
  unsigned button = direction == "UP" ? 4 : 5;
  int delay_ms = session->delay_ms < 0 ? 30 : session->delay_ms;
  Connection x(open_display());
  if (!x.display) return fail("cannot open display " + display_name());
  if (!has_xtest(x.display)) return fail("the X server on " + display_name() + " has no XTEST extension");
  auto target = find_window(x.display, session->title);
  if (!target) return fail(not_found(session->title));
  if (!prepare_input(x.display, *target)) return fail("cannot focus window " + hex_id(target->id));
  for (long i = 0; i < *clicks; ++i) {
    if (i > 0) sleep_ms(delay_ms);
    XTestFakeButtonEvent(x.display, button, True, CurrentTime);
    XSync(x.display, False);
    XTestFakeButtonEvent(x.display, button, False, CurrentTime);
    XSync(x.display, False);
  }
  return 0;
}

// ---- capture -----------------------------------------------------------

struct Channel {
  int shift = 0;
  int bits = 0;
};

Channel channel_of(unsigned long mask) {
  if (mask == 0) return {};
  return {std::countr_zero(mask), std::popcount(mask)};
}

// What each 8-bit red, green and blue field of a pixel shows. TrueColor's
// fields are the intensities; DirectColor's index the window's colormap, one
// ramp per channel: SDL2 picks a DirectColor visual where the server has one
// (Xvfb has, at depth 24) so that it can set gamma ramps.
using ChannelTables = std::array<std::array<uint8_t, 256>, 3>;
std::optional<ChannelTables> channel_tables(Display* display, const XWindowAttributes& attributes, Channel red,
                                            Channel green, Channel blue, bool direct) {
  ChannelTables tables{};
  if (!direct) {
    for (auto& table : tables) {
      for (int i = 0; i < 256; ++i) table[size_t(i)] = uint8_t(i);
    }
    return tables;
  }
  if (attributes.colormap == 0) return std::nullopt;
  std::vector<XColor> colors(256);
  for (unsigned long i = 0; i < 256; ++i) {
    colors[i].pixel = (i << red.shift) | (i << green.shift) | (i << blue.shift);
  }
  g_x_error = 0;
  XQueryColors(display, attributes.colormap, colors.data(), 256);
  XSync(display, False);
  if (g_x_error) return std::nullopt;
  // 16-bit colormap values to 8 bits, rounded: v * 257 comes back as v.
  auto to8 = [](unsigned short v) { return uint8_t((unsigned(v) * 255 + 32767) / 65535); };
  for (size_t i = 0; i < 256; ++i) {
    tables[0][i] = to8(colors[i].red);
    tables[1][i] = to8(colors[i].green);
    tables[2][i] = to8(colors[i].blue);
  }
  return tables;
}

int run_capture(int argc, char** argv) {
  if (argc != 4) return fail("capture takes TITLE OUT.png");
  std::string title = argv[2], path = argv[3];
  Connection x(open_display());
  if (!x.display) return fail("cannot open display " + display_name());
  auto target = find_window(x.display, title);
  if (!target) return fail(not_found(title));
  XWindowAttributes attributes{};
  g_x_error = 0;
  if (!XGetWindowAttributes(x.display, target->id, &attributes) || g_x_error) {
    return fail("window " + hex_id(target->id) + " went away");
  }
  const Visual* visual = attributes.visual;
  Channel red = channel_of(visual->red_mask), green = channel_of(visual->green_mask),
          blue = channel_of(visual->blue_mask);
  bool direct = visual->c_class == DirectColor;
  if ((visual->c_class != TrueColor && !direct) || (attributes.depth != 24 && attributes.depth != 32) ||
      red.bits != 8 || green.bits != 8 || blue.bits != 8) {
    static constexpr const char* kClasses[] = {"StaticGray", "GrayScale", "StaticColor",
                                               "PseudoColor", "TrueColor", "DirectColor"};
    std::string kind = visual->c_class >= 0 && visual->c_class < 6 ? kClasses[visual->c_class] : "unknown";
    return fail("window " + hex_id(target->id) + " has a depth-" + std::to_string(attributes.depth) + " " + kind +
                " visual; capture reads only 24- and 32-bit TrueColor or DirectColor with 8 bits per channel");
  }
  auto lut = channel_tables(x.display, attributes, red, green, blue, direct);
  if (!lut) return fail("window " + hex_id(target->id) + " has a DirectColor visual but no colormap to read");
  // Without backing store, parts hidden under other windows read back as
  // whatever covers them, and a window not wholly on screen is a BadMatch.
  g_x_error = 0;
  XImage* image = XGetImage(x.display, target->id, 0, 0, unsigned(attributes.width), unsigned(attributes.height),
                            AllPlanes, ZPixmap);
  XSync(x.display, False);
  if (!image || g_x_error) {
    if (image) XDestroyImage(image);
    return fail("cannot read window " + hex_id(target->id) + " (" + std::to_string(attributes.width) + "x" +
                std::to_string(attributes.height) + "): it must lie wholly on screen");
  }
  tessera::Image out{.width = uint32_t(attributes.width), .height = uint32_t(attributes.height), .channels = 4};
  out.pixels.resize(size_t(out.width) * out.height * 4);
  for (uint32_t y = 0; y < out.height; ++y) {
    uint8_t* row = out.row(y);
    for (uint32_t xp = 0; xp < out.width; ++xp) {
      // XGetPixel undoes the image's byte order and bits per pixel.
      unsigned long pixel = XGetPixel(image, int(xp), int(y));
      row[xp * 4 + 0] = (*lut)[0][uint8_t(pixel >> red.shift)];
      row[xp * 4 + 1] = (*lut)[1][uint8_t(pixel >> green.shift)];
      row[xp * 4 + 2] = (*lut)[2][uint8_t(pixel >> blue.shift)];
      row[xp * 4 + 3] = 255;
    }
  }
  XDestroyImage(image);
  auto saved = tessera::save_png(out, path);
  if (!saved) return fail(saved.error().message);
  std::printf("%s %ux%u -> %s\n", hex_id(target->id).c_str(), out.width, out.height, path.c_str());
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

// ---- selftest ----------------------------------------------------------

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

int run_selftest(int argc, char** argv) {
  std::string title = "x11_drive selftest";
  int width = 256, height = 160, depth = 24;
  bool wm_delete_protocol = true;
  bool direct = false;
  double timeout_s = 30;
  for (int i = 2; i < argc; i += 2) {
    std::string option = argv[i];
    if (i + 1 >= argc) return fail("selftest: " + option + " takes a value");
    std::string value = argv[i + 1];
    if (option == "--title") {
      title = value;
    } else if (option == "--size") {
      auto size = parse_size(value);
      if (!size) return fail("selftest: --size takes WxH, not '" + value + "'");
      std::tie(width, height) = *size;
    } else if (option == "--depth") {
      // 16 only to see capture refuse it.
      auto parsed = parse_int(value, 16, 32);
      if (!parsed || (*parsed != 16 && *parsed != 24 && *parsed != 32)) {
        return fail("selftest: --depth takes 16, 24 or 32");
      }
      depth = int(*parsed);
    } else if (option == "--visual") {
      if (value != "truecolor" && value != "directcolor") {
        return fail("selftest: --visual takes truecolor or directcolor");
      }
      direct = value == "directcolor";
    } else if (option == "--wm-delete") {
      if (value != "yes" && value != "no") return fail("selftest: --wm-delete takes yes or no");
      wm_delete_protocol = value == "yes";
    } else if (option == "--timeout") {
      auto parsed = parse_seconds(value);
      if (!parsed) return fail("selftest: --timeout takes seconds, not '" + value + "'");
      timeout_s = *parsed;
    } else {
      return fail("selftest: unknown option '" + option + "'");
    }
  }
  Connection x(open_display());
  if (!x.display) return fail("cannot open display " + display_name());
  Display* d = x.display;
  int screen = DefaultScreen(d);
  Window root = RootWindow(d, screen);
  XVisualInfo info{};
  if (!XMatchVisualInfo(d, screen, depth, direct ? DirectColor : TrueColor, &info)) {
    return fail("selftest: the server has no depth-" + std::to_string(depth) + (direct ? " DirectColor" : " TrueColor") +
                " visual");
  }
  // A visual other than the root's needs its own colormap and border pixel,
  // or XCreateWindow fails with BadMatch.
  XSetWindowAttributes set{};
  set.colormap = XCreateColormap(d, root, info.visual, direct ? AllocAll : AllocNone);
  if (direct) {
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
  Window window = XCreateWindow(d, root, 40, 30, unsigned(width), unsigned(height), 0, depth, InputOutput,
                                info.visual, CWColormap | CWBorderPixel | CWBackPixel | CWEventMask, &set);
  XStoreName(d, window, title.c_str());
  Atom utf8 = XInternAtom(d, "UTF8_STRING", False);
  XChangeProperty(d, window, XInternAtom(d, "_NET_WM_NAME", False), utf8, 8, PropModeReplace,
                  reinterpret_cast<const unsigned char*>(title.data()), int(title.size()));
  Atom wm_protocols = XInternAtom(d, "WM_PROTOCOLS", False);
  Atom wm_delete = XInternAtom(d, "WM_DELETE_WINDOW", False);
  if (wm_delete_protocol) XSetWMProtocols(d, window, &wm_delete, 1);

  // The pattern in the window's own pixel layout, drawn on every Expose.
  XImage* image = XCreateImage(d, info.visual, unsigned(depth), ZPixmap, 0, nullptr, unsigned(width),
                               unsigned(height), 32, 0);
  image->data = static_cast<char*>(std::malloc(size_t(image->bytes_per_line) * size_t(height)));
  unsigned long alpha_mask =
      depth == 32 ? 0xffffffffUL & ~(info.visual->red_mask | info.visual->green_mask | info.visual->blue_mask) : 0;
  for (int y = 0; y < height; ++y) {
    for (int px = 0; px < width; ++px) {
      uint8_t rgb[3];
      pattern_rgb(px, y, width, height, rgb);
      if (direct) {
        for (uint8_t& c : rgb) c = uint8_t(255 - c);
      }
      XPutPixel(image, px, y, to_pixel(info.visual, alpha_mask, rgb));
    }
  }
  GC gc = XCreateGC(d, window, 0, nullptr);
  XMapWindow(d, window);
  XFlush(d);

  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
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
    switch (event.type) {
      case Expose:
        XPutImage(d, window, gc, image, event.xexpose.x, event.xexpose.y, event.xexpose.x, event.xexpose.y,
                  unsigned(event.xexpose.width), unsigned(event.xexpose.height));
        if (event.xexpose.count == 0) {
          XSync(d, False);
          if (!drawn) std::printf("drawn %s %dx%d depth %d\n", hex_id(window).c_str(), width, height, depth);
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
        if (event.xclient.message_type == wm_protocols && Atom(event.xclient.data.l[0]) == wm_delete) {
          std::printf("close\n");
          exit_code = 0;
          running = false;
        }
        break;
      case DestroyNotify:
        std::printf("destroyed\n");
        running = false;
        window = 0;
        break;
      default:
        break;
    }
  }
  XDestroyImage(image);
  XFreeGC(d, gc);
  if (window) XDestroyWindow(d, window);
  XFreeColormap(d, set.colormap);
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

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "%s\n", kUsage);
    return 1;
  }
  std::string_view command = argv[1];
  if (command == "wait") return run_wait(argc, argv);
  if (command == "key") return run_key(argc, argv);
  if (command == "drag") return run_drag(argc, argv);
  if (command == "scroll") return run_scroll(argc, argv);
  if (command == "capture") return run_capture(argc, argv);
  if (command == "close") return run_close(argc, argv);
  if (command == "resize") return run_resize(argc, argv);
  if (command == "selftest") return run_selftest(argc, argv);
  if (command == "check-pattern") return run_check_pattern(argc, argv);
  if (command == "--help" || command == "-h") {
    std::printf("%s\n", kUsage);
    return 0;
  }
  return fail("unknown command '" + std::string(command) + "'; run x11_drive for the usage");
}
