#!/usr/bin/env bash
# The settings reference in the docs is generated from the declarations: docs/scene-format.md holds
# `arlight settings`, docs/viewer.md `arlight settings --viewer`, between BEGIN/END GENERATED markers.
#   ARLIGHT_UPDATE_DOCS=1 ctest -R docs_tests    rewrites the blocks instead of comparing.
set -u
ARLIGHT=$1
DOCS=$2
OUT=$3
rm -rf "$OUT" && mkdir -p "$OUT"
failures=0

# check FILE ARGS...: the block after "<!-- BEGIN GENERATED: arlight settings ARGS -->" in FILE.
check() {
    local file=$1
    shift
    local marker="<!-- BEGIN GENERATED: arlight settings${*:+ $*} -->"
    if ! grep -qF -- "$marker" "$DOCS/$file"; then
        echo "FAIL $file: no '$marker' line"; failures=$((failures + 1)); return
    fi
    "$ARLIGHT" settings "$@" >"$OUT/generated.md"
    # The file with the block replaced by the command's output.
    awk -v marker="$marker" -v gen="$OUT/generated.md" '
        $0 == marker { print; while ((getline line < gen) > 0) print line; skip = 1; next }
        skip && /^<!-- END GENERATED -->$/ { skip = 0 }
        !skip { print }' "$DOCS/$file" >"$OUT/$file"
    if cmp -s "$OUT/$file" "$DOCS/$file"; then
        echo "ok   $file: the settings reference is current"
    elif [ "${ARLIGHT_UPDATE_DOCS:-0}" = 1 ]; then
        cp "$OUT/$file" "$DOCS/$file" && echo "updated $file"
    else
        echo "FAIL $file: the settings reference is out of date (ARLIGHT_UPDATE_DOCS=1 rewrites it):"
        diff "$DOCS/$file" "$OUT/$file" | head -20
        failures=$((failures + 1))
    fi
}

check scene-format.md
check viewer.md --viewer
if [ $failures -ne 0 ]; then echo "$failures docs test(s) failed"; exit 1; fi
echo "all docs tests passed"
