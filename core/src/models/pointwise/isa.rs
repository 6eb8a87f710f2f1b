//! Which tile of the 1x1 convolution a CPU runs: natively the widest it has, asked at run time
//! (AVX-512F, else AVX2 + FMA); in the browser SIMD128 (the build has it). A [`super::Pointwise`]'s
//! weights are packed for one of them. [`use_widest`] caps the choice (comparisons of the tiles on one
//! CPU; for ops made after the call).

use std::sync::atomic::{AtomicUsize, Ordering};

#[cfg(target_arch = "wasm32")]
use super::simd128::Simd128;
use super::tile::TileIsa;
#[cfg(target_arch = "x86_64")]
use super::{avx2::Avx2, avx512::Avx512};

/// An instruction set the 1x1 convolution has a tile for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Isa {
    /// x86-64 with AVX-512F: 6 x 32 tiles.
    #[cfg(target_arch = "x86_64")]
    Avx512,
    /// x86-64 with AVX2 and FMA: 6 x 16 tiles.
    #[cfg(target_arch = "x86_64")]
    Avx2,
    /// wasm32 with SIMD128: 4 x 8 tiles.
    #[cfg(target_arch = "wasm32")]
    Simd128,
}

impl Isa {
    /// This build's ISAs, widest first.
    #[cfg(target_arch = "x86_64")]
    pub const ALL: &'static [Isa] = &[Isa::Avx512, Isa::Avx2];
    /// This build's ISAs, widest first.
    #[cfg(target_arch = "wasm32")]
    pub const ALL: &'static [Isa] = &[Isa::Simd128];

    /// Whether this CPU has its instructions.
    pub fn supported(self) -> bool {
        match self {
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => super::avx512::supported(),
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => super::avx2::supported(),
            #[cfg(target_arch = "wasm32")]
            Isa::Simd128 => true,
        }
    }

    /// The widest this CPU has, if any, no wider than [`use_widest`] allows.
    pub fn best() -> Option<Isa> {
        let from = WIDEST.load(Ordering::Relaxed);
        Self::ALL[from..].iter().copied().find(|isa| isa.supported())
    }

    /// Its tile: broadcast values (rows) by vector lanes (columns).
    pub(super) fn tile(self) -> (usize, usize) {
        match self {
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => (Avx512::ROWS, Avx512::COLS),
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => (Avx2::ROWS, Avx2::COLS),
            #[cfg(target_arch = "wasm32")]
            Isa::Simd128 => (Simd128::ROWS, Simd128::COLS),
        }
    }
}

/// Where in [`Isa::ALL`] [`Isa::best`] starts looking.
static WIDEST: AtomicUsize = AtomicUsize::new(0);

/// 1x1 convolutions made from now on run on the widest ISA this CPU has that is no wider than `isa`
/// (`None`: the widest it has, the default).
pub fn use_widest(isa: Option<Isa>) {
    let from = isa
        .and_then(|isa| Isa::ALL.iter().position(|&i| i == isa))
        .unwrap_or(0);
    WIDEST.store(from, Ordering::Relaxed);
}
