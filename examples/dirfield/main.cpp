// dirfield: the command-line program over the dirfield library.
//
//   dirfield COMMAND ARGUMENTS... [--report FILE.json] [--threads N]
//   dirfield --version
//
// Exit codes: 0 on success, 1 on bad input (a one-line reason on stderr), 2 on a usage error, 130 when
// Ctrl-C stopped it (no output file is written).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#include "commands.h"

#include <dirfield/errors.h>
#include <dirfield/version.h>

#include <iostream>

namespace {

void print_overview(std::ostream& out) {
  out << "usage: dirfield COMMAND ARGUMENTS... [--report FILE.json] [--threads N]\n       dirfield --version\n\ncommands:\n";
  for (const cli::Command* command : cli::all_commands())
    out << "  " << command->name << std::string(12 - std::min<std::size_t>(11, command->name.size()), ' ')
        << command->summary.substr(0, command->summary.find('\n')) << '\n';
  out << "\n'dirfield COMMAND --help' describes a command.\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    print_overview(std::cerr);
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    print_overview(std::cout);
    return 0;
  }
  if (name == "--version") {
    std::cout << "dirfield " << DIRFIELD_VERSION << '\n';
    return 0;
  }
  const cli::Command* command = nullptr;
  for (const cli::Command* c : cli::all_commands())
    if (c->name == name) command = c;
  if (!command) {
    std::cerr << "dirfield: unknown command '" << name << "' (try dirfield --help)\n";
    return 2;
  }
  try {
    const cli::Arguments args = cli::parse(*command, argc, argv, 2);
    if (args.has("help")) {
      std::cout << cli::usage(*command);
      return 0;
    }
    cli::catch_interrupts();
    return command->run(args);
  } catch (const cli::Usage_error& e) {
    std::cerr << "dirfield " << name << ": " << e.what() << " (try dirfield " << name << " --help)\n";
    return 2;
  } catch (const std::exception& e) {
    // After Ctrl-C a stage may fail on what the interrupted one left (a cancelled solve): report the interrupt.
    if (cli::interrupted()) {
      std::cerr << "dirfield " << name << ": interrupted\n";
      return 130;
    }
    const bool memory = dynamic_cast<const std::bad_alloc*>(&e) != nullptr;
    std::cerr << "dirfield " << name << ": " << (memory ? "out of memory" : e.what()) << '\n';
    return 1;
  }
}
