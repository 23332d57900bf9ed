#!/bin/bash
# Every C++ file of the repository against .clang-format (the house style): lists the files
# that differ and exits 1, or says how many it checked. `tools/check_format.sh --fix`
# formats them in place (make format). Run from anywhere; the files are git's, or every
# C++ file under the tree when it is not a git checkout.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
if ! command -v clang-format > /dev/null; then
  echo "check_format: clang-format is not installed (toolchain/deps.sh installs it)" >&2
  exit 2
fi
if git rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  mapfile -d '' files < <(git ls-files -z '*.cpp' '*.hpp' '*.h')
else
  mapfile -d '' files < <(find . -path ./build -prune -o \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' \) -print0)
fi
if [[ ${1:-} == --fix ]]; then
  clang-format -i "${files[@]}"
  echo "check_format: formatted ${#files[@]} files"
  exit 0
fi
bad=()
for f in "${files[@]}"; do
  clang-format --dry-run --Werror "$f" > /dev/null 2>&1 || bad+=("$f")
done
if (( ${#bad[@]} > 0 )); then
  printf 'check_format: %d of %d files are not formatted (make format fixes them):\n' "${#bad[@]}" "${#files[@]}"
  printf '  %s\n' "${bad[@]}"
  exit 1
fi
echo "check_format: ${#files[@]} files follow .clang-format ($(clang-format --version | grep -o 'version [0-9.]*'))"
