//! AFL++ target: `aresky_fuzz::targets::manifest_json` (see fuzz/README.md).
fn main() {
    afl::fuzz!(|data: &[u8]| aresky_fuzz::targets::manifest_json(data));
}
