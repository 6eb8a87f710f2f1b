//! YUV4MPEG2 (`.y4m`) from bytes: the header (`YUV4MPEG2 W<w> H<h> [F<n>:<d>] [I.] [A.] [C420*] [X.]`),
//! then frames, each `FRAME[ params]\n` and its I420 bytes. Pure: reading the file is the caller's job.
//! Only 8-bit 4:2:0 (`C420jpeg`, `C420paldv`, `C420mpeg2`, `C420`, or no `C`) is accepted; the chroma
//! siting variants share one byte layout, and OpenCV's I420 decoding ignores the siting too.

use super::{I420Frame, VisionError};

const MAGIC: &[u8] = b"YUV4MPEG2";
const FRAME: &[u8] = b"FRAME";
/// A header or frame line longer than this is not Y4M.
const MAX_LINE: usize = 4096;

/// Why the bytes are not a Y4M clip we can read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Y4mError {
    #[error("not a Y4M file: it does not start with \"YUV4MPEG2 \"")]
    NotY4m,
    #[error("{what} line at byte {offset} has no end (no newline within {MAX_LINE} bytes)")]
    UnterminatedLine { what: &'static str, offset: usize },
    #[error("header is not ASCII text")]
    NotText,
    #[error("header parameter {token:?}: {reason}")]
    Parameter { token: String, reason: &'static str },
    #[error("header has no {0} parameter")]
    Missing(&'static str),
    #[error("colour space {0:?} is not supported (only 8-bit 4:2:0, C420*)")]
    Colorspace(String),
    #[error("frame {index} at byte {offset} does not start with \"FRAME\"")]
    FrameMarker { index: usize, offset: usize },
    #[error("frame {index} is truncated: {got} of {expected} bytes")]
    Truncated {
        index: usize,
        expected: usize,
        got: usize,
    },
    #[error("frame size: {0}")]
    Size(#[from] VisionError),
}

/// A parsed clip; frames borrow the input bytes.
#[derive(Debug, Clone)]
pub struct Y4m<'a> {
    width: usize,
    height: usize,
    frame_rate: Option<(u32, u32)>,
    frames: Vec<I420Frame<'a>>,
}

impl<'a> Y4m<'a> {
    pub fn parse(bytes: &'a [u8]) -> Result<Self, Y4mError> {
        if !bytes.starts_with(MAGIC) || bytes.get(MAGIC.len()) != Some(&b' ') {
            return Err(Y4mError::NotY4m);
        }
        let (header, mut offset) = line(bytes, 0, "header")?;
        let header = std::str::from_utf8(header).map_err(|_| Y4mError::NotText)?;
        let params = Header::parse(header)?;
        // The size is checked before anything is computed or allocated from it (a header may claim any).
        super::frame::check_i420_size(params.width, params.height)?;
        let frame_bytes = params.width * params.height + 2 * (params.width / 2 * (params.height / 2));
        let mut frames = Vec::new();
        while offset < bytes.len() {
            let index = frames.len();
            let (marker, data_start) = line(bytes, offset, "FRAME")?;
            if !marker.starts_with(FRAME) || !matches!(marker.get(FRAME.len()), None | Some(b' ')) {
                return Err(Y4mError::FrameMarker { index, offset });
            }
            let data = bytes
                .get(data_start..data_start + frame_bytes)
                .ok_or(Y4mError::Truncated {
                    index,
                    expected: frame_bytes,
                    got: bytes.len() - data_start,
                })?;
            frames.push(I420Frame::from_bytes(params.width, params.height, data)?);
            offset = data_start + frame_bytes;
        }
        Ok(Self {
            width: params.width,
            height: params.height,
            frame_rate: params.frame_rate,
            frames,
        })
    }

    pub fn width(&self) -> usize {
        self.width
    }

    pub fn height(&self) -> usize {
        self.height
    }

    /// Frames per second as `(numerator, denominator)`, when the header says.
    pub fn frame_rate(&self) -> Option<(u32, u32)> {
        self.frame_rate
    }

    pub fn frames(&self) -> &[I420Frame<'a>] {
        &self.frames
    }
}

/// The line starting at `start` (without its newline) and where the next one starts.
fn line<'a>(bytes: &'a [u8], start: usize, what: &'static str) -> Result<(&'a [u8], usize), Y4mError> {
    let rest = bytes.get(start..).unwrap_or_default();
    let end = rest
        .iter()
        .take(MAX_LINE)
        .position(|&b| b == b'\n')
        .ok_or(Y4mError::UnterminatedLine { what, offset: start })?;
    Ok((&rest[..end], start + end + 1))
}

struct Header {
    width: usize,
    height: usize,
    frame_rate: Option<(u32, u32)>,
}

impl Header {
    fn parse(line: &str) -> Result<Self, Y4mError> {
        let (mut width, mut height, mut frame_rate) = (None, None, None);
        for token in line.split(' ').skip(1) {
            let bad = |reason| Y4mError::Parameter {
                token: token.chars().take(32).collect(),
                reason,
            };
            let (key, value) = token.split_at(token.chars().next().map_or(0, char::len_utf8));
            match key {
                "W" => width = Some(value.parse::<usize>().map_err(|_| bad("width is not a number"))?),
                "H" => {
                    height = Some(
                        value
                            .parse::<usize>()
                            .map_err(|_| bad("height is not a number"))?,
                    )
                }
                "F" => {
                    let (n, d) = value.split_once(':').ok_or(bad("frame rate is not N:D"))?;
                    let rate = (n.parse(), d.parse());
                    let (Ok(n), Ok(d)) = rate else {
                        return Err(bad("frame rate is not N:D"));
                    };
                    frame_rate = Some((n, d));
                }
                "C" if !matches!(value, "420jpeg" | "420paldv" | "420mpeg2" | "420") => {
                    return Err(Y4mError::Colorspace(value.chars().take(32).collect()));
                }
                "C" | "I" | "A" | "X" => {}
                "" => return Err(bad("empty parameter (two spaces)")),
                _ => return Err(bad("unknown parameter")),
            }
        }
        Ok(Self {
            width: width.ok_or(Y4mError::Missing("W (width)"))?,
            height: height.ok_or(Y4mError::Missing("H (height)"))?,
            frame_rate,
        })
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use crate::vision::ColorFrame;

    fn clip(header: &str, frames: &[&[u8]]) -> Vec<u8> {
        let mut bytes = format!("{header}\n").into_bytes();
        for frame in frames {
            bytes.extend_from_slice(b"FRAME\n");
            bytes.extend_from_slice(frame);
        }
        bytes
    }

    #[test]
    fn parses_header_and_frames() {
        let frame: Vec<u8> = (0..6).collect(); // 2x2: 4 Y, 1 U, 1 V
        let mut bytes = clip("YUV4MPEG2 W2 H2 F10:1 Ip A1:1 C420jpeg XYSCSS=420JPEG", &[&frame]);
        bytes.extend_from_slice(b"FRAME Ixyz\n");
        bytes.extend_from_slice(&[9; 6]);
        let y4m = Y4m::parse(&bytes).unwrap();
        assert_eq!(
            (y4m.width(), y4m.height(), y4m.frame_rate()),
            (2, 2, Some((10, 1)))
        );
        assert_eq!(y4m.frames().len(), 2);
        let [y, u, v] = y4m.frames()[0].planes();
        assert_eq!((y, u, v), (&frame[..4], &frame[4..5], &frame[5..6]));
        assert_eq!(y4m.frames()[1].width(), 2);
        assert_eq!(Y4m::parse(b"YUV4MPEG2 W4 H2\n").unwrap().frames().len(), 0);
    }

    #[test]
    fn bad_files_say_why() {
        let frame = [0u8; 6];
        let cases: Vec<(Vec<u8>, Y4mError)> = vec![
            (b"RIFF....".to_vec(), Y4mError::NotY4m),
            (
                b"YUV4MPEG2 W2 H2".to_vec(),
                Y4mError::UnterminatedLine {
                    what: "header",
                    offset: 0,
                },
            ),
            (clip("YUV4MPEG2 W2", &[]), Y4mError::Missing("H (height)")),
            (
                clip("YUV4MPEG2 W2 Hx", &[]),
                Y4mError::Parameter {
                    token: "Hx".into(),
                    reason: "height is not a number",
                },
            ),
            (
                clip("YUV4MPEG2 W2 H2 C444", &[]),
                Y4mError::Colorspace("444".into()),
            ),
            (
                clip("YUV4MPEG2 W3 H2", &[]),
                Y4mError::Size(VisionError::OddI420Size { width: 3, height: 2 }),
            ),
            (
                clip("YUV4MPEG2 W2 H2", &[&frame[..5]]),
                Y4mError::Truncated {
                    index: 0,
                    expected: 6,
                    got: 5,
                },
            ),
            (
                [clip("YUV4MPEG2 W2 H2", &[&frame]), b"FRAMX\n".to_vec()].concat(),
                Y4mError::FrameMarker { index: 1, offset: 28 },
            ),
        ];
        for (bytes, want) in cases {
            assert_eq!(
                Y4m::parse(&bytes).unwrap_err(),
                want,
                "{:?}",
                String::from_utf8_lossy(&bytes)
            );
        }
    }
}
