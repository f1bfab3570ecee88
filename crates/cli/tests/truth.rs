//! `aresky truth` end to end: the query lines, answered one at a time, with
//! standard errors and orders; bad lines get errors and the stream goes on.

use serde_json::Value;
use std::io::{BufRead, BufReader, Write};
use std::process::{Command, Stdio};

#[test]
fn truth_answers_query_lines_with_errors_and_orders() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_aresky"))
        .args([
            "truth",
            "--atmosphere",
            "mars-collienne",
            "--rel-error",
            "0.02",
        ])
        .args(["--seed", "3"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let mut stdout = BufReader::new(child.stdout.take().unwrap());
    let r = 3389502.0;
    let lines = [
        format!(r#"{{"id":"a","kind":"sky","camera":[0,0,{r}],"view":[1,0,1],"sun":[0,0.5,1]}}"#),
        r#"{"id":"b","kind":"solar_radiance"}"#.to_string(),
        format!(
            r#"{{"id":"c","kind":"irradiance","point":[0,0,{r}],"normal":[0,0,1],"sun":[0,0.5,1]}}"#
        ),
        format!(r#"{{"id":"d","kind":"transmittance","from":[0,0,{r}],"to":[0,0,9e6]}}"#),
    ];
    let mut answers = Vec::new();
    for l in &lines {
        writeln!(stdin, "{l}").unwrap();
        stdin.flush().unwrap();
        let mut a = String::new();
        stdout.read_line(&mut a).unwrap();
        answers.push(serde_json::from_str::<Value>(&a).unwrap());
    }
    drop(stdin);
    assert_eq!(child.wait().unwrap().code(), Some(1), "one line failed");
    let sky = &answers[0];
    assert_eq!(sky["id"], "a");
    let radiance = sky["radiance"].as_array().unwrap();
    let se = sky["standard_error"].as_array().unwrap();
    for c in 0..3 {
        let (l, s) = (radiance[c].as_f64().unwrap(), se[c].as_f64().unwrap());
        assert!(l > 0.0 && s > 0.0 && s <= 0.021 * l, "{sky}");
    }
    assert_eq!(sky["orders"].as_array().unwrap().len(), 10);
    assert!(sky["paths"].as_u64().unwrap() >= 4096);
    assert!(answers[1]["error"]
        .as_str()
        .unwrap()
        .contains("unknown kind"));
    assert!(answers[2]["sky"][0].as_f64().unwrap() > 0.0);
    assert!(answers[2]["sun"][0].as_f64().unwrap() > 0.0);
    let t = answers[3]["transmittance"][2].as_f64().unwrap();
    assert!(t > 0.5 && t < 1.0, "{}", answers[3]);
}

#[test]
fn truth_refuses_bad_settings() {
    for (arg, key) in [
        ("--rel-error=0", "--rel-error"),
        ("--rel-error=nan", "--rel-error"),
        ("--max-seconds=-1", "--max-seconds"),
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_aresky"))
            .args(["truth", "--atmosphere", "earth", arg])
            .stdin(Stdio::null())
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(1), "{arg}");
        assert!(String::from_utf8_lossy(&o.stderr).contains(key));
    }
}
