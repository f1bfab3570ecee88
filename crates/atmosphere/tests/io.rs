//! Table files, `.npy` encoding and the cache.

use aresky_atmosphere::io::cache::{load_or_compute_in, CacheOutcome};
use aresky_atmosphere::io::npy::{decode_f32, encode_f32};
use aresky_atmosphere::io::table_files::{read_manifest, read_tables, write_tables};
use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::precompute::{precompute, PrecomputeSettings};
use aresky_atmosphere::tables::TableResolution;
use std::path::Path;

fn settings() -> PrecomputeSettings {
    PrecomputeSettings {
        resolution: TableResolution::small(),
        ..PrecomputeSettings::with_orders(2)
    }
}

#[test]
fn npy_round_trip_with_aligned_header() {
    let data: Vec<f32> = (0..24).map(|i| i as f32 * 0.5 - 3.0).collect();
    let bytes = encode_f32(&[2, 3, 4], &data);
    assert_eq!(&bytes[..6], b"\x93NUMPY");
    let header_len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    assert_eq!((10 + header_len) % 64, 0, "header must be 64-byte aligned");
    let header = std::str::from_utf8(&bytes[10..10 + header_len]).unwrap();
    assert!(header.contains("'shape': (2, 3, 4)") && header.ends_with('\n'));
    let (shape, back) = decode_f32(&bytes, Path::new("x.npy")).unwrap();
    assert_eq!(shape, vec![2, 3, 4]);
    assert_eq!(back, data);
    // 1D shapes carry the trailing comma of a Python tuple.
    let one = encode_f32(&[3], &[1.0, 2.0, 3.0]);
    assert!(one.windows(4).any(|w| w == b"(3,)"));
}

#[test]
fn npy_decoder_rejects_damage() {
    let bytes = encode_f32(&[4], &[1.0, 2.0, 3.0, 4.0]);
    let p = Path::new("t.npy");
    assert!(decode_f32(&bytes[..bytes.len() - 1], p)
        .unwrap_err()
        .to_string()
        .contains("t.npy"));
    assert!(decode_f32(b"NOTNUMPY..", p).is_err());
    let mut wrong_dtype = bytes.clone();
    let at = wrong_dtype.windows(3).position(|w| w == b"<f4").unwrap();
    wrong_dtype[at + 2] = b'8';
    assert!(decode_f32(&wrong_dtype, p)
        .unwrap_err()
        .to_string()
        .contains("float32"));
    // A shape whose size wraps around to the body's (2^64 + 4 values)
    // was once accepted (found by fuzzing).
    let header = "{'descr': '<f4', 'fortran_order': False, 'shape': (4611686018427387905, 4), }";
    let header = format!("{header:<117}\n");
    let mut wrapped = b"\x93NUMPY\x01\x00".to_vec();
    wrapped.extend_from_slice(&(header.len() as u16).to_le_bytes());
    wrapped.extend_from_slice(header.as_bytes());
    wrapped.extend_from_slice(&[0u8; 16]);
    assert!(decode_f32(&wrapped, p)
        .unwrap_err()
        .to_string()
        .contains("overflows"));
}

#[test]
fn table_folder_round_trip_and_damage() {
    let p = preset("mars-collienne").unwrap();
    let s = settings();
    // With the multiple-scattering pair: every file a folder may hold.
    let tables = aresky_atmosphere::precompute::multiple::with_multiple_scattering(
        &p,
        precompute(&p, &s, &|_| {}).unwrap(),
        &s,
    )
    .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let m = write_tables(dir.path(), &p, &s, &tables).unwrap();
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert!(
        names.iter().all(|n| !n.contains(".tmp")),
        "temporary files left: {names:?}"
    );
    assert_eq!(names.len(), 9, "{names:?}");
    // The files `precompute` checks against its inputs before writing.
    let mut sorted = names.clone();
    sorted.sort();
    let mut listed = aresky_atmosphere::io::table_files::TABLE_FOLDER_FILES.to_vec();
    listed.sort();
    assert_eq!(sorted, listed);
    assert_eq!(read_manifest(dir.path()).unwrap(), m);
    assert_eq!(m.tables["scattering"].shape, vec![16, 64, 16, 8, 3]);
    assert_eq!(read_tables(dir.path(), &p, &s).unwrap(), tables);

    // A manifest claiming an absurd shape for the Mie quotient's shape: an
    // error naming it, before anything is sized by the claim.
    let manifest = dir.path().join("manifest.json");
    let text = std::fs::read_to_string(&manifest).unwrap();
    let mut json: serde_json::Value = serde_json::from_str(&text).unwrap();
    json["tables"]["mie_quotient_shape"]["shape"] = serde_json::json!([1u64 << 62, 3]);
    std::fs::write(&manifest, json.to_string()).unwrap();
    let e = read_tables(dir.path(), &p, &s).unwrap_err().to_string();
    assert!(e.contains("mie_quotient_shape"), "{e}");
    std::fs::write(&manifest, text).unwrap();

    // Other parameters: stale.
    let mut other = p.clone();
    other.ground_albedo *= 0.5;
    let e = read_tables(dir.path(), &other, &s).unwrap_err().to_string();
    assert!(e.contains("other parameters"), "{e}");
    // One flipped byte: corrupt.
    let file = dir.path().join("scattering.npy");
    let mut bytes = std::fs::read(&file).unwrap();
    let n = bytes.len();
    bytes[n - 7] ^= 0x40;
    std::fs::write(&file, bytes).unwrap();
    let e = read_tables(dir.path(), &p, &s).unwrap_err().to_string();
    assert!(
        e.contains("scattering.npy") && e.contains("checksum"),
        "{e}"
    );
}

#[test]
fn cache_loads_what_it_stored_and_recomputes_damage() {
    let p = preset("mars-collienne").unwrap();
    let s = settings();
    let root = tempfile::tempdir().unwrap();
    let quiet = |_| {};
    let (a, first) = load_or_compute_in(root.path(), &p, &s, true, &quiet).unwrap();
    assert!(
        matches!(first, CacheOutcome::Computed { ref reason } if reason == "not in cache"),
        "{first:?}"
    );
    let (b, second) = load_or_compute_in(root.path(), &p, &s, true, &quiet).unwrap();
    assert_eq!(second, CacheOutcome::Loaded);
    assert_eq!(a, b);
    // Corrupt the entry: detected, recomputed, replaced.
    let entry = std::fs::read_dir(root.path())
        .unwrap()
        .next()
        .unwrap()
        .unwrap()
        .path();
    std::fs::write(entry.join("irradiance.npy"), b"garbage").unwrap();
    let (c, third) = load_or_compute_in(root.path(), &p, &s, true, &quiet).unwrap();
    assert!(
        matches!(third, CacheOutcome::Computed { ref reason } if reason.contains("rejected")),
        "{third:?}"
    );
    assert_eq!(c, a);
    let (_, fourth) = load_or_compute_in(root.path(), &p, &s, true, &quiet).unwrap();
    assert_eq!(fourth, CacheOutcome::Loaded);
    // --no-cache recomputes.
    let (_, fifth) = load_or_compute_in(root.path(), &p, &s, false, &quiet).unwrap();
    assert!(matches!(fifth, CacheOutcome::Computed { .. }));
    // A different setting is a different entry.
    let (_, sixth) = load_or_compute_in(
        root.path(),
        &p,
        &PrecomputeSettings {
            scattering_orders: 1,
            ..s
        },
        true,
        &quiet,
    )
    .unwrap();
    assert!(matches!(sixth, CacheOutcome::Computed { .. }));
}

#[test]
fn precomputation_refuses_invalid_input_before_working() {
    let mut p = preset("earth").unwrap();
    p.top_radius_m = p.bottom_radius_m;
    let e = precompute(&p, &settings(), &|_| {})
        .unwrap_err()
        .to_string();
    assert!(e.contains("top_radius"), "{e}");
    let mut p = preset("earth").unwrap();
    p.ground_albedo.y = f64::NAN;
    assert!(precompute(&p, &settings(), &|_| {})
        .unwrap_err()
        .to_string()
        .contains("ground_albedo"));
}
