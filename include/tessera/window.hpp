// A window to present frames in (docs/architecture.md's stage 15), and the
// keyboard and mouse input it receives, in types of Tessera's own so that
// what reacts to input can be written and tested without a window. The
// window shows the last image presented until the next one; presenting
// copies a CPU image into the window system's software framebuffer (SDL2's
// window surface: shared memory on X11), never through a GPU. Lives in the
// tessera_window library, built when SDL2 is found (TESSERA_BUILD_VIEWER).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "tessera/image.hpp"
#include "tessera/result.hpp"

namespace tessera {

// A key by what it is on a US layout, whatever the shift state: printable
// keys are their unshifted ASCII character (Key('a'), Key('0'), Key('='),
// Key('-'), ...); the others have names. Letters are lower case.
enum class Key : uint32_t {
  kUnknown = 0,
  kBackspace = 8,
  kTab = 9,
  kReturn = 13,
  kEscape = 27,
  kSpace = 32,
  kLeft = 0x100,
  kRight,
  kUp,
  kDown,
  kPageUp,
  kPageDown,
  kHome,
  kEnd,
  kKeypadPlus,
  kKeypadMinus,
  kF1 = 0x110,  // kF1 + n - 1 is Fn, up to F12
  kF12 = kF1 + 11,
};
constexpr Key key_of(char c) { return Key(uint8_t(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c)); }

// Held modifier keys, as bits.
inline constexpr uint8_t kModShift = 1;
inline constexpr uint8_t kModCtrl = 2;
inline constexpr uint8_t kModAlt = 4;

enum class MouseButton : uint8_t { kNone, kLeft, kMiddle, kRight };
// InputEvent::buttons: the buttons held, as bits.
constexpr uint8_t button_bit(MouseButton b) { return uint8_t(1u << uint32_t(b)); }

struct InputEvent {
  enum class Type : uint8_t {
    kNone,
    kKeyDown,    // key, modifiers, repeat
    kKeyUp,      // key, modifiers
    kMouseDown,  // button, x, y, modifiers
    kMouseUp,    // button, x, y
    kMouseMove,  // x, y, dx, dy (pixels since the last move), buttons held
    kWheel,      // dy clicks: above 0 turned away from the user; x, y the pointer
    kResize,     // width, height: the window's new size in pixels
    kQuit,       // the window was closed (or the process asked to stop)
    kWake,       // Window::wake from another thread
  };
  Type type = Type::kNone;
  Key key = Key::kUnknown;
  uint8_t modifiers = 0;
  bool repeat = false;  // a key held down, repeating
  MouseButton button = MouseButton::kNone;
  uint8_t buttons = 0;
  int32_t x = 0, y = 0;
  int32_t dx = 0, dy = 0;
  uint32_t width = 0, height = 0;
};

struct WindowDesc {
  std::string title = "Tessera";
  uint32_t width = 1280;  // client area in pixels, 1..16384
  uint32_t height = 720;
  bool resizable = true;
};

class Window {
 public:
  // Opens the window on the display. Without one (no X11 or Wayland
  // display to connect to) it fails with kUnsupported and a message that
  // says so. One window at a time per process; call its functions from
  // the thread that opened it, except wake.
  static Result<Window> open(const WindowDesc& desc);
  Window(Window&&) noexcept;
  Window& operator=(Window&&) noexcept;
  ~Window();

  // The next input event if one is waiting (false: none).
  bool poll(InputEvent* event);
  // The next input event, waiting up to timeout_ms for one (false: none came).
  bool wait(InputEvent* event, uint32_t timeout_ms);
  // Makes wait return a kWake event; safe to call from any thread while
  // the window is open.
  void wake() const;
  // Shows `frame` (RGBA or RGB, 8 bits) until the next present, scaled to
  // the window when their sizes differ (alpha is ignored).
  Status present(const Image& frame);
  uint32_t width() const;
  uint32_t height() const;
  void set_title(const std::string& title);

 private:
  struct State;
  explicit Window(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace tessera
