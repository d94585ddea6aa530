#include <iostream>

#include "args.h"
#include "basso/base/version.h"

namespace basso::cli {

int run_version(std::span<const std::string> args) {
  ArgParser parser("basso version", "Prints the version of basso.");
  parser.positionals(0, 0);
  auto parsed = parser.parse_or_help(args, "version");
  if (!parsed) return parsed.error();
  std::cout << "basso " << version << "\n";
  return 0;
}

}  // namespace basso::cli
