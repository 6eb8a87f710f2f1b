//! The mutator: a seeded xorshift generator and byte-level mutations of corpus inputs (bit flips, byte
//! sets, interesting values, inserts, deletes, repeats, splices), as a coverage-blind stand-in for
//! libFuzzer on the stable toolchain. The same seed gives the same inputs.

/// xorshift64* (Vigna): fast, deterministic, good enough for choosing mutations.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1)
    }

    pub fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    /// Uniform in `0..n` (`n > 0`).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// Bytes that tend to reach edge cases in text and binary parsers.
const INTERESTING: &[&[u8]] = &[
    b"0",
    b"-1",
    b"1e300",
    b"-1e300",
    b"NaN",
    b"inf",
    b"-inf",
    b"1e-320",
    b"4294967295",
    b"4294967296",
    b"18446744073709551616",
    b",",
    b",,",
    b"\n",
    b"\r\n",
    b"\0",
    b"\xff\xfe",
    b"\xc3\x28",
    b"\"",
    b"{",
    b"}",
    b"[",
    b"]",
    b"null",
    b"99999999",
    b"W99999",
    b"H99999",
    b"FRAME",
    b"\x00\x00\xff\xff",
    b"\x7f\xff\xff\xff",
];

/// One mutated copy of `input` (with up to 4 mutations); `other` is another corpus entry for splicing.
pub fn mutate(rng: &mut Rng, input: &[u8], other: &[u8], max_len: usize) -> Vec<u8> {
    let mut data = input.to_vec();
    for _ in 0..=rng.below(4) {
        let len = data.len();
        match rng.below(9) {
            0 if len > 0 => {
                let at = rng.below(len);
                data[at] ^= 1 << rng.below(8);
            }
            1 if len > 0 => {
                let at = rng.below(len);
                data[at] = rng.next() as u8;
            }
            2 => {
                let value = INTERESTING[rng.below(INTERESTING.len())];
                let at = rng.below(len + 1);
                data.splice(at..at, value.iter().copied());
            }
            3 if len > 0 => {
                let value = INTERESTING[rng.below(INTERESTING.len())];
                let at = rng.below(len);
                let end = (at + value.len()).min(len);
                data.splice(at..end, value.iter().copied());
            }
            4 if len > 0 => {
                let at = rng.below(len);
                let end = (at + 1 + rng.below(16)).min(len);
                data.drain(at..end);
            }
            5 if len > 0 => {
                // Repeat a chunk (long lines, many fields, many frames).
                let at = rng.below(len);
                let end = (at + 1 + rng.below(64)).min(len);
                let chunk = data[at..end].to_vec();
                for _ in 0..1 + rng.below(8) {
                    data.splice(at..at, chunk.iter().copied());
                }
            }
            6 if !other.is_empty() => {
                let from = rng.below(other.len());
                let end = (from + 1 + rng.below(256)).min(other.len());
                let at = rng.below(len + 1);
                data.splice(at..at, other[from..end].iter().copied());
            }
            7 if len > 0 => data.truncate(rng.below(len)),
            _ => {
                let at = rng.below(len + 1);
                data.insert(at, rng.next() as u8);
            }
        }
    }
    data.truncate(max_len);
    data
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_same_seed_gives_the_same_inputs() {
        let (mut a, mut b) = (Rng::new(7), Rng::new(7));
        for _ in 0..100 {
            assert_eq!(
                mutate(&mut a, b"HC,1,2,3", b"TOF", 64),
                mutate(&mut b, b"HC,1,2,3", b"TOF", 64)
            );
        }
    }
}
