// The tessera command: parses the command line with CLI11 into one of the
// subcommands (render, render --classic, view, bench, info; each in its
// own *_command.cpp) and runs it. Help goes to stdout with status 0; a
// parse error is one line "tessera: ..." on stderr with status 2.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "cli_options.hpp"

namespace {

using tessera::app::Command;

// `render --classic` renders another scene with other options (--frames N
// rather than A-B, --format, --tile), so it is a parser of its own, picked
// before parsing.
bool wants_classic(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) != "render") return false;
  for (int i = 2; i < argc; ++i)
    if (std::string(argv[i]) == "--classic") return true;
  return false;
}

#if !TESSERA_HAS_VIEWER
Command add_missing_view_command(CLI::App& app) {
  app.add_subcommand("view", "show a scene in a window (not in this build)")->allow_extras();
  return []() -> int {
    tessera::app::fail("this tessera was built without the viewer (SDL2 was not found, or TESSERA_BUILD_VIEWER=OFF)");
  };
}
#endif

}  // namespace

int main(int argc, char** argv) {
  namespace app = tessera::app;
  CLI::App cli("Tessera renders 3D scenes on the CPU.", "tessera");
  // Inherited by every subcommand: a repeated option takes its last
  // value, as before; arguments no command knows are refused by
  // refuse_extras with the command's own line.
  cli.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  cli.allow_extras();
  cli.require_subcommand(0, 1);
  cli.set_help_flag("-h,--help", "show this help");
  cli.formatter(app::make_formatter());

  std::vector<std::pair<CLI::App*, Command>> commands;
  auto add = [&](const char* name, Command (*make)(CLI::App&)) {
    Command run = make(cli);
    commands.emplace_back(cli.get_subcommand(name), std::move(run));
  };
  add("render", wants_classic(argc, argv) ? app::add_classic_command : app::add_render_command);
#if TESSERA_HAS_VIEWER
  add("view", app::add_view_command);
#else
  add("view", add_missing_view_command);
#endif
  add("bench", app::add_bench_command);
  add("info", app::add_info_command);
  cli.footer("Run 'tessera COMMAND --help' for the options of a command.");

  if (argc < 2) {
    std::fputs(cli.help().c_str(), stderr);
    return 2;
  }
  if (std::string(argv[1]) == "help") {
    std::fputs(cli.help().c_str(), stdout);
    return 0;
  }
  try {
    cli.parse(argc, argv);
  } catch (const CLI::Success& help) {
    return cli.exit(help);
  } catch (const CLI::ParseError& e) {
    app::fail(app::one_line(e));
  }
  for (auto& [cmd, run] : commands)
    if (cmd->parsed()) return run();
  const std::vector<std::string> extras = cli.remaining();
  if (!extras.empty()) app::fail("unknown command '" + extras.front() + "' (see 'tessera --help')");
  std::fputs(cli.help().c_str(), stderr);
  return 2;
}
