//! A bounds check of an MCAP file's records before the `mcap` crate parses them. `mcap` 0.26 allocates a
//! string or byte field at the length its prefix claims before it reads it, so one corrupt length (a
//! damaged or hostile recording given to `--replay`) made it ask for up to 4 GiB and abort the bridge
//! (found by `bridge/examples/fuzz`, target `mcap`). Every length prefix of every record, at the top level
//! and inside uncompressed chunks, must fit inside its record; the field layouts are the MCAP spec's.

/// One field of a record, in the spec's order.
#[derive(Clone, Copy)]
enum Field {
    Fixed(usize),
    /// `uint32` length + UTF-8 bytes.
    Str,
    /// `uint32` byte length + bytes (byte arrays and the spec's maps, which prefix their byte length).
    Prefixed32,
    /// `uint64` length + bytes.
    Prefixed64,
    /// The chunk's `records`: `uint64` length + records (checked in turn when uncompressed).
    ChunkRecords,
}

use Field::{ChunkRecords, Fixed, Prefixed32, Prefixed64, Str};

/// The fields of each record type (opcode) that carries a length prefix; other records have fixed
/// fields or end in their data, which the record length already bounds.
fn layout(opcode: u8) -> &'static [Field] {
    match opcode {
        0x01 => &[Str, Str],                                        // Header: profile, library
        0x03 => &[Fixed(2), Str, Str, Prefixed32],                  // Schema
        0x04 => &[Fixed(4), Str, Str, Prefixed32],                  // Channel (metadata map)
        0x06 => &[Fixed(28), Str, ChunkRecords],                    // Chunk
        0x07 => &[Fixed(2), Prefixed32],                            // MessageIndex
        0x08 => &[Fixed(32), Prefixed32, Fixed(8), Str, Fixed(16)], // ChunkIndex
        0x09 => &[Fixed(16), Str, Str, Prefixed64, Fixed(4)],       // Attachment
        0x0A => &[Fixed(40), Str, Str],                             // AttachmentIndex
        0x0B => &[Fixed(42), Prefixed32],                           // Statistics
        0x0C => &[Str, Prefixed32],                                 // Metadata
        0x0D => &[Fixed(16), Str],                                  // MetadataIndex
        _ => &[],
    }
}

const MAGIC: &[u8] = b"\x89MCAP0\r\n";

/// `Err` with what is wrong when a length in `bytes` (a whole MCAP file) points past its record.
pub fn check(bytes: &[u8]) -> Result<(), String> {
    let body = bytes.strip_prefix(MAGIC).ok_or("no MCAP magic at the start")?;
    // The file ends with the magic again; a file cut short is left to the reader's own error.
    let body = body.strip_suffix(MAGIC).unwrap_or(body);
    check_records(body, 0)
}

fn check_records(mut bytes: &[u8], depth: u8) -> Result<(), String> {
    while !bytes.is_empty() {
        let (opcode, rest) = take(bytes, 1).map(|(op, rest)| (op[0], rest))?;
        let (length, rest) = take_u64(rest)?;
        let (record, rest) = take(rest, length)?;
        check_fields(opcode, record, depth)?;
        bytes = rest;
    }
    Ok(())
}

fn check_fields(opcode: u8, mut record: &[u8], depth: u8) -> Result<(), String> {
    let mut compression: &[u8] = b"";
    for field in layout(opcode) {
        record = match *field {
            Fixed(n) => take(record, n as u64)?.1,
            Str => {
                let (length, rest) = take_u32(record)?;
                let (text, rest) = take(rest, length)?;
                compression = text;
                rest
            }
            Prefixed32 => {
                let (length, rest) = take_u32(record)?;
                take(rest, length)?.1
            }
            Prefixed64 => {
                let (length, rest) = take_u64(record)?;
                take(rest, length)?.1
            }
            ChunkRecords => {
                let (length, rest) = take_u64(record)?;
                let (records, rest) = take(rest, length)?;
                // Chunks nest records once; compressed ones are for the reader (which refuses them here).
                if compression.is_empty() && depth == 0 {
                    check_records(records, 1)?;
                }
                rest
            }
        };
    }
    Ok(())
}

fn take(bytes: &[u8], length: u64) -> Result<(&[u8], &[u8]), String> {
    usize::try_from(length)
        .ok()
        .filter(|length| *length <= bytes.len())
        .map(|length| bytes.split_at(length))
        .ok_or_else(|| format!("a record claims {length} bytes where {} are left", bytes.len()))
}

fn take_u32(bytes: &[u8]) -> Result<(u64, &[u8]), String> {
    let (field, rest) = take(bytes, 4)?;
    let value = u32::from_le_bytes(field.try_into().map_err(|_| "a 4-byte field")?);
    Ok((u64::from(value), rest))
}

fn take_u64(bytes: &[u8]) -> Result<(u64, &[u8]), String> {
    let (field, rest) = take(bytes, 8)?;
    Ok((
        u64::from_le_bytes(field.try_into().map_err(|_| "an 8-byte field")?),
        rest,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(opcode: u8, body: &[u8]) -> Vec<u8> {
        let mut out = vec![opcode];
        out.extend_from_slice(&(body.len() as u64).to_le_bytes());
        out.extend_from_slice(body);
        out
    }

    fn file(records: &[Vec<u8>]) -> Vec<u8> {
        let mut out = MAGIC.to_vec();
        records.iter().for_each(|r| out.extend_from_slice(r));
        out.extend_from_slice(MAGIC);
        out
    }

    fn string(text: &str) -> Vec<u8> {
        let mut out = (text.len() as u32).to_le_bytes().to_vec();
        out.extend_from_slice(text.as_bytes());
        out
    }

    #[test]
    fn well_formed_records_pass_and_a_string_past_its_record_fails() {
        let header = record(0x01, &[string("ros2"), string("cobotsense")].concat());
        assert_eq!(check(&file(std::slice::from_ref(&header))), Ok(()));
        // A schema whose name claims 2.4 GB in a 20-byte record.
        let mut schema = vec![1, 0];
        schema.extend_from_slice(&2_414_918_144u32.to_le_bytes());
        schema.extend_from_slice(b"cobotsense");
        let error = check(&file(&[header, record(0x03, &schema)])).unwrap_err();
        assert!(error.contains("claims 2414918144 bytes"), "{error}");
        assert!(check(b"not mcap").is_err());
    }

    #[test]
    fn records_inside_an_uncompressed_chunk_are_checked_too() {
        let bad_channel = record(
            0x04,
            &[vec![1, 0, 1, 0], u32::MAX.to_le_bytes().to_vec()].concat(),
        );
        let mut chunk = vec![0u8; 28];
        chunk.extend_from_slice(&string(""));
        chunk.extend_from_slice(&(bad_channel.len() as u64).to_le_bytes());
        chunk.extend_from_slice(&bad_channel);
        assert!(check(&file(&[record(0x06, &chunk)])).is_err());
    }
}
