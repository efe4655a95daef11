// What x11_drive's commands share (x11_windows.cpp defines it): one-line
// failures, argument parsing, the display connection with X errors recorded
// in g_x_error, finding a viewable window by title, XTEST input preparation,
// the common `[--delay MS] [--hold MS] TITLE ARGS...` parsing, a visual's
// channel masks, and each command's entry point, called from main.
#pragma once

// Xlib defines `Status`, `None` and `Bool` as macros: a file that includes
// tessera's headers includes them before this one.
#include <X11/Xlib.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace x11_drive {

// Prints "x11_drive: MESSAGE" on stderr; returns the exit status 1.
int fail(const std::string& message);
void sleep_ms(int ms);
std::optional<long> parse_int(std::string_view text, long lo, long hi);
std::optional<double> parse_seconds(const std::string& text);
std::optional<std::pair<int, int>> parse_size(const std::string& text);
std::string hex_id(Window id);

// The last X error's code; callers zero it before a request and check after.
extern int g_x_error;

// Owns a display connection: closes it when it goes out of scope.
struct Connection {
  Display* display = nullptr;
  explicit Connection(Display* d) : display(d) {}
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;
  ~Connection() {
    if (display) XCloseDisplay(display);
  }
};

// Opens DISPLAY with the recording error handler installed.
Display* open_display();
std::string display_name();

// A window found by title: its id, size, and the screen and root it is on.
struct Target {
  Window id = 0;
  int width = 0;
  int height = 0;
  int screen = 0;
  Window root = 0;
};

std::optional<Target> find_window(Display* display, std::string_view title);
std::optional<Target> wait_for_window(Display* display, std::string_view title, double timeout_s);
std::string not_found(const std::string& title);
bool has_xtest(Display* display);
std::pair<int, int> to_root(Display* display, const Target& target, int x, int y);
void move_pointer(Display* display, const Target& target, int x, int y);
bool prepare_input(Display* display, const Target& target);

// A command's common arguments: its window title, delays and the rest.
struct Session {
  std::string title;
  int delay_ms = -1;  // -1: the command's own default
  int hold_ms = 20;
  std::vector<std::string> args;  // after TITLE
};

// Parses `[--delay MS] [--hold MS] TITLE ARGS...`.
std::optional<Session> parse_session(int argc, char** argv, int first, std::string& error);

// A visual's field for one channel: its shift and width in bits.
struct Channel {
  int shift = 0;
  int bits = 0;
};
Channel channel_of(unsigned long mask);

// The commands: argv[1] is the command's name; each returns the exit status.
int run_wait(int argc, char** argv);
int run_key(int argc, char** argv);
int run_drag(int argc, char** argv);
int run_scroll(int argc, char** argv);
int run_capture(int argc, char** argv);
int run_close(int argc, char** argv);
int run_resize(int argc, char** argv);
int run_selftest(int argc, char** argv);
int run_check_pattern(int argc, char** argv);

}  // namespace x11_drive
