#!/usr/bin/env bash
# Style checks: clang-format (.clang-format) on every tracked C++ file, then clang-tidy
# (.clang-tidy: naming, bugprone, performance) on the libraries' sources, with the compile commands
# of a configured build folder (default build/, configured here when missing).
#
#   scripts/lint.sh [--format-only] [--naming-only] [--fix]
#
#   --format-only  skip clang-tidy
#   --naming-only  clang-tidy with the naming check alone (the one that fails the lint; CI runs
#                  this: the bugprone and performance checks only warn and take twice the time)
#   --fix          rewrite the files clang-format would change (clang-tidy still only reports)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
format_only=0
naming_only=0
fix=0
for arg in "$@"; do
  case "$arg" in
    --format-only) format_only=1 ;;
    --naming-only) naming_only=1 ;;
    --fix) fix=1 ;;
    *) echo "usage: scripts/lint.sh [--format-only] [--naming-only] [--fix]" >&2; exit 2 ;;
  esac
done
for tool in clang-format clang-tidy run-clang-tidy; do
  command -v "$tool" >/dev/null || { echo "lint: $tool not found (apt-get install clang-format clang-tidy)" >&2; exit 1; }
done

mapfile -t files < <(git ls-files '*.h' '*.cpp')
if (( fix )); then
  clang-format -i "${files[@]}"
fi
echo "lint: clang-format on ${#files[@]} files"
unformatted=()
for f in "${files[@]}"; do
  clang-format --dry-run -Werror "$f" >/dev/null 2>&1 || unformatted+=("$f")
done
if (( ${#unformatted[@]} )); then
  echo "lint: not formatted (scripts/lint.sh --fix, or clang-format -i):" >&2
  printf '  %s\n' "${unformatted[@]}" >&2
  exit 1
fi
(( format_only )) && exit 0

build="$here/build"
if [[ ! -f "$build/compile_commands.json" ]]; then
  cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
# The idlc-generated headers must exist for the service sources.
cmake --build "$build" --target cairn_idl >/dev/null
libraries="graph backend store frontend local_mapping datasets evaluation loop_closure services"
regex="^$here/($(echo $libraries | tr ' ' '|'))/.*\\.cpp\$"
echo "lint: clang-tidy on the sources of: $libraries"
checks=()
(( naming_only )) && checks=(-checks='-*,readability-identifier-naming')
run-clang-tidy -quiet -p "$build" -extra-arg=-std=c++17 "${checks[@]}" -j "$(nproc 2>/dev/null || echo 2)" "$regex" >"$build/clang-tidy.log" 2>&1 || {
  grep -E "(error|warning):" "$build/clang-tidy.log" | sort -u >&2
  echo "lint: clang-tidy found problems (full log: $build/clang-tidy.log)" >&2
  exit 1
}
echo "lint: clean"
