//! `.npz` archives (zip of `.npy` files, deflated or stored, ZIP64 sizes), enough for the references.

/// The first member's bytes (an `.npy` file).
pub fn first_member(bytes: &[u8]) -> Vec<u8> {
    assert_eq!(&bytes[..4], b"PK\x03\x04", "not a zip file");
    let u16_at = |at: usize| u16::from_le_bytes([bytes[at], bytes[at + 1]]) as usize;
    let u32_at = |at: usize| u32::from_le_bytes(bytes[at..at + 4].try_into().unwrap()) as usize;
    let (method, mut compressed) = (u16_at(8), u32_at(18));
    let (name_len, extra_len) = (u16_at(26), u16_at(28));
    if compressed == 0xFFFF_FFFF {
        // ZIP64 (numpy writes it): the sizes are in the extra field with id 1, uncompressed then compressed.
        let mut at = 30 + name_len;
        while at + 4 <= 30 + name_len + extra_len {
            let (id, size) = (u16_at(at), u16_at(at + 2));
            if id == 1 {
                compressed = u64::from_le_bytes(bytes[at + 12..at + 20].try_into().unwrap()) as usize;
            }
            at += 4 + size;
        }
    }
    let start = 30 + name_len + extra_len;
    let data = &bytes[start..start + compressed];
    match method {
        0 => data.to_vec(),
        8 => miniz_oxide::inflate::decompress_to_vec(data).expect("bad deflate stream"),
        other => panic!("zip method {other} not supported"),
    }
}
