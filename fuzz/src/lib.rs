//! Fuzz targets for every parser of aresky and for the query stream.
//!
//! Each target takes arbitrary bytes and checks what must hold for any
//! input: no panic, no hang, and — where the input is accepted — finite
//! output and the format's own invariants (a parsed atmosphere writes back
//! to the same atmosphere; an accepted camera unprojects; an answer holds
//! no null). A violated invariant panics, which AFL++ records as a crash.
//!
//! The same targets run under AFL++ (`src/bin/`, see README.md) and, in the
//! test suite, under the seeded mutator of [`mutate`] from the seeds in
//! `seeds/`.

pub mod mutate;
pub mod targets;
