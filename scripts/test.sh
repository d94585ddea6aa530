#!/usr/bin/env bash
# Installs what is missing, checks that every C++ file is formatted (.clang-format), builds basso
# with AddressSanitizer + UndefinedBehaviorSanitizer, runs every test with ctest, then clang-tidy on
# the files changed since scripts/tidy-since (scripts/lint.sh tidy recent). The exit
# status is the format check's when it fails, else ctest's when it fails, else clang-tidy's.
# BASSO_TEST_BUILD=release runs the tests on the optimised build instead.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh
scripts/lint.sh format
kind=${BASSO_TEST_BUILD:-sanitize}
scripts/build.sh "$kind"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
status=0
(cd "build/$kind" && ctest --output-on-failure -j"$(nproc)" --timeout 600) || status=$?
tidy=0
BASSO_TIDY_DB="build/$kind" scripts/lint.sh tidy recent || tidy=$?
[[ $status != 0 ]] || status=$tidy
exit "$status"
