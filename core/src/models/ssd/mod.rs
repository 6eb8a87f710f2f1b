//! Reading SSD outputs: anchors, box decoding, score activation, non-maximum suppression.

pub(crate) mod anchors;
pub(crate) mod decode;
pub(crate) mod nms;

pub use anchors::{Anchor, ssd300_anchors};
pub use decode::{Corners, decode_box};
pub use nms::{Candidate, non_max_suppression};
