//! Why a vision call cannot run: bad frame buffers, windows and parameters. Never a panic.

/// What was wrong with the input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VisionError {
    #[error("frame size {width}x{height} is not supported (each side 1..={max} px)")]
    FrameSize { width: usize, height: usize, max: usize },
    #[error("I420 needs an even width and height, got {width}x{height}")]
    OddI420Size { width: usize, height: usize },
    #[error("{what} holds {got} bytes, a {width}x{height} frame needs {expected}")]
    BufferLength {
        what: &'static str,
        width: usize,
        height: usize,
        expected: usize,
        got: usize,
    },
    #[error("frame is {got_width}x{got_height}, expected {width}x{height}")]
    SizeMismatch {
        width: usize,
        height: usize,
        got_width: usize,
        got_height: usize,
    },
    #[error("window {width}x{height} has a non-positive size")]
    EmptyWindow { width: i32, height: i32 },
    #[error("window ({x},{y} {width}x{height}) lies outside the {frame_width}x{frame_height} frame")]
    WindowOutside {
        x: i32,
        y: i32,
        width: i32,
        height: i32,
        frame_width: usize,
        frame_height: usize,
    },
    #[error("histogram needs 1..=256 bins, got {0}")]
    Bins(usize),
    #[error("mask has v_min {v_min} > v_max {v_max}: nothing would pass")]
    MaskRange { v_min: u8, v_max: u8 },
    #[error("termination epsilon must be finite and >= 0, got {0}")]
    Epsilon(f64),
    #[error("maximum iteration count must be >= 1")]
    MaxIterations,
}

impl VisionError {
    /// `Ok` when an image of size `got` (width, height) matches the `expected` size, else `SizeMismatch`.
    pub(crate) fn check_size(expected: (usize, usize), got: (usize, usize)) -> Result<(), VisionError> {
        if got == expected {
            return Ok(());
        }
        let ((width, height), (got_width, got_height)) = (expected, got);
        Err(VisionError::SizeMismatch {
            width,
            height,
            got_width,
            got_height,
        })
    }
}
