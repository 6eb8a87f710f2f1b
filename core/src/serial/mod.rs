//! The serial line protocol of the sensor boards (`docs/serial-protocol.md`): framing bytes into lines
//! and parsing each line into a typed reading. Pure: the bridge feeds it bytes from a port, the
//! simulator or a recording alike.

mod framer;
mod line;

pub use framer::{FrameError, LineFramer, MAX_LINE_BYTES};
pub use line::{Line, LineError, parse_line};
