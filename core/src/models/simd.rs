//! The vector operations our depthwise and image convolutions are written over ([`Simd`]), one type per
//! instruction set: [`Avx512`] and [`Avx2`] natively on x86-64 (their intrinsics), [`Portable`] elsewhere
//! (arrays of eight floats the compiler vectorises for whatever the build targets). A kernel written once
//! over `S: Simd` with `#[inline(always)]` is compiled per ISA inside a `#[target_feature]` function
//! (`kernels::run_images`). [`copy`] and [`copy_evens`] are the row copies the kernels' padding and phase
//! planes need, inline (a call to `memcpy` per row of 75 floats costs more than the copy).

use std::mem::MaybeUninit;

/// `LANES` floats per vector and what the kernels do with them.
///
/// # Safety (of every method)
/// The CPU has the instructions of the type's ISA; the caller has asked ([`crate::models::isa::Isa`]).
pub(crate) trait Simd {
    /// Floats per vector.
    const LANES: usize;
    /// Vector registers the ISA has: how many sums a block may keep in them.
    const REGISTERS: usize;
    /// Whether [`Simd::madd_scalar`] is one fused multiply-add.
    const FMA: bool;
    /// One vector.
    type V: Copy;

    /// Every lane `x`.
    unsafe fn splat(x: f32) -> Self::V;
    /// The first `LANES` floats of `src` (unaligned).
    unsafe fn load(src: &[f32]) -> Self::V;
    /// `v` into the first `LANES` floats of `dst` (unaligned).
    unsafe fn store(dst: &mut [MaybeUninit<f32>], v: Self::V);
    /// Lanes 0, 2, 4, ... of `lo` then of `hi`: the even floats of the two vectors' `2 * LANES`.
    unsafe fn evens(lo: Self::V, hi: Self::V) -> Self::V;
    /// `k * x + acc`, lane by lane.
    unsafe fn madd(k: Self::V, x: Self::V, acc: Self::V) -> Self::V;
    /// `min(max(v, lo), hi)`, lane by lane.
    unsafe fn clip(v: Self::V, lo: Self::V, hi: Self::V) -> Self::V;

    /// `k * x + acc` on one float: fused where the ISA has FMA.
    #[inline(always)]
    fn madd_scalar(k: f32, x: f32, acc: f32) -> f32 {
        if Self::FMA { k.mul_add(x, acc) } else { k * x + acc }
    }
}

/// Defines `$isa` implementing [`Simd`] on `$vector`s of `$lanes` floats with the named intrinsics.
#[cfg(target_arch = "x86_64")]
macro_rules! x86_simd {
    (
        $(#[$doc:meta])* isa: $isa:ident, vector: $vector:ty, lanes: $lanes:literal, registers: $registers:literal,
        splat: $splat:ident, load: $load:ident, store: $store:ident, fmadd: $fmadd:ident,
        min: $min:ident, max: $max:ident, evens: $evens:expr $(,)?
    ) => {
        $(#[$doc])*
        pub(crate) struct $isa;

        impl Simd for $isa {
            const LANES: usize = $lanes;
            const REGISTERS: usize = $registers;
            const FMA: bool = true;
            type V = $vector;

            #[inline(always)]
            unsafe fn splat(x: f32) -> $vector {
                // SAFETY: the caller's contract: the CPU has the ISA.
                unsafe { std::arch::x86_64::$splat(x) }
            }

            #[inline(always)]
            unsafe fn load(src: &[f32]) -> $vector {
                let src = &src[..$lanes];
                // SAFETY: `src` holds a vector's floats; the CPU has the ISA (the caller's contract).
                unsafe { std::arch::x86_64::$load(src.as_ptr()) }
            }

            #[inline(always)]
            unsafe fn store(dst: &mut [MaybeUninit<f32>], v: $vector) {
                let dst = &mut dst[..$lanes];
                // SAFETY: `dst` holds a vector's floats; the CPU has the ISA (the caller's contract).
                unsafe { std::arch::x86_64::$store(dst.as_mut_ptr().cast(), v) }
            }

            #[inline(always)]
            unsafe fn evens(lo: $vector, hi: $vector) -> $vector {
                // SAFETY: the caller's contract: the CPU has the ISA.
                unsafe { $evens(lo, hi) }
            }

            #[inline(always)]
            unsafe fn madd(k: $vector, x: $vector, acc: $vector) -> $vector {
                // SAFETY: the caller's contract: the CPU has the ISA.
                unsafe { std::arch::x86_64::$fmadd(k, x, acc) }
            }

            #[inline(always)]
            unsafe fn clip(v: $vector, lo: $vector, hi: $vector) -> $vector {
                // SAFETY: the caller's contract: the CPU has the ISA.
                unsafe { std::arch::x86_64::$min(std::arch::x86_64::$max(v, lo), hi) }
            }
        }
    };
}

#[cfg(target_arch = "x86_64")]
x86_simd! {
    /// x86-64 with AVX-512F: sixteen floats per vector.
    isa: Avx512, vector: std::arch::x86_64::__m512, lanes: 16, registers: 32,
    splat: _mm512_set1_ps, load: _mm512_loadu_ps, store: _mm512_storeu_ps, fmadd: _mm512_fmadd_ps,
    min: _mm512_min_ps, max: _mm512_max_ps, evens: evens_avx512,
}

/// The even lanes of `lo` then `hi` (AVX-512F: one two-source permute).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn evens_avx512(
    lo: std::arch::x86_64::__m512,
    hi: std::arch::x86_64::__m512,
) -> std::arch::x86_64::__m512 {
    use std::arch::x86_64::*;
    // SAFETY: the caller's contract: the CPU has AVX-512F.
    unsafe {
        let even = _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
        _mm512_permutex2var_ps(lo, even, hi)
    }
}

#[cfg(target_arch = "x86_64")]
x86_simd! {
    /// x86-64 with AVX2 and FMA: eight floats per vector.
    isa: Avx2, vector: std::arch::x86_64::__m256, lanes: 8, registers: 16,
    splat: _mm256_set1_ps, load: _mm256_loadu_ps, store: _mm256_storeu_ps, fmadd: _mm256_fmadd_ps,
    min: _mm256_min_ps, max: _mm256_max_ps, evens: evens_avx2,
}

/// The even lanes of `lo` then `hi` (AVX2: a shuffle within 128-bit halves, then a cross-half permute).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn evens_avx2(
    lo: std::arch::x86_64::__m256,
    hi: std::arch::x86_64::__m256,
) -> std::arch::x86_64::__m256 {
    use std::arch::x86_64::*;
    // SAFETY: the caller's contract: the CPU has AVX2.
    unsafe {
        // Per half: lo's two evens then hi's: [l0 l2 h0 h2 | l4 l6 h4 h6].
        let mixed = _mm256_shuffle_ps::<0b10_00_10_00>(lo, hi);
        // Quarters 0, 2, 1, 3: [l0 l2 l4 l6 h0 h2 h4 h6].
        _mm256_castpd_ps(_mm256_permute4x64_pd::<0b11_01_10_00>(_mm256_castps_pd(mixed)))
    }
}

/// Any CPU: eight floats as an array, lane by lane in plain Rust (vectorised by the compiler for the
/// build's target: SSE2 on plain x86-64, NEON on aarch64, SIMD128 in the browser's build).
pub(crate) struct Portable;

impl Simd for Portable {
    const LANES: usize = 8;
    const REGISTERS: usize = 16;
    const FMA: bool = false;
    type V = [f32; 8];

    #[inline(always)]
    unsafe fn splat(x: f32) -> [f32; 8] {
        [x; 8]
    }

    #[inline(always)]
    unsafe fn load(src: &[f32]) -> [f32; 8] {
        let mut v = [0.0; 8];
        v.copy_from_slice(&src[..8]);
        v
    }

    #[inline(always)]
    unsafe fn store(dst: &mut [MaybeUninit<f32>], v: [f32; 8]) {
        for (d, x) in dst[..8].iter_mut().zip(v) {
            d.write(x);
        }
    }

    #[inline(always)]
    unsafe fn evens(lo: [f32; 8], hi: [f32; 8]) -> [f32; 8] {
        std::array::from_fn(|i| if i < 4 { lo[2 * i] } else { hi[2 * i - 8] })
    }

    #[inline(always)]
    unsafe fn madd(k: [f32; 8], x: [f32; 8], acc: [f32; 8]) -> [f32; 8] {
        std::array::from_fn(|i| k[i] * x[i] + acc[i])
    }

    #[inline(always)]
    unsafe fn clip(v: [f32; 8], lo: [f32; 8], hi: [f32; 8]) -> [f32; 8] {
        std::array::from_fn(|i| v[i].max(lo[i]).min(hi[i]))
    }
}

/// `dst[i] = src[i]` for every `i` of `dst` (`src` holds as many): vectors, the last one overlapping the
/// one before where the length is not a whole number of vectors.
///
/// # Safety
/// The CPU has `S`'s instructions.
#[inline(always)]
pub(crate) unsafe fn copy<S: Simd>(dst: &mut [MaybeUninit<f32>], src: &[f32]) {
    let (len, lanes) = (dst.len(), S::LANES);
    let src = &src[..len];
    if len < lanes {
        for (d, &s) in dst.iter_mut().zip(src) {
            d.write(s);
        }
        return;
    }
    let starts = (0..len - lanes).step_by(lanes).chain([len - lanes]);
    for at in starts {
        // SAFETY: the caller's contract.
        unsafe { S::store(&mut dst[at..], S::load(&src[at..])) };
    }
}

/// `dst[i] = src[2 * i]` for every `i` of `dst` (`src` holds `2 * dst.len() - 1` floats or more): pairs of
/// vectors, the last pair overlapping the one before where `src` holds enough, else floats.
///
/// # Safety
/// The CPU has `S`'s instructions.
#[inline(always)]
pub(crate) unsafe fn copy_evens<S: Simd>(dst: &mut [MaybeUninit<f32>], src: &[f32]) {
    let (len, lanes) = (dst.len(), S::LANES);
    // Vectors whose pair of source vectors lies inside `src`.
    let vectors = if len >= lanes && src.len() >= 2 * len {
        (0..len - lanes).step_by(lanes).chain(Some(len - lanes))
    } else {
        let whole = (src.len() / (2 * lanes)).min(len / lanes);
        (0..whole * lanes).step_by(lanes).chain(None)
    };
    let mut done = 0;
    for at in vectors {
        let pair = &src[2 * at..];
        // SAFETY: the caller's contract.
        unsafe { S::store(&mut dst[at..], S::evens(S::load(pair), S::load(&pair[lanes..]))) };
        done = at + lanes;
    }
    for (i, d) in dst.iter_mut().enumerate().skip(done) {
        d.write(src[2 * i]);
    }
}
