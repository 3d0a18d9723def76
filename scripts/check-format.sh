#!/usr/bin/env bash
# Fails when a C++ file of the tree differs from what clang-format (.clang-format, Debian's clang-format)
# makes of it; `scripts/check-format.sh --fix` formats them in place.
set -euo pipefail
cd "$(dirname "$0")/.."
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    mapfile -t files < <(git ls-files --cached --others --exclude-standard -- '*.cpp' '*.h' | while read -r f; do [ -f "$f" ] && echo "$f"; done)
else
    mapfile -t files < <(find libs tools bench examples -name '*.cpp' -o -name '*.h' 2>/dev/null | sort)
fi
if [ "${1:-}" = "--fix" ]; then
    clang-format -i "${files[@]}"
    exit 0
fi
if ! clang-format --dry-run --Werror "${files[@]}" 2>/tmp/arlight-format.$$; then
    grep -oE '^[^ :]+:[0-9]+:[0-9]+: error' /tmp/arlight-format.$$ | cut -d: -f1,2 | head -20 | sed 's/^/arlight: not formatted: /'
    echo "arlight: $(grep -cE '^[^ :]+:[0-9]+:[0-9]+: error' /tmp/arlight-format.$$) places differ from clang-format; run scripts/check-format.sh --fix"
    rm -f /tmp/arlight-format.$$
    exit 1
fi
rm -f /tmp/arlight-format.$$
echo "arlight: ${#files[@]} C++ files formatted"
