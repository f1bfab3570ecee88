//! AFL++ target: `aresky_fuzz::targets::query_line` (see fuzz/README.md).
fn main() {
    afl::fuzz!(|data: &[u8]| aresky_fuzz::targets::query_line(data));
}
