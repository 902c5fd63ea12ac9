#!/usr/bin/env bash
# Every C++ file git tracks or would add (untracked, not ignored) against .clang-format
# (clang-format 14, Debian's clang-format package): lists the files that differ and exits 1;
# `scripts/format_check.sh --fix` rewrites them.
set -euo pipefail
cd "$(dirname "$0")/.."
fmt=$(command -v clang-format-14 || command -v clang-format || true)
if [ -z "$fmt" ]; then
  echo "format_check: clang-format not found (apt-get install clang-format)" >&2
  exit 2
fi
mapfile -d '' files < <(git ls-files -z --cached --others --exclude-standard -- '*.cpp' '*.hpp' '*.inc' '*.h')
if [ "${1:-}" = "--fix" ]; then
  printf '%s\0' "${files[@]}" | xargs -0 -n 50 "$fmt" -i
  exit 0
fi
bad=0
for f in "${files[@]}"; do
  if ! "$fmt" --dry-run --Werror "$f" >/dev/null 2>&1; then
    echo "format_check: $f differs from .clang-format (scripts/format_check.sh --fix)"
    bad=1
  fi
done
[ "$bad" = 0 ] && echo "format_check: ${#files[@]} files formatted"
exit "$bad"
