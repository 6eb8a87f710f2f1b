//! One serial line -> a typed reading, or a reason it is not one.
//!
//! `HC,<seq>,<t1_us>,<t2_us>[,<temp_c>]`, `TOF,<seq>,<t11>,...,<t33>[,<temp_c>]`, or one or two plain
//! distances in cm (`23.4`, `23.4,25.1`) from off-the-shelf sketches.

/// A parsed reading. Times in µs, temperatures in °C.
#[derive(Debug, Clone, PartialEq)]
pub enum Line {
    Hcsr04 {
        seq: u32,
        t1_us: f64,
        t2_us: f64,
        temp_c: Option<f64>,
    },
    Tof {
        seq: u32,
        times_us: [f64; 9],
        temp_c: Option<f64>,
    },
    PlainCm {
        d1_cm: f64,
        d2_cm: Option<f64>,
    },
}

/// Why a line is not a reading.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LineError {
    #[error("empty line")]
    Empty,
    #[error("line is not text (invalid UTF-8)")]
    NotText,
    #[error("unknown line format (expected HC,..., TOF,... or plain cm)")]
    UnknownFormat,
    #[error("{kind} line has {found} fields, expected {expected}")]
    FieldCount {
        kind: &'static str,
        found: usize,
        expected: &'static str,
    },
    #[error("field {index} {text:?}: {reason}")]
    Field {
        index: usize,
        text: String,
        reason: &'static str,
    },
}

impl LineError {
    /// Its stable code on the wire (a bad-line status's `code`).
    pub fn code(&self) -> &'static str {
        match self {
            LineError::Empty => "empty_line",
            LineError::NotText => "not_text",
            LineError::UnknownFormat => "unknown_format",
            LineError::FieldCount { .. } => "field_count",
            LineError::Field { .. } => "bad_field",
        }
    }
}

fn field_error(index: usize, text: &str, reason: &'static str) -> LineError {
    LineError::Field {
        index,
        text: text.chars().take(32).collect(),
        reason,
    }
}

fn number(index: usize, text: &str) -> Result<f64, LineError> {
    let value: f64 = text
        .trim()
        .parse()
        .map_err(|_| field_error(index, text, "not a number"))?;
    if !value.is_finite() {
        return Err(field_error(index, text, "not a finite number"));
    }
    Ok(value)
}

fn non_negative(index: usize, text: &str) -> Result<f64, LineError> {
    let value = number(index, text)?;
    if value < 0.0 {
        return Err(field_error(index, text, "negative"));
    }
    Ok(value)
}

fn sequence(index: usize, text: &str) -> Result<u32, LineError> {
    text.trim()
        .parse()
        .map_err(|_| field_error(index, text, "not a sequence number (0..4294967295)"))
}

fn temperature(index: usize, text: Option<&&str>) -> Result<Option<f64>, LineError> {
    let Some(text) = text else { return Ok(None) };
    let temp_c = number(index, text)?;
    if !(-60.0..=100.0).contains(&temp_c) {
        return Err(field_error(index, text, "temperature outside -60..100 °C"));
    }
    Ok(Some(temp_c))
}

/// Parses one line (line ending already removed).
pub fn parse_line(bytes: &[u8]) -> Result<Line, LineError> {
    let text = std::str::from_utf8(bytes).map_err(|_| LineError::NotText)?.trim();
    if text.is_empty() {
        return Err(LineError::Empty);
    }
    let fields: Vec<&str> = text.split(',').collect();
    match fields.first().map(|kind| kind.trim()) {
        Some("HC") => {
            if !(4..=5).contains(&fields.len()) {
                return Err(LineError::FieldCount {
                    kind: "HC",
                    found: fields.len(),
                    expected: "4 or 5",
                });
            }
            Ok(Line::Hcsr04 {
                seq: sequence(1, fields[1])?,
                t1_us: non_negative(2, fields[2])?,
                t2_us: non_negative(3, fields[3])?,
                temp_c: temperature(4, fields.get(4))?,
            })
        }
        Some("TOF") => {
            if !(11..=12).contains(&fields.len()) {
                return Err(LineError::FieldCount {
                    kind: "TOF",
                    found: fields.len(),
                    expected: "11 or 12",
                });
            }
            let mut times_us = [0.0; 9];
            for (k, time) in times_us.iter_mut().enumerate() {
                *time = non_negative(k + 2, fields[k + 2])?;
            }
            Ok(Line::Tof {
                seq: sequence(1, fields[1])?,
                times_us,
                temp_c: temperature(11, fields.get(11))?,
            })
        }
        Some(first) if first.starts_with(|c: char| c.is_ascii_digit() || c == '.' || c == '-') => {
            if fields.len() > 2 {
                return Err(LineError::FieldCount {
                    kind: "plain cm",
                    found: fields.len(),
                    expected: "1 or 2",
                });
            }
            let d1_cm = non_negative(0, fields[0])?;
            let d2_cm = fields.get(1).map(|text| non_negative(1, text)).transpose()?;
            Ok(Line::PlainCm { d1_cm, d2_cm })
        }
        _ => Err(LineError::UnknownFormat),
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn the_documented_formats() {
        assert_eq!(
            parse_line(b"HC,7,2915,2920"),
            Ok(Line::Hcsr04 {
                seq: 7,
                t1_us: 2915.0,
                t2_us: 2920.0,
                temp_c: None
            })
        );
        assert_eq!(
            parse_line(b"HC,8,0,1200.5,21.5"),
            Ok(Line::Hcsr04 {
                seq: 8,
                t1_us: 0.0,
                t2_us: 1200.5,
                temp_c: Some(21.5)
            })
        );
        let tof = parse_line(b"TOF,1,1165.2,1170,1180,1160,1171,1175,1168,1169,1170.25,-3.5").unwrap();
        assert_eq!(
            tof,
            Line::Tof {
                seq: 1,
                times_us: [
                    1165.2, 1170.0, 1180.0, 1160.0, 1171.0, 1175.0, 1168.0, 1169.0, 1170.25
                ],
                temp_c: Some(-3.5)
            }
        );
        assert_eq!(
            parse_line(b"23.4"),
            Ok(Line::PlainCm {
                d1_cm: 23.4,
                d2_cm: None
            })
        );
        assert_eq!(
            parse_line(b" 23.4,25.1 "),
            Ok(Line::PlainCm {
                d1_cm: 23.4,
                d2_cm: Some(25.1)
            })
        );
    }

    #[test]
    fn bad_lines_say_why() {
        assert_eq!(parse_line(b""), Err(LineError::Empty));
        assert_eq!(parse_line(b"hello"), Err(LineError::UnknownFormat));
        assert_eq!(parse_line(&[0xff, 0xfe]), Err(LineError::NotText));
        assert!(matches!(parse_line(b"HC,1,2"), Err(LineError::FieldCount { .. })));
        assert!(matches!(
            parse_line(b"HC,1,NaN,2"),
            Err(LineError::Field { index: 2, .. })
        ));
        assert!(matches!(
            parse_line(b"HC,1,inf,2"),
            Err(LineError::Field { index: 2, .. })
        ));
        assert!(matches!(
            parse_line(b"HC,1,-5,2"),
            Err(LineError::Field {
                reason: "negative",
                ..
            })
        ));
        assert!(matches!(
            parse_line(b"HC,-1,5,2"),
            Err(LineError::Field { index: 1, .. })
        ));
        assert!(matches!(
            parse_line(b"-3"),
            Err(LineError::Field {
                reason: "negative",
                ..
            })
        ));
        assert!(matches!(
            parse_line(b"HC,1,5,2,500"),
            Err(LineError::Field { index: 4, .. })
        ));
        assert!(matches!(
            parse_line(b"TOF,1,2,3"),
            Err(LineError::FieldCount { .. })
        ));
    }

    proptest! {
        #[test]
        fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..300)) {
            drop(parse_line(&bytes));
        }

        #[test]
        fn arbitrary_hc_like_text_never_panics(text in "(HC|TOF)?(,[-0-9.eEnaNif]{0,8}){0,13}") {
            if let Ok(Line::Hcsr04 { t1_us, t2_us, .. }) = parse_line(text.as_bytes()) {
                prop_assert!(t1_us.is_finite() && t2_us.is_finite() && t1_us >= 0.0 && t2_us >= 0.0);
            }
        }
    }
}
