// Window (window.hpp) on SDL2: the video subsystem only, a window whose
// surface is the window system's software framebuffer (SDL's framebuffer
// acceleration is turned off, so no renderer or GPU is ever made), SDL's
// events translated into InputEvent, and wake as a user event.
#include <SDL2/SDL.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>

#include "tessera/window.hpp"

namespace tessera {

namespace {

std::atomic<bool> g_open{false};  // SDL's video state is per process: one window

Key translate_key(SDL_Keycode k) {
  if (k >= 'a' && k <= 'z') return Key(uint32_t(k));
  if (k >= 32 && k < 127) return Key(uint32_t(k));
  switch (k) {
    case SDLK_BACKSPACE: return Key::kBackspace;
    case SDLK_TAB: return Key::kTab;
    case SDLK_RETURN: case SDLK_KP_ENTER: return Key::kReturn;
    case SDLK_ESCAPE: return Key::kEscape;
    case SDLK_LEFT: return Key::kLeft;
    case SDLK_RIGHT: return Key::kRight;
    case SDLK_UP: return Key::kUp;
    case SDLK_DOWN: return Key::kDown;
    case SDLK_PAGEUP: return Key::kPageUp;
    case SDLK_PAGEDOWN: return Key::kPageDown;
    case SDLK_HOME: return Key::kHome;
    case SDLK_END: return Key::kEnd;
    case SDLK_KP_PLUS: return Key::kKeypadPlus;
    case SDLK_KP_MINUS: return Key::kKeypadMinus;
    default: break;
  }
  if (k >= SDLK_F1 && k <= SDLK_F12) return Key(uint32_t(Key::kF1) + uint32_t(k - SDLK_F1));
  return Key::kUnknown;
}

uint8_t translate_mods(uint16_t m) {
  return uint8_t(((m & KMOD_SHIFT) ? kModShift : 0) | ((m & KMOD_CTRL) ? kModCtrl : 0) |
                 ((m & KMOD_ALT) ? kModAlt : 0));
}

MouseButton translate_button(uint8_t b) {
  switch (b) {
    case SDL_BUTTON_LEFT: return MouseButton::kLeft;
    case SDL_BUTTON_MIDDLE: return MouseButton::kMiddle;
    case SDL_BUTTON_RIGHT: return MouseButton::kRight;
    default: return MouseButton::kNone;
  }
}

uint8_t translate_buttons(uint32_t state) {
  return uint8_t(((state & SDL_BUTTON_LMASK) ? button_bit(MouseButton::kLeft) : 0) |
                 ((state & SDL_BUTTON_MMASK) ? button_bit(MouseButton::kMiddle) : 0) |
                 ((state & SDL_BUTTON_RMASK) ? button_bit(MouseButton::kRight) : 0));
}

}  // namespace

struct Window::State {
  SDL_Window* window = nullptr;
  uint32_t wake_event = 0;
  ~State() {
    if (window != nullptr) SDL_DestroyWindow(window);
    SDL_QuitSubSystem(SDL_INIT_VIDEO);
    SDL_Quit();
    g_open = false;
  }
  // False for SDL events that are not input (they are skipped).
  bool translate(const SDL_Event& e, InputEvent* out) const {
    InputEvent r;
    switch (e.type) {
      case SDL_QUIT: r.type = InputEvent::Type::kQuit; break;
      case SDL_KEYDOWN:
      case SDL_KEYUP:
        r.type = e.type == SDL_KEYDOWN ? InputEvent::Type::kKeyDown : InputEvent::Type::kKeyUp;
        r.key = translate_key(e.key.keysym.sym);
        r.modifiers = translate_mods(e.key.keysym.mod);
        r.repeat = e.key.repeat != 0;
        break;
      case SDL_MOUSEBUTTONDOWN:
      case SDL_MOUSEBUTTONUP:
        r.type = e.type == SDL_MOUSEBUTTONDOWN ? InputEvent::Type::kMouseDown : InputEvent::Type::kMouseUp;
        r.button = translate_button(e.button.button);
        r.x = e.button.x, r.y = e.button.y;
        r.modifiers = translate_mods(uint16_t(SDL_GetModState()));
        break;
      case SDL_MOUSEMOTION:
        r.type = InputEvent::Type::kMouseMove;
        r.x = e.motion.x, r.y = e.motion.y;
        r.dx = e.motion.xrel, r.dy = e.motion.yrel;
        r.buttons = translate_buttons(e.motion.state);
        r.modifiers = translate_mods(uint16_t(SDL_GetModState()));
        break;
      case SDL_MOUSEWHEEL:
        r.type = InputEvent::Type::kWheel;
        r.dy = e.wheel.direction == SDL_MOUSEWHEEL_FLIPPED ? -e.wheel.y : e.wheel.y;
        SDL_GetMouseState(&r.x, &r.y);
        break;
      case SDL_WINDOWEVENT:
        if (e.window.event != SDL_WINDOWEVENT_SIZE_CHANGED) return false;
        r.type = InputEvent::Type::kResize;
        r.width = uint32_t(std::max(e.window.data1, 1));
        r.height = uint32_t(std::max(e.window.data2, 1));
        break;
      default:
        if (e.type != wake_event) return false;
        r.type = InputEvent::Type::kWake;
        break;
    }
    *out = r;
    return true;
  }
};

Result<Window> Window::open(const WindowDesc& desc) {
  if (desc.width == 0 || desc.height == 0 || desc.width > 16384 || desc.height > 16384)
    return make_error(ErrorCode::kInvalidSize, "window size " + std::to_string(desc.width) + "x" +
                                                   std::to_string(desc.height) + " is outside 1..16384");
  // Asked first, so that SDL's attempts at other drivers print nothing.
  auto set = [](const char* v) { return std::getenv(v) != nullptr && *std::getenv(v) != '\0'; };
  if (!set("DISPLAY") && !set("WAYLAND_DISPLAY") && !set("SDL_VIDEODRIVER"))
    return make_error(ErrorCode::kUnsupported, "no display to open a window on (neither DISPLAY nor WAYLAND_DISPLAY is set)");
  if (g_open.exchange(true)) return make_error(ErrorCode::kInvalidState, "a window is already open");
  // The window's surface in system memory, as the window system gives it,
  // rather than a texture of an accelerated renderer.
  SDL_SetHint(SDL_HINT_FRAMEBUFFER_ACCELERATION, "0");
  if (SDL_Init(SDL_INIT_VIDEO) != 0) {
    const std::string why = SDL_GetError();
    SDL_Quit();
    g_open = false;
    return make_error(ErrorCode::kUnsupported, "no display to open a window on (" + why + ")");
  }
  auto st = std::make_unique<State>();
  // Without a display SDL falls back to drivers that show nothing; a
  // window there would run unseen, so it is refused like no display.
  const char* driver = SDL_GetCurrentVideoDriver();
  const std::string name = driver != nullptr ? driver : "";
  if (name.empty() || name == "offscreen" || name == "dummy" || name == "evdev")
    return make_error(ErrorCode::kUnsupported, "no display to open a window on (SDL found only its '" + name +
                                                   "' video driver; is DISPLAY or WAYLAND_DISPLAY set?)");
  st->wake_event = SDL_RegisterEvents(1);
  const uint32_t flags = SDL_WINDOW_SHOWN | (desc.resizable ? SDL_WINDOW_RESIZABLE : 0);
  st->window = SDL_CreateWindow(desc.title.c_str(), SDL_WINDOWPOS_UNDEFINED, SDL_WINDOWPOS_UNDEFINED, int(desc.width),
                                int(desc.height), flags);
  if (st->window == nullptr)
    return make_error(ErrorCode::kUnsupported, std::string("cannot open a window: ") + SDL_GetError());
  return Window(std::move(st));
}

Window::Window(std::unique_ptr<State> state) : state_(std::move(state)) {}
Window::Window(Window&&) noexcept = default;
Window& Window::operator=(Window&&) noexcept = default;
Window::~Window() = default;

bool Window::poll(InputEvent* event) {
  SDL_Event e;
  while (SDL_PollEvent(&e) != 0)
    if (state_->translate(e, event)) return true;
  return false;
}

bool Window::wait(InputEvent* event, uint32_t timeout_ms) {
  const uint64_t until = SDL_GetTicks64() + timeout_ms;
  SDL_Event e;
  for (;;) {
    const uint64_t now = SDL_GetTicks64();
    if (now >= until) return poll(event);
    if (SDL_WaitEventTimeout(&e, int(std::min<uint64_t>(until - now, 1000))) == 0) continue;
    if (state_->translate(e, event)) return true;
  }
}

void Window::wake() const {
  SDL_Event e;
  std::memset(&e, 0, sizeof e);
  e.type = state_->wake_event;
  SDL_PushEvent(&e);
}

Status Window::present(const Image& frame) {
  if ((frame.channels != 3 && frame.channels != 4) || frame.width == 0 || frame.height == 0 ||
      frame.pixels.size() != size_t(frame.width) * frame.height * frame.channels)
    return make_error(ErrorCode::kInvalidArgument, "present takes a non-empty RGB or RGBA image");
  SDL_Surface* target = SDL_GetWindowSurface(state_->window);
  if (target == nullptr) return make_error(ErrorCode::kUnsupported, std::string("window surface: ") + SDL_GetError());
  SDL_Surface* source = SDL_CreateRGBSurfaceWithFormatFrom(
      const_cast<uint8_t*>(frame.pixels.data()), int(frame.width), int(frame.height), int(frame.channels * 8),
      int(frame.width * frame.channels), frame.channels == 4 ? SDL_PIXELFORMAT_RGBA32 : SDL_PIXELFORMAT_RGB24);
  if (source == nullptr) return make_error(ErrorCode::kOutOfMemory, std::string("present: ") + SDL_GetError());
  // Copied, not blended over what the window showed.
  SDL_SetSurfaceBlendMode(source, SDL_BLENDMODE_NONE);
  const bool same = int(frame.width) == target->w && int(frame.height) == target->h;
  const int blit = same ? SDL_BlitSurface(source, nullptr, target, nullptr)
                        : SDL_BlitScaled(source, nullptr, target, nullptr);
  SDL_FreeSurface(source);
  if (blit != 0) return make_error(ErrorCode::kUnsupported, std::string("present: ") + SDL_GetError());
  if (SDL_UpdateWindowSurface(state_->window) != 0)
    return make_error(ErrorCode::kUnsupported, std::string("present: ") + SDL_GetError());
  return {};
}

uint32_t Window::width() const {
  int w = 0, h = 0;
  SDL_GetWindowSize(state_->window, &w, &h);
  return uint32_t(std::max(w, 1));
}

uint32_t Window::height() const {
  int w = 0, h = 0;
  SDL_GetWindowSize(state_->window, &w, &h);
  return uint32_t(std::max(h, 1));
}

void Window::set_title(const std::string& title) { SDL_SetWindowTitle(state_->window, title.c_str()); }

}  // namespace tessera
