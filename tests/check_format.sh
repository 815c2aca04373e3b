#!/usr/bin/env bash
# ctest `clang_format` (label style): every tracked *.cc / *.h must be formatted as the root
# .clang-format says. Fails naming each file that differs and the command that fixes it; exits 77
# (ctest's SKIP_RETURN_CODE) only when clang-format is not installed.
#   usage: tests/check_format.sh SOURCE_ROOT [CLANG_FORMAT]
set -uo pipefail
root=${1:?usage: check_format.sh SOURCE_ROOT [CLANG_FORMAT]}
tool=${2:-}
if [ -z "$tool" ] || ! command -v "$tool" >/dev/null 2>&1; then
  tool=$(command -v clang-format || command -v clang-format-14 || true)
fi
if [ -z "$tool" ]; then
  echo "clang_format: SKIPPED: clang-format is not installed (deploy/setup.sh installs it)"
  exit 77
fi
cd "$root" || exit 1
if ! files=$(git ls-files -- '*.cc' '*.h'); then
  echo "clang_format: '$root' is not a git work tree: cannot list the tracked sources" >&2
  exit 1
fi
if [ -z "$files" ]; then
  echo "clang_format: git ls-files found no *.cc / *.h under '$root'" >&2
  exit 1
fi
# One clang-format process for all files (one per file costs minutes on a loaded machine); each
# difference is reported as "FILE:LINE:COL: error: code should be clang-formatted".
out=$(xargs -d '\n' "$tool" --dry-run -Werror --style=file <<<"$files" 2>&1)
status=$?
mapfile -t bad < <(sed -n 's/^\([^:]*\):[0-9]*:[0-9]*: error: code should be clang-formatted.*/\1/p' \
  <<<"$out" | sort -u)
if [ $status -ne 0 ] && [ ${#bad[@]} -eq 0 ]; then
  echo "clang_format: $tool failed:" >&2
  echo "$out" >&2
  exit 1
fi
count=$(wc -l <<<"$files")
if [ ${#bad[@]} -ne 0 ]; then
  echo "clang_format: ${#bad[@]} of $count files differ from .clang-format ($("$tool" --version)):"
  printf '  %s\n' "${bad[@]}"
  echo "fix with: clang-format -i ${bad[*]}"
  exit 1
fi
echo "clang_format: all $count tracked *.cc / *.h files pass ($tool)"
