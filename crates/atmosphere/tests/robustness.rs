//! Bad input never panics: mangled atmosphere files and table files give
//! errors (property tests).

use aresky_atmosphere::io::npy::{decode_f32, encode_f32};
use aresky_atmosphere::params::file::{parse_atmosphere_toml, to_toml_string};
use aresky_atmosphere::params::presets::preset;
use proptest::prelude::*;
use std::path::Path;

fn earth_toml() -> String {
    to_toml_string(&preset("earth").unwrap())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn mangled_atmosphere_files_never_panic(cut in 0usize..2000, insert in "[ -~]{0,12}", at in 0usize..2000) {
        let text = earth_toml();
        let mut s: String = text.chars().take(cut.min(text.len())).collect();
        let rest: String = text.chars().skip(cut.min(text.len())).collect();
        let at = at.min(s.len());
        s.insert_str(at, &insert);
        s.push_str(&rest);
        // Ok or a named error, never a panic.
        if let Err(e) = parse_atmosphere_toml(&s, "mangled.toml") {
            prop_assert!(e.to_string().starts_with("mangled.toml"));
        }
    }

    #[test]
    fn numbers_replaced_by_anything_give_errors_not_panics(value in prop_oneof![
        Just("nan".to_string()), Just("-inf".to_string()), Just("1e309".to_string()),
        Just("-1.0".to_string()), Just("0.0".to_string()), Just("\"x\"".to_string()),
        Just("[]".to_string()), any::<f64>().prop_map(|x| format!("{x:e}")),
    ], which in 0usize..40) {
        let text = earth_toml();
        // Replace the which-th number in the file.
        let mut count = 0;
        let mut out = String::new();
        let mut chars = text.chars().peekable();
        while let Some(c) = chars.next() {
            let starts_number = (c.is_ascii_digit() || c == '-') && !out.ends_with(|p: char| p.is_ascii_alphanumeric() || p == '_' || p == '.');
            if starts_number {
                let mut num = c.to_string();
                while let Some(&n) = chars.peek() {
                    if n.is_ascii_alphanumeric() || n == '.' || n == '-' || n == '+' { num.push(n); chars.next(); } else { break; }
                }
                out.push_str(if count == which { &value } else { &num });
                count += 1;
            } else {
                out.push(c);
            }
        }
        let _ = parse_atmosphere_toml(&out, "edited.toml");
    }

    #[test]
    fn damaged_npy_files_never_panic(flip in 0usize..400, byte in any::<u8>(), cut in 0usize..400) {
        let data: Vec<f32> = (0..64).map(|i| i as f32).collect();
        let mut bytes = encode_f32(&[4, 4, 4], &data);
        let i = flip % bytes.len();
        bytes[i] = byte;
        bytes.truncate(cut.max(1).min(bytes.len()));
        let _ = decode_f32(&bytes, Path::new("x.npy"));
    }
}
