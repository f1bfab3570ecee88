#!/usr/bin/env bash
# Regenerates the README's images (docs/images/*.png) at 960×540 on the
# CPU path: every built-in scene, from its own atmosphere (15 wavelengths
# where it has a spectral form), tables from the cache or computed.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --bin aresky
for scene in mars-noon mars-sunset mars-orbit earth-noon earth-sunset earth-orbit \
    mars-sunset-gale-sol956 mars-noon-jezero mars-dust-storm \
    mars-mount-sharp mars-pathfinder-sol24 mars-dayside-orbit; do
    start=$(date +%s.%N)
    ./target/release/aresky render "$scene" -o "docs/images/$scene.png" \
        --width 960 --height 540 --device cpu
    echo "$scene: $(echo "$(date +%s.%N) - $start" | bc) s"
done
