//! The firmware's serial lines are the documented protocol: the sketches' formatting headers
//! (`firmware/*/hc_line.h`, `tof_line.h`) are compiled on the host with the system C++ compiler, and
//! every line they print is parsed with `core`'s own serial parser and compared with the inputs it was
//! formatted from. (The sketches themselves are compiled for an Uno by `scripts/firmware.sh`.)
#![cfg(test)]
#![allow(
    clippy::let_underscore_must_use,
    reason = "the cleanup of test processes and files: its errors are not under test"
)]

use std::path::Path;
use std::process::Command;

use cobotsense_core::serial::{Line, parse_line};

#[test]
fn the_sketches_lines_parse_back_to_their_inputs() {
    let firmware = Path::new(env!("CARGO_MANIFEST_DIR")).join("../firmware");
    let out = std::env::temp_dir().join(format!("cobotsense-line-format-{}", std::process::id()));
    let compiled = Command::new("c++")
        .args(["-std=c++11", "-Wall", "-Wextra", "-Werror", "-o"])
        .arg(&out)
        .arg(firmware.join("test/line_format_test.cpp"))
        .status()
        .expect("a C++ compiler (c++, from Debian's g++)");
    assert!(
        compiled.success(),
        "the formatting headers must compile warning-free"
    );
    let run = Command::new(&out).output().unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let printed = String::from_utf8(run.stdout).unwrap();
    let (mut hc, mut tof) = (0, 0);
    for row in printed.lines() {
        let (inputs, line) = row.split_once('\t').unwrap();
        let numbers: Vec<u64> = inputs.split(' ').skip(1).map(|n| n.parse().unwrap()).collect();
        match (inputs.split(' ').next(), parse_line(line.as_bytes())) {
            (
                Some("HC"),
                Ok(Line::Hcsr04 {
                    seq,
                    t1_us,
                    t2_us,
                    temp_c,
                }),
            ) => {
                assert_eq!(u64::from(seq), numbers[0], "{line}");
                assert_eq!((t1_us, t2_us), (numbers[1] as f64, numbers[2] as f64), "{line}");
                assert_eq!(temp_c, None);
                hc += 1;
            }
            (
                Some("TOF"),
                Ok(Line::Tof {
                    seq,
                    times_us,
                    temp_c,
                }),
            ) => {
                assert_eq!(u64::from(seq), numbers[0], "{line}");
                for (got, ticks) in times_us.iter().zip(&numbers[1..]) {
                    // 16 ticks per µs, to the nearest hundredth.
                    let want = (*ticks as f64 / 16.0 * 100.0).round() / 100.0;
                    assert!((got - want).abs() < 1e-9, "{line}: {got} vs {want}");
                }
                assert_eq!(temp_c, None);
                tof += 1;
            }
            (kind, parsed) => panic!("{kind:?} line {line:?} did not parse as one: {parsed:?}"),
        }
    }
    assert_eq!((hc, tof), (5, 4));
    let _ = std::fs::remove_file(out);
}
