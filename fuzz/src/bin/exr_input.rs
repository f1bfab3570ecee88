//! AFL++ target: `aresky_fuzz::targets::exr_input` (see fuzz/README.md).
fn main() {
    afl::fuzz!(|data: &[u8]| aresky_fuzz::targets::exr_input(data));
}
