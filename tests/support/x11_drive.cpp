// x11_drive: drives a real X window for the window tests (`tessera view`
// under xvfb-run): finds a window by title, sends it keys, drags and wheel
// clicks through XTEST, captures it to a PNG and asks it to close; its own
// selftest window and check-pattern test it (tests/x11_drive_selftest.sh).
// main picks the command: x11_windows.cpp (wait, close, resize), x11_input.cpp
// (key, drag, scroll), x11_capture.cpp and x11_selftest.cpp run them.
#include "x11_drive.hpp"

#include <cstdio>
#include <string>
#include <string_view>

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


}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "%s\n", kUsage);
    return 1;
  }
  using namespace x11_drive;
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
