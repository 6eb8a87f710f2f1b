//! Splits a byte stream into lines (`\n` or `\r\n`), with a hard cap on line length so a port that
//! never sends a newline cannot grow memory.

/// Longest accepted line, without its line ending.
pub const MAX_LINE_BYTES: usize = 256;

/// A piece of the stream that is not a line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum FrameError {
    #[error("line longer than {MAX_LINE_BYTES} bytes ({0} bytes dropped)")]
    TooLong(usize),
}

impl FrameError {
    /// Its stable code on the wire (a bad-line status's `code`).
    pub fn code(&self) -> &'static str {
        match self {
            FrameError::TooLong(_) => "line_too_long",
        }
    }
}

/// Accumulates bytes and hands out complete lines.
#[derive(Debug, Default)]
pub struct LineFramer {
    buffer: Vec<u8>,
    /// Bytes dropped from the current over-long line (0 when not in one).
    dropping: usize,
}

impl LineFramer {
    pub fn new() -> Self {
        Self::default()
    }

    /// Feeds `bytes`; calls `on_line` with each complete line (line ending removed) or error.
    pub fn push(&mut self, bytes: &[u8], mut on_line: impl FnMut(Result<&[u8], FrameError>)) {
        for &byte in bytes {
            if byte == b'\n' {
                if self.dropping > 0 {
                    on_line(Err(FrameError::TooLong(self.dropping)));
                    self.dropping = 0;
                } else {
                    let line = self.buffer.strip_suffix(b"\r").unwrap_or(&self.buffer);
                    on_line(Ok(line));
                }
                self.buffer.clear();
            } else if self.dropping > 0 {
                self.dropping += 1;
            } else if self.buffer.len() > MAX_LINE_BYTES {
                // One byte of slack for a '\r' before the '\n'.
                self.dropping = self.buffer.len() + 1;
                self.buffer.clear();
            } else {
                self.buffer.push(byte);
            }
        }
    }

    /// Bytes of an unfinished line (reported as a partial line when a port closes).
    pub fn pending(&self) -> usize {
        self.buffer.len() + self.dropping
    }

    /// Forgets an unfinished line (after a disconnect: it would never complete).
    pub fn reset(&mut self) {
        self.buffer.clear();
        self.dropping = 0;
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn frame(chunks: &[&[u8]]) -> (Vec<Vec<u8>>, Vec<FrameError>) {
        let mut framer = LineFramer::new();
        let (mut lines, mut errors) = (Vec::new(), Vec::new());
        for chunk in chunks {
            framer.push(chunk, |line| match line {
                Ok(line) => lines.push(line.to_vec()),
                Err(error) => errors.push(error),
            });
        }
        (lines, errors)
    }

    #[test]
    fn lines_split_across_chunks_and_crlf() {
        let (lines, errors) = frame(&[b"HC,1,10", b"00,2000\r\nHC,2", b",1,2\n"]);
        assert_eq!(lines, vec![b"HC,1,1000,2000".to_vec(), b"HC,2,1,2".to_vec()]);
        assert!(errors.is_empty());
    }

    #[test]
    fn over_long_line_is_dropped_and_the_next_one_survives() {
        let long = vec![b'x'; 1000];
        let (lines, errors) = frame(&[&long, b"\nHC,3,1,2\n"]);
        assert_eq!(errors, vec![FrameError::TooLong(1000)]);
        assert_eq!(lines, vec![b"HC,3,1,2".to_vec()]);
        let exactly = vec![b'y'; MAX_LINE_BYTES];
        let (lines, _) = frame(&[&exactly, b"\r\n"]);
        assert_eq!(lines[0].len(), MAX_LINE_BYTES);
    }

    proptest! {
        #[test]
        fn memory_stays_bounded(bytes in proptest::collection::vec(any::<u8>(), 0..5000)) {
            let mut framer = LineFramer::new();
            framer.push(&bytes, |line| { if let Ok(line) = line { assert!(line.len() <= MAX_LINE_BYTES + 1); } });
            prop_assert!(framer.buffer.len() <= MAX_LINE_BYTES + 1);
        }
    }
}
