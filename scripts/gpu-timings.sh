#!/usr/bin/env bash
# GPU timings of aresky's real-time path, in one run of a few minutes, for
# the day a real GPU is available (issue 10): the frame at 1920×1080 and
# 3840×2160 and its parts from GPU timestamps (terrain raster, atmosphere
# pass, tone map), the pass's share of the frame, the τ-change latency
# (the GPU order chain for a new dust load), the GPU precompute benchmarks
# and the view's frame benchmark. Headless: no display needed.
set -euo pipefail
cd "$(dirname "$0")/.."
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv 2>/dev/null || true
cargo build --release -q -p aresky-pipeline --example frame_timings
./target/release/examples/frame_timings --sizes 1280x720,1920x1080,3840x2160 --frames 30
cargo bench -q -p aresky-pipeline --bench frame -- --noplot 2>&1 | grep -E 'time:|view/' || true
cargo bench -q -p aresky-gpu --bench gpu -- --noplot 2>&1 | grep -E 'time:|gpu/' || true
