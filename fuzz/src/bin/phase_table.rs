//! AFL++ target: `aresky_fuzz::targets::phase_table` (see fuzz/README.md).
fn main() {
    afl::fuzz!(|data: &[u8]| aresky_fuzz::targets::phase_table(data));
}
