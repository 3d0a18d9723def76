#!/usr/bin/env bash
# Fuzzes every loader of arlight with libFuzzer (clang, ASan + UBSan; the targets are in fuzz/).
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]
#
# Builds the "fuzz" preset, runs each target (all of them when none is named: image obj gltf glb scene
# calibration response arcore directions) for SECONDS (default 600), nproc at a time, and prints the
# executions each reached. The test command runs it with a short budget; a long run is for example
#   scripts/fuzz.sh 3600
# Each target first replays its seeds (fuzz/seeds/<target>: the shipped test data and every past finding,
# kept once fixed), then mutates from its working corpus (build/fuzz/corpus/<target>, kept between runs).
# A finding (crash, sanitizer report, an exception other than arlight::Error, a run over 10 s, over 2 GB)
# is written to build/fuzz/findings/<target>-*; the script then exits 1. To reproduce one:
#   build/fuzz/fuzz/fuzz_<target> build/fuzz/findings/<target>-crash-...
# Fix it, copy the input into fuzz/seeds/<target>/ under a name that says what it was, and run again.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(image obj gltf glb scene calibration response arcore directions)

cmake --preset fuzz >/dev/null
cmake --build --preset fuzz --target fuzzers -j "$(nproc)"

bin=build/fuzz/fuzz
findings=build/fuzz/findings
mkdir -p "$findings"
log=build/fuzz/logs
rm -rf "$log" && mkdir -p "$log"

run_target() {
    local t=$1 corpus=build/fuzz/corpus/$1
    mkdir -p "$corpus"
    # Leaks are findings too; OpenCV's and OpenEXR's process-wide caches are not leaks of a run.
    ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 UBSAN_OPTIONS=print_stacktrace=1 \
        "$bin/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048 \
        -print_final_stats=1 -artifact_prefix="$findings/$t-" "$corpus" "fuzz/seeds/$t" >"$log/$t.log" 2>&1
}

pids=()
status=0
for t in "${targets[@]}"; do
    [ -x "$bin/fuzz_$t" ] || { echo "fuzz.sh: no target '$t' (build/fuzz/fuzz/fuzz_$t)" >&2; exit 2; }
    run_target "$t" &
    pids+=("$!:$t")
    # At most nproc targets at once.
    while [ "$(jobs -rp | wc -l)" -ge "$(nproc)" ]; do sleep 1; done
done
for entry in "${pids[@]}"; do
    pid=${entry%%:*} t=${entry#*:}
    if wait "$pid"; then
        runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log/$t.log" | tail -1)
        cov=$(grep -o 'cov: [0-9]*' "$log/$t.log" | tail -1)
        printf 'fuzz %-12s %10s executions in %ss, %s\n' "$t" "${runs:-?}" "$seconds" "${cov:-}"
    else
        status=1
        echo "fuzz $t: FINDING (log: $log/$t.log)" >&2
        grep -E "^==[0-9]+==ERROR|SUMMARY|runtime error|terminate called|uncaught|Test unit written" "$log/$t.log" \
            | head -8 >&2 || tail -20 "$log/$t.log" >&2
    fi
done
exit $status
