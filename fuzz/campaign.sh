#!/usr/bin/env bash
# A fuzzing campaign: each target named as TARGET=SECONDS, in turn, growing a working corpus under
# $WORK/corpus/TARGET from fuzz/seeds/TARGET and the committed corpus fuzz/corpus/TARGET.tar.gz (unpacked
# into $WORK/committed/TARGET; minimise the working corpus with `cargo fuzz cmin` and commit it with
# `fuzz/corpus.sh pack TARGET DIR`); the last status line of each run
# (executions, coverage, features, corpus) goes to $WORK/summary.txt. Crashes land in fuzz/artifacts/.
# Usage: fuzz/campaign.sh [-s none|address] TARGET=SECONDS ...   (from the repository root)
# NICE (default 10) is the fuzzer's niceness; CARGO_TARGET_DIR, when set, is cargo fuzz's --target-dir;
# RUNS, when set, also stops each target after that many executions.
set -u
sanitizer=none
if [ "${1:-}" = "-s" ]; then sanitizer=$2; shift 2; fi
WORK=${WORK:-/tmp/auv-fmu-fuzz}
mkdir -p "$WORK"
cd "$(dirname "$0")"
for spec in "$@"; do
    target=${spec%=*}
    seconds=${spec#*=}
    mkdir -p "$WORK/corpus/$target" "seeds/$target"
    rm -rf "$WORK/committed/$target"
    if [ -f "corpus/$target.tar.gz" ]; then
        ./corpus.sh unpack "$target" "$WORK/committed/$target"
    else
        mkdir -p "$WORK/committed/$target"
    fi
    log="$WORK/$target.$sanitizer.log"
    echo "== $target ($sanitizer, ${seconds}s) $(date -u +%H:%M:%S)" | tee -a "$WORK/summary.txt"
    RUSTC_BOOTSTRAP=1 nice -n "${NICE:-10}" cargo fuzz run -s "$sanitizer" -a "$target" \
        ${CARGO_TARGET_DIR:+--target-dir "$CARGO_TARGET_DIR"} \
        "$WORK/corpus/$target" "seeds/$target" "$WORK/committed/$target" -- \
        -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=16384 \
        ${RUNS:+-runs="$RUNS"} -print_final_stats=1 > "$log" 2>&1
    echo "exit $? $(grep -E '^#[0-9]+' "$log" | tail -1)" | tee -a "$WORK/summary.txt"
    grep -E 'stat::number_of_executed_units|stat::peak_rss_mb' "$log" | tee -a "$WORK/summary.txt"
done
