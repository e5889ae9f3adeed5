#!/usr/bin/env bash
# Applies .clang-format to every tracked C++ file.
#
#   cmake/format.sh                    reformat in place
#   cmake/format.sh --check [FILE...]  name the files (default: all) that differ from the format, exit 1 if any
set -euo pipefail
args=()
for a in "$@"; do [[ "$a" == --* ]] && args+=("$a") || args+=("$(realpath "$a")"); done
set -- "${args[@]+"${args[@]}"}"
cd "$(dirname "${BASH_SOURCE[0]}")/.."
clang_format=$(command -v clang-format-14 || command -v clang-format || true)
if [[ -z "$clang_format" ]]; then
  echo "format: clang-format not found (Debian package clang-format)" >&2
  exit 1
fi
check=false
if [[ "${1:-}" == "--check" ]]; then
  check=true
  shift
fi
if (($#)); then
  files=("$@")
else
  mapfile -t files < <(git ls-files '*.cc' '*.h' '*.cpp' '*.hpp')
fi
if $check; then
  bad=()
  for f in "${files[@]}"; do
    "$clang_format" --style=file:"$PWD/.clang-format" --dry-run -Werror "$f" >/dev/null 2>&1 || bad+=("$f")
  done
  if ((${#bad[@]})); then
    printf 'format: %s is not formatted (run cmake/format.sh)\n' "${bad[@]}" >&2
    exit 1
  fi
  echo "format: ${#files[@]} files formatted" >&2
else
  "$clang_format" -i "${files[@]}"
fi
