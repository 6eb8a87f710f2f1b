//! Reading SSD outputs: anchors, box decoding, score activation, non-maximum suppression.

pub mod anchors;
pub mod decode;
pub mod nms;

pub use anchors::{Anchor, ssd300_anchors};
pub use decode::{Corners, decode_box};
pub use nms::{Candidate, non_max_suppression};
