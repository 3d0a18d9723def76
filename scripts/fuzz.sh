#!/usr/bin/env bash
# Fuzzes every loader of arlight with libFuzzer (clang, ASan + UBSan; the targets are in fuzz/).
#
#   scripts/fuzz.sh [SECONDS | --runs N] [TARGET...]
#
# Builds the "fuzz" preset and runs each target (all of them when none is named: image obj gltf glb scene
# calibration response arcore directions), nproc at a time, printing the executions each reached.
# - SECONDS (default 600): fuzz each target that long from its seeds and its working corpus
#   (build/fuzz/corpus/<target>, kept between runs). A long run is for example `scripts/fuzz.sh 3600`.
# - --runs N: the test command's mode. Replay every seed, then N mutations from a fixed random seed and an
#   empty working corpus: bounded by count, not by the machine's speed or a corpus left by earlier runs.
# Seeds are in fuzz/seeds/<target>: the shipped test data and every past finding, kept once fixed.
# A finding (crash, sanitizer report, an exception other than arlight::Error, a run over 10 s, over 2 GB)
# is written to build/fuzz/findings/<target>-*; the script then exits 1. To reproduce one:
#   build/fuzz/fuzz/fuzz_<target> build/fuzz/findings/<target>-crash-...
# Fix it, copy the input into fuzz/seeds/<target>/ under a name that says what it was, and run again.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=600 runs=""
if [ "${1:-}" = "--runs" ]; then
    runs=${2:?--runs needs a count}
    shift 2
elif [ $# -gt 0 ] && [[ $1 =~ ^[0-9]+$ ]]; then
    seconds=$1
    shift
fi
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(image obj gltf glb scene calibration response arcore directions)

cmake --preset fuzz >/dev/null
cmake --build --preset fuzz --target fuzzers -j "$(nproc)"

bin=build/fuzz/fuzz
findings=build/fuzz/findings
log=build/fuzz/logs
mkdir -p "$findings"
rm -rf "$log" && mkdir -p "$log"

run_target() {
    local t=$1 corpus budget
    if [ -n "$runs" ]; then
        corpus=$(mktemp -d)
        budget=(-runs="$runs" -seed=1)
    else
        corpus=build/fuzz/corpus/$t
        mkdir -p "$corpus"
        budget=(-max_total_time="$seconds")
    fi
    ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 UBSAN_OPTIONS=print_stacktrace=1 \
        "$bin/fuzz_$t" "${budget[@]}" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048 \
        -print_final_stats=1 -artifact_prefix="$findings/$t-" "$corpus" "fuzz/seeds/$t" >"$log/$t.log" 2>&1
    local rc=$?
    [ -z "$runs" ] || rm -rf "$corpus"
    return $rc
}

pids=()
status=0
for t in "${targets[@]}"; do
    [ -x "$bin/fuzz_$t" ] || { echo "fuzz.sh: no target '$t' ($bin/fuzz_$t)" >&2; exit 2; }
    run_target "$t" &
    pids+=("$!:$t")
    while [ "$(jobs -rp | wc -l)" -ge "$(nproc)" ]; do sleep 1; done
done
for entry in "${pids[@]}"; do
    pid=${entry%%:*} t=${entry#*:}
    if wait "$pid"; then
        execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log/$t.log" | tail -1)
        secs=$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$log/$t.log" | tail -1)
        cov=$(grep -o 'cov: [0-9]*' "$log/$t.log" | tail -1 || true)
        printf 'fuzz %-12s %10s executions in %ss, %s\n' "$t" "${execs:-?}" "${secs:-?}" "${cov:-}"
    else
        status=1
        echo "fuzz $t: FINDING (log: $log/$t.log)" >&2
        grep -E "^==[0-9]+==ERROR|SUMMARY|runtime error|terminate called|what\(\)|Test unit written" "$log/$t.log" \
            | head -8 >&2 || tail -20 "$log/$t.log" >&2
    fi
done
exit $status
