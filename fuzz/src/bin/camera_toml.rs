//! AFL++ target: `aresky_fuzz::targets::camera_toml` (see fuzz/README.md).
fn main() {
    afl::fuzz!(|data: &[u8]| aresky_fuzz::targets::camera_toml(data));
}
