#!/usr/bin/env bash
# Style and static checks:
#   scripts/lint.sh format            clang-format --dry-run --Werror over every C++ file
#   scripts/lint.sh tidy [BASE]       clang-tidy (.clang-tidy) on the .cpp files changed since BASE
#                                     (a git revision), or on every .cpp file without BASE
#   scripts/lint.sh tidy recent       the same, BASE read from scripts/tidy-since (scripts/test.sh
#                                     runs this after the tests)
#   scripts/lint.sh [BASE]            both
# clang-tidy reads the compile database of build/sanitize or build/release (scripts/build.sh makes
# them; BASSO_TIDY_DB=DIR picks one). It needs clang-tidy-19 (Debian 12's bookworm-updates;
# deps.sh installs it): Debian 12's default clang-tidy is clang 14, which rejects libstdc++ 12's
# std::expected of a non-trivial type ("attempt to use a deleted function"). Files that include
# CGAL are left out: clang 19 rejects CGAL 5.5's boost/graph/iterator.h ("no member named
# 'base'"). Tidy parses every file again (5-20 s of CPU each here; the whole tree is about an
# hour of CPU), so the test run is a ratchet: every file changed since scripts/tidy-since must pass,
# and older files come in as they are touched. Move that commit on only after a whole-tree run of
# `scripts/lint.sh tidy` is clean.
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:-all}
base=${2:-}
case "$what" in format | tidy | all) ;; *) base=$what; what=all ;; esac

sources() { git ls-files '*.cpp' '*.h' | grep -v '^build/'; }

run_format() {
  echo "lint: clang-format over $(sources | wc -l) files"
  sources | xargs clang-format --dry-run --Werror
}

run_tidy() {
  local db=${BASSO_TIDY_DB:-}
  if [[ -z $db ]]; then
    for d in build/sanitize build/release; do [[ -f $d/compile_commands.json ]] && { db=$d; break; }; done
  fi
  [[ -n $db && -f $db/compile_commands.json ]] || { echo "lint: no compile_commands.json (run scripts/build.sh)" >&2; exit 2; }
  local files
  if [[ $base == recent ]]; then
    base=$(tr -d '[:space:]' <scripts/tidy-since)
    if ! git cat-file -e "$base^{commit}" 2>/dev/null; then
      # A shallow clone lacks the history to diff against: say so rather than pass silently.
      echo "lint: tidy base $base (scripts/tidy-since) is not in this clone; a shallow clone?" >&2
      exit 2
    fi
  fi
  if [[ -n $base && $base != all ]]; then
    git cat-file -e "$base^{commit}" 2>/dev/null ||
      { echo "lint: tidy base '$base' is not a commit of this clone (a shallow clone?)" >&2; exit 2; }
    files=$(git diff --name-only --diff-filter=d "$base" -- '*.cpp' | grep -v '^tests/bench/' || true)
  else
    files=$(git ls-files '*.cpp' | grep -v '^tests/bench/')
  fi
  files=$(for f in $files; do grep -q '<CGAL/' "$f" || echo "$f"; done)
  # Only what this build compiles (tests/fuzz/fuzz_libfuzzer.cpp is in build/fuzz's database only).
  files=$(for f in $files; do grep -q "\"file\": \"$PWD/$f\"" "$db/compile_commands.json" && echo "$f"; done || true)
  [[ -z $files ]] && { echo "lint: no C++ files changed since $base"; return 0; }
  echo "lint: clang-tidy on $(echo "$files" | wc -l) files (${base:-all}, $db)"
  local tidy=clang-tidy-19
  command -v $tidy >/dev/null || { echo "lint: $tidy is missing (scripts/deps.sh installs it)" >&2; exit 2; }
  # -Wno-unknown-warning-option: the database holds GCC's warning flags (-Wno-restrict, ...).
  # -Wno-deprecated-declarations: clang 19 flags libstdc++ 12's own use of get_temporary_buffer
  # inside std::stable_sort; the GCC build (-Werror) still reports any deprecated call of ours.
  echo "$files" | xargs -P "$(nproc)" -n 4 $tidy -p "$db" --quiet \
    --extra-arg=-Wno-unknown-warning-option --extra-arg=-Wno-deprecated-declarations
}

[[ $what == format || $what == all ]] && run_format
[[ $what == tidy || $what == all ]] && run_tidy
echo "lint: clean"
