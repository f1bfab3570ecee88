//! Helpers shared by the end-to-end tests.

use std::io::{BufRead, BufReader, Write};
use std::process::{Command, Stdio};

/// Runs a JSON-Lines command (`aresky query`, `aresky truth`) one line at a
/// time: each line is written and flushed, and its answer read, before the
/// next, as a client that waits for each answer does (a server that does
/// not flush deadlocks here). Returns the answers and the exit code.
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
