//! MCAP's ROS 2 profile (`--record-profile ros2`, `cobotsense export --ros2`): ROS 2 message types
//! written as ROS 2 tools write them, so `ros2 bag play` and Foxglove read the file as a ROS 2 bag.
//! One job per file: the CDR encoding (`cdr.rs`), the `.msg` schemas (`schemas.rs`), the messages
//! (`messages.rs`), the topics and what each sample becomes on them (`topics.rs`), the file
//! (`recording.rs`).

mod cdr;
mod messages;
mod recording;
mod schemas;
mod topics;

pub use recording::Ros2Recording;
pub use topics::RangeSpec;
