//! `aresky truth` end to end: the query lines, answered one at a time, with
//! standard errors and orders; bad lines get errors and the stream goes on.

mod common;

use common::answer_one_at_a_time;
use std::process::{Command, Stdio};

#[test]
fn truth_answers_query_lines_with_errors_and_orders() {
    let r = 3389502.0;
    let lines = [
        format!(r#"{{"id":"a","kind":"sky","camera":[0,0,{r}],"view":[1,0,1],"sun":[0,0.5,1]}}"#),
        r#"{"id":"b","kind":"solar_radiance"}"#.to_string(),
        format!(
            r#"{{"id":"c","kind":"irradiance","point":[0,0,{r}],"normal":[0,0,1],"sun":[0,0.5,1]}}"#
        ),
        format!(r#"{{"id":"d","kind":"transmittance","from":[0,0,{r}],"to":[0,0,9e6]}}"#),
    ]
    .map(String::into_bytes);
    let (answers, code) = answer_one_at_a_time(
        Command::new(env!("CARGO_BIN_EXE_aresky"))
            .args([
                "truth",
                "--atmosphere",
                "mars-collienne",
                "--rel-error",
                "0.02",
            ])
            .args(["--seed", "3"]),
        &lines,
    );
    assert_eq!(code, Some(1), "one line failed");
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
