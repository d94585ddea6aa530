// basso — the command-line program: `basso <command> [options]`, `basso <command> --help`.
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "basso/base/heap.h"
#include "commands.h"

namespace {

void print_usage() {
  std::cout << "usage: basso <command> [options]\n\n"
               "basso turns pictures and models into carved reliefs, toolpaths and G-code.\n\n"
               "commands:\n";
  for (const auto& c : basso::cli::commands()) {
    std::string name(c.name);
    name.resize(12, ' ');
    std::cout << "  " << name << c.summary << "\n";
  }
  std::cout << "\n'basso <command> --help' describes one command.\n";
}

}  // namespace

int main(int argc, char** argv) {
  basso::keep_freed_memory();  // one command, then exit (basso/base/heap.h)
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_usage();
    return args.empty() ? 2 : 0;
  }
  for (const auto& c : basso::cli::commands()) {
    if (c.name != args[0]) continue;
    try {
      return c.run(std::span<const std::string>(args).subspan(1));
    } catch (const std::exception& e) {
      std::cerr << "basso " << c.name << ": internal error: " << e.what() << "\n";
      return 1;
    }
  }
  std::cerr << "basso: unknown command '" << args[0] << "' (see 'basso --help')\n";
  return 2;
}
