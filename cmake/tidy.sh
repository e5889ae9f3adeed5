#!/usr/bin/env bash
# Runs clang-tidy (.clang-tidy) on the C++ sources of core/ with the release build's compile
# commands: cmake/tidy.sh [FILE...]. Exits non-zero on any finding.
set -euo pipefail
args=()
for a in "$@"; do args+=("$(realpath "$a")"); done
cd "$(dirname "${BASH_SOURCE[0]}")/.."
tidy=$(command -v clang-tidy-14 || command -v clang-tidy || true)
[[ -n "$tidy" ]] || { echo "tidy: clang-tidy not found (Debian package clang-tidy)" >&2; exit 1; }
[[ -f build/release/compile_commands.json ]] || { echo "tidy: configure the release preset first" >&2; exit 1; }
if ((${#args[@]})); then files=("${args[@]}"); else mapfile -t files < <(git ls-files 'core/*.cc'); fi
printf '%s\n' "${files[@]}" | xargs -P "$(nproc)" -n 4 "$tidy" -p build/release --quiet
