//! Helpers shared by the end-to-end tests.

pub mod run;

use std::io::{BufRead, BufReader, Write};
use std::process::{Command, Stdio};

/// Runs a JSON-Lines command (`aresky query`, `aresky truth`) one line at a
/// time: each line is written and flushed, and its answer read, before the
/// next, as a client that waits for each answer does (a server that does
/// not flush deadlocks here). Returns the answers and the exit code.
#[allow(dead_code)] // not every test binary runs JSON-Lines commands
pub fn answer_one_at_a_time(
    command: &mut Command,
    lines: &[Vec<u8>],
) -> (Vec<serde_json::Value>, Option<i32>) {
    let mut child = command
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let mut stdout = BufReader::new(child.stdout.take().unwrap());
    let mut answers = Vec::new();
    for line in lines {
        stdin.write_all(line).unwrap();
        stdin.write_all(b"\n").unwrap();
        stdin.flush().unwrap();
        let mut answer = String::new();
        stdout.read_line(&mut answer).unwrap();
        answers.push(serde_json::from_str(&answer).unwrap());
    }
    drop(stdin);
    (answers, child.wait().unwrap().code())
}

/// An EXR's channels: (name, values), in the file's order.
pub type Channels = Vec<(String, Vec<f32>)>;

/// Every channel of the first layer of the EXR at `path`.
#[allow(dead_code)] // not every test binary reads EXRs
pub fn exr_channels(path: &std::path::Path) -> Channels {
    use exr::prelude::*;
    let img = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .first_valid_layer()
        .all_attributes()
        .from_file(path)
        .unwrap();
    img.layer_data
        .channel_data
        .list
        .iter()
        .map(|c| (c.name.to_string(), c.sample_data.values_as_f32().collect()))
        .collect()
}
