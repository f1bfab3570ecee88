#!/usr/bin/env bash
# Runs AFL++ on one target for a while: fuzz/run.sh TARGET [SECONDS]
# (default 600). Needs cargo-afl (`cargo install cargo-afl`, which builds
# AFL++ for this toolchain). Findings land in fuzz/out/TARGET/default/
# {crashes,hangs}; fuzzer_stats there has the executions and coverage.
set -euo pipefail
cd "$(dirname "$0")"
target=${1:?usage: fuzz/run.sh TARGET [SECONDS]}
seconds=${2:-600}
export CARGO_TARGET_DIR=../target/afl   # instrumented builds apart from the normal ones
cargo afl build --release --features afl --bin "$target"
# No CPU-frequency or core-pattern tuning on shared machines; no UI in logs.
export AFL_SKIP_CPUFREQ=1 AFL_I_DONT_CARE_ABOUT_MISSING_CRASHES=1 AFL_NO_UI=1
# An input taking over 10 s is a hang; a fresh out/ each run.
rm -rf "out/$target"
mkdir -p out
cargo afl fuzz -i "seeds/$target" -o "out/$target" -t 10000 -m none -V "$seconds" \
    "$CARGO_TARGET_DIR/release/$target"
grep -E "execs_done|execs_per_sec|corpus_count|bitmap_cvg|saved_crashes|saved_hangs|run_time" \
    "out/$target/default/fuzzer_stats"
