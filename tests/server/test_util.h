#pragma once
// Helpers shared by the server tests: a fresh temporary directory per test (the one TempDir of all
// the test binaries, tests/support/temp_dir.h).

#include "support/temp_dir.h"

namespace basso::server::test {

using basso::test::TempDir;

}  // namespace basso::server::test
