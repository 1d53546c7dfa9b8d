#!/usr/bin/env bash
# One entry point for a fresh Debian 12 machine: installs what is missing, builds, then
#   demo      runs Cairn's main job on its built-in data
#   test      runs every test (Release build)
#   sanitize  runs the core libraries' test suites under AddressSanitizer + UBSan (graph, backend,
#             store, frontend, local_mapping, evaluation, loop_closure; skips the slow
#             benchmark-file tests). The datasets suite is left out: it runs the programs, which
#             would put the whole project under the sanitizers (its library is built instrumented
#             and exercised by the other suites).
#   lint      clang-format check of every C++ file and clang-tidy (.clang-tidy) over the libraries
#   bench     builds and runs the benchmarks, writing docs/benchmarks.md tables to build/bench-results
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
what="${1:-demo}"
shift || true
jobs="$(nproc 2>/dev/null || echo 2)"

"$here/scripts/install-deps.sh"

build() {  # build DIR [cmake args...]
  local dir="$1"; shift
  cmake -S "$here" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
  cmake --build "$dir" -j "$jobs"
}

case "$what" in
  demo)
    build "$here/build"
    "$here/build/services/cairn" demo "$@"
    ;;
  test)
    build "$here/build"
    ctest --test-dir "$here/build" --output-on-failure -j "$jobs" "$@"
    ;;
  sanitize)
    dir="$here/build-sanitize"
    cmake -S "$here" -B "$dir" -G Ninja -DCAIRN_SANITIZE=ON -DCAIRN_BUILD_BENCHMARKS=OFF \
      -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
    core="graph backend store frontend local_mapping evaluation loop_closure"
    targets=()
    # The list first: grep -q on a pipe could end ninja with SIGPIPE, which pipefail would report.
    all_targets="$(ninja -C "$dir" -t targets all)"
    for suite in $core; do
      if grep -q "^cairn_${suite}_tests:" <<<"$all_targets"; then targets+=("cairn_${suite}_tests"); fi
    done
    cmake --build "$dir" -j "$jobs" --target "${targets[@]}"
    ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      ctest --test-dir "$dir" --output-on-failure -j "$jobs" -L "^(${core// /|})\$" \
      -E 'BenchmarkOptimum' "$@"
    ;;
  lint)
    "$here/scripts/lint.sh" "$@"
    ;;
  bench)
    build "$here/build"
    "$here/bench/run_benchmarks.sh" "$here/build" "$@"
    ;;
  *)
    echo "usage: scripts/cairn.sh demo|test|sanitize|lint|bench [args]" >&2
    exit 2
    ;;
esac
