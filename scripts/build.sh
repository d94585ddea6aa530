#!/usr/bin/env bash
# Configures and builds basso into build/<name> (default: build/release).
# usage: scripts/build.sh [release|sanitize|fuzz] [extra cmake args...]
# fuzz: clang 19 with libFuzzer, ASan and UBSan (BASSO_FUZZ); builds only the fuzz executables
# build/fuzz/tests/fuzz_<target> (scripts/fuzz.sh runs them; docs/reliability.md).
set -euo pipefail
cd "$(dirname "$0")/.."
kind=${1:-release}
targets=()
shift || true
case "$kind" in
  release) flags=(-DCMAKE_BUILD_TYPE=Release -DBASSO_SANITIZE=OFF) ;;
  sanitize) flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DBASSO_SANITIZE=ON) ;;
  # -O1 with line tables and assertions on (libFuzzer's advice); warnings are not errors here,
  # since the tree's -Werror is held by the g++ builds and clang-tidy (scripts/lint.sh).
  fuzz) flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-19 -DBASSO_FUZZ=ON
               -DBASSO_SANITIZE=OFF -DBASSO_BENCH=OFF -DBASSO_WERROR=OFF
               "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only")
        targets=(--target basso_fuzzers) ;;
  *) echo "build.sh: unknown build kind '$kind' (release, sanitize or fuzz)" >&2; exit 2 ;;
esac
# Let ccache share objects between clones of the repository (CI builds a fresh clone).
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
cmake -S . -B "build/$kind" "${flags[@]}" "$@" >/dev/null
cmake --build "build/$kind" -j"$(nproc)" "${targets[@]}"
