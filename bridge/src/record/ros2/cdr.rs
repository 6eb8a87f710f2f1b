//! A little-endian CDR (XCDR1, the encoding ROS 2's DDS middlewares put on the wire and rosbag2 records)
//! writer: the 4-byte encapsulation header `00 01 00 00` (`CDR_LE`, no options), then each primitive
//! aligned to its own size counted from the end of that header, strings as a `uint32` length that
//! includes the terminating NUL, the bytes and the NUL, sequences as a `uint32` element count and the
//! elements. No trailing padding: readers accept a message that ends with its last field.

/// A length that does not fit CDR's `uint32` prefix.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
#[error("a CDR string or sequence of {0} elements does not fit its uint32 length")]
pub struct TooLong(pub usize);

/// The encapsulation header of a little-endian plain CDR message.
pub const CDR_LE_HEADER: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

/// One message being encoded.
#[derive(Debug)]
pub struct CdrWriter {
    bytes: Vec<u8>,
}

impl Default for CdrWriter {
    fn default() -> Self {
        Self::new()
    }
}

impl CdrWriter {
    pub fn new() -> Self {
        Self {
            bytes: CDR_LE_HEADER.to_vec(),
        }
    }

    /// Pads with zeros so that the next value starts at a multiple of `size` after the header.
    fn align(&mut self, size: usize) {
        let offset = self.bytes.len() - CDR_LE_HEADER.len();
        let padding = (size - offset % size) % size;
        self.bytes.resize(self.bytes.len() + padding, 0);
    }

    pub fn u8(&mut self, value: u8) {
        self.bytes.push(value);
    }

    pub fn i32(&mut self, value: i32) {
        self.align(4);
        self.bytes.extend_from_slice(&value.to_le_bytes());
    }

    pub fn u32(&mut self, value: u32) {
        self.align(4);
        self.bytes.extend_from_slice(&value.to_le_bytes());
    }

    pub fn f32(&mut self, value: f32) {
        self.align(4);
        self.bytes.extend_from_slice(&value.to_le_bytes());
    }

    pub fn f64(&mut self, value: f64) {
        self.align(8);
        self.bytes.extend_from_slice(&value.to_le_bytes());
    }

    /// A `string`: its length with the NUL, its UTF-8 bytes, the NUL.
    pub fn string(&mut self, value: &str) -> Result<(), TooLong> {
        let length = u32::try_from(value.len() + 1).map_err(|_| TooLong(value.len()))?;
        self.u32(length);
        self.bytes.extend_from_slice(value.as_bytes());
        self.bytes.push(0);
        Ok(())
    }

    /// The element count that starts an unbounded sequence (`T[]`); the elements follow.
    pub fn sequence_length(&mut self, count: usize) -> Result<(), TooLong> {
        self.u32(u32::try_from(count).map_err(|_| TooLong(count))?);
        Ok(())
    }

    /// The message, header included.
    pub fn into_bytes(self) -> Vec<u8> {
        self.bytes
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_are_aligned_to_their_size_after_the_header() {
        let mut w = CdrWriter::new();
        w.u8(7);
        w.f64(1.0);
        w.u8(1);
        w.f32(2.0);
        w.string("ab").unwrap();
        w.sequence_length(0).unwrap();
        let bytes = w.into_bytes();
        let mut want = vec![0, 1, 0, 0, 7, 0, 0, 0, 0, 0, 0, 0];
        want.extend_from_slice(&1.0f64.to_le_bytes());
        want.extend_from_slice(&[1, 0, 0, 0]);
        want.extend_from_slice(&2.0f32.to_le_bytes());
        want.extend_from_slice(&[3, 0, 0, 0, b'a', b'b', 0, 0]);
        want.extend_from_slice(&[0, 0, 0, 0]);
        assert_eq!(bytes, want);
    }

    #[test]
    fn an_empty_string_is_its_nul_alone() {
        let mut w = CdrWriter::new();
        w.string("").unwrap();
        assert_eq!(w.into_bytes(), [0, 1, 0, 0, 1, 0, 0, 0, 0]);
    }
}
