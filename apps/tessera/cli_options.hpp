// What the tessera command's subcommands share over CLI11: failing with one
// line, options whose values are checked by a parser that names what a bad
// one should be ("--msaa takes 1, 2, 4 or 8 ..., not '3'"), the device
// options every command takes (--threads, --simd, --tile), and each
// command's entry point, which main.cpp dispatches to.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "tessera/device.hpp"

namespace tessera::app {

// Prints "tessera: MESSAGE" to stderr and exits with status 2.
[[noreturn]] void fail(const std::string& message);

// Parsers of values as the command line spells them: each fills *out and
// says true, or leaves it and says false.
using UintParser = std::function<bool(const std::string&, uint32_t*)>;
// A decimal number lo..hi with nothing else in the string.
bool parse_uint(const std::string& s, uint32_t max, uint32_t* out);
UintParser whole(uint32_t lo, uint32_t hi);
// A number lo..hi (strtof's syntax), never NaN.
bool parse_float(const std::string& s, float lo, float hi, float* out);
// "A,B,C..." split at its commas.
std::vector<std::string> split_commas(const std::string& v);
// One of `names`, as its value.
template <class T>
std::function<bool(const std::string&, T*)> one_of(std::vector<std::pair<std::string, T>> names) {
  return [names = std::move(names)](const std::string& v, T* out) {
    for (const auto& [name, value] : names)
      if (v == name) return *out = value, true;
    return false;
  };
}

// Adds option `name` (CLI11's "-o,--output" form) of type T: `parse`
// checks each value as CLI11 validates it, a refused one ending parsing
// with "NAME takes WHAT, not 'VALUE'" (what main prints), and after
// parsing turns the last value given into the T that `store` takes.
// `type` is the value's name in --help.
template <class T>
CLI::Option* add_checked(CLI::App& cmd, const std::string& name, const std::string& type, const std::string& help,
                         const std::string& what, std::function<bool(const std::string&, T*)> parse,
                         std::function<void(const T&)> store) {
  auto validate = [parse, what](std::string& v) -> std::string {
    T scratch{};
    return parse(v, &scratch) ? std::string() : "takes " + what + ", not '" + v + "'";
  };
  auto assign = [parse, store](const std::string& v) {
    T value{};
    (void)parse(v, &value);
    store(value);
  };
  return cmd.add_option_function<std::string>(name, assign, help)->type_name(type)->check(CLI::Validator(validate, ""));
}
// The same, storing into *out.
template <class T>
CLI::Option* add_checked(CLI::App& cmd, const std::string& name, const std::string& type, const std::string& help,
                         const std::string& what, std::function<bool(const std::string&, T*)> parse, T* out) {
  return add_checked<T>(cmd, name, type, help, what, std::move(parse), [out](const T& v) { *out = v; });
}

// --size WxH, each 1..16384.
CLI::Option* add_size_option(CLI::App& cmd, uint32_t* width, uint32_t* height, const std::string& help);
// --threads (every command's), --simd and, with `tile`, --tile, into *desc.
void add_device_options(CLI::App& cmd, DeviceDesc* desc, bool tile);

// The help formatter of every command: descriptions wrapped to 80 columns.
std::shared_ptr<CLI::Formatter> make_formatter();
// The "NAME: MESSAGE" of CLI11's errors as the one line the command prints.
std::string one_line(const CLI::Error& e);
// Fails with one line when `cmd` was given arguments it does not know.
void refuse_extras(const CLI::App& cmd, const std::string& help_command);

// The commands: each adds its subcommand to `app` and returns what runs it
// once the command line is parsed into its options.
using Command = std::function<int()>;
Command add_render_command(CLI::App& app);   // render_command.cpp
Command add_classic_command(CLI::App& app);  // classic_command.cpp: render --classic
Command add_view_command(CLI::App& app);     // view_command.cpp
Command add_bench_command(CLI::App& app);    // bench_command.cpp
Command add_info_command(CLI::App& app);     // info_command.cpp

}  // namespace tessera::app
