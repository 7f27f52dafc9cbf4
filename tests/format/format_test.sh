#!/usr/bin/env bash
# usage: format_test.sh CLANG_FORMAT SOURCE_DIR
# Fails, naming each file, when a C++ file of the tree is not as CLANG_FORMAT would write it.
set -euo pipefail
clang_format=$1 source=$2
cd "$source"
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files -- '*.cpp' '*.hpp' '*.h' '*.hpp.in')
else
  mapfile -t files < <(find apps framework plugins sdk tests -name '*.cpp' -o -name '*.hpp' -o -name '*.h' -o -name '*.hpp.in')
fi
((${#files[@]} > 100)) || { echo "FAIL: only ${#files[@]} C++ files found under $source" >&2; exit 1; }
# One process for all: its diagnostics name each file and line (file:line:col: error: ...).
if ! report=$("$clang_format" --dry-run --Werror "${files[@]}" 2>&1); then
  grep -o '^[^:]*:[0-9]*:[0-9]*: error' <<<"$report" | cut -d: -f1 | sort -u | sed 's/^/not formatted: /' >&2
  echo "fix with: $clang_format -i <file>  (or git clang-format for staged changes)" >&2
  exit 1
fi
echo "ok: ${#files[@]} files formatted"
