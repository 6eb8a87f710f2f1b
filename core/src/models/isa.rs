//! Which instruction set our convolution kernels run on: natively the widest the CPU has, asked at run
//! time (AVX-512F, else AVX2 + FMA); in the browser SIMD128 (the build has it). Each kernel chooses when
//! it is made (a [`crate::models::pointwise::Pointwise`]'s weights are packed for its ISA's tile; the
//! depthwise and image convolutions compile their loops per ISA, [`crate::models::simd`]).
//! [`use_widest`] caps the choice (comparisons of the ISAs on one CPU; for kernels made after the call).

use std::sync::atomic::{AtomicUsize, Ordering};

/// An instruction set our kernels have code for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Isa {
    /// x86-64 with AVX-512F (1x1 tiles of 6 x 32).
    #[cfg(target_arch = "x86_64")]
    Avx512,
    /// x86-64 with AVX2 and FMA (1x1 tiles of 6 x 16).
    #[cfg(target_arch = "x86_64")]
    Avx2,
    /// wasm32 with SIMD128 (1x1 tiles of 4 x 8).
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
    /// This build's ISAs: none (the kernels' portable code runs).
    #[cfg(not(any(target_arch = "x86_64", target_arch = "wasm32")))]
    pub const ALL: &'static [Isa] = &[];

    /// Whether this CPU has its instructions.
    pub fn supported(self) -> bool {
        match self {
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => std::is_x86_feature_detected!("avx512f"),
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma"),
            #[cfg(target_arch = "wasm32")]
            Isa::Simd128 => true,
        }
    }

    /// The widest this CPU has, if any, no wider than [`use_widest`] allows.
    pub fn best() -> Option<Isa> {
        let from = WIDEST.load(Ordering::Relaxed);
        Self::ALL[from..].iter().copied().find(|isa| isa.supported())
    }
}

/// Where in [`Isa::ALL`] [`Isa::best`] starts looking.
static WIDEST: AtomicUsize = AtomicUsize::new(0);

/// Our kernels made from now on run on the widest ISA this CPU has that is no wider than `isa`
/// (`None`: the widest it has, the default).
pub fn use_widest(isa: Option<Isa>) {
    let from = isa
        .and_then(|isa| Isa::ALL.iter().position(|&i| i == isa))
        .unwrap_or(0);
    WIDEST.store(from, Ordering::Relaxed);
}

/// Every ISA this CPU has, widest first, then `None`: the portable code (the ISAs a kernel can be made
/// for here: the tests check each, the kernels bench times each).
pub fn here() -> impl Iterator<Item = Option<Isa>> {
    Isa::ALL
        .iter()
        .copied()
        .filter(|isa| isa.supported())
        .map(Some)
        .chain([None])
}

/// What a profile calls the ISA a kernel runs on: its name, or `portable`.
pub fn describe(isa: Option<Isa>) -> String {
    isa.map_or_else(|| "portable".to_owned(), |isa| format!("{isa:?}"))
}
