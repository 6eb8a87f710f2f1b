//! Real sensor boards on serial ports: listing ports, and one reader thread per port feeding the shared
//! line pipeline, with reconnect and re-discovery after an unplug.

mod ports;
mod reader;

pub use ports::list_ports;
pub use reader::{PortReader, ReaderSettings};
