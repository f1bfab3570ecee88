//! AFL++ target: `aresky_fuzz::targets::composite_inputs` (see fuzz/README.md).
fn main() {
    // No abort hook: a panic the target catches (the EXR decoder's) is its
    // error; one that escapes still aborts, which AFL++ records.
    afl::fuzz_nohook!(|data: &[u8]| aresky_fuzz::targets::composite_inputs(data));
}
