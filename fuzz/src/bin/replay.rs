//! Replays inputs through a target without AFL: `cargo run --release -p
//! aresky-fuzz --bin replay -- TARGET FILE…` (e.g. a crash AFL++ saved).
//! Prints each file's outcome; exits non-zero if any panicked.

fn main() -> std::process::ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some((target, files)) = args.split_first() else {
        eprintln!(
            "usage: replay TARGET FILE…  (targets: {})",
            aresky_fuzz::targets::NAMES.join(", ")
        );
        return std::process::ExitCode::from(2);
    };
    let mut failed = 0;
    for f in files {
        let data = match std::fs::read(f) {
            Ok(d) => d,
            Err(e) => {
                eprintln!("{f}: {e}");
                failed += 1;
                continue;
            }
        };
        let started = std::time::Instant::now();
        let ok = std::panic::catch_unwind(|| aresky_fuzz::targets::run(target, &data)).is_ok();
        println!(
            "{f}: {} in {:.3} s",
            if ok { "ok" } else { "PANIC" },
            started.elapsed().as_secs_f64()
        );
        failed += !ok as usize;
    }
    if failed > 0 {
        std::process::ExitCode::FAILURE
    } else {
        std::process::ExitCode::SUCCESS
    }
}
