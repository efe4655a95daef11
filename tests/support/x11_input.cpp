// x11_drive's input commands, sent through XTEST as a person's would be:
// key (keysym names with shift+ and ctrl+, each pressed and released),
// drag (a button held along a straight path in steps) and scroll (wheel
// clicks at the window's centre). Called from main in x11_drive.cpp.
#include "x11_drive.hpp"

#include <X11/extensions/XTest.h>
#include <X11/keysym.h>

#include <cctype>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace x11_drive {
namespace {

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

}  // namespace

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

}  // namespace x11_drive
