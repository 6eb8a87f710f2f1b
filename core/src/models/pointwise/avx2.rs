//! The 1x1 convolution's tile on x86-64 with AVX2 + FMA: six broadcast values by sixteen lanes (two
//! 256-bit vectors), 12 accumulators of the 16 registers ([`super::x86`] writes it).

super::x86::x86_tile! {
    isa: Avx2, feature: "avx2,fma", vector: __m256, lanes: 8,
    zero: _mm256_setzero_ps, load: _mm256_loadu_ps, store: _mm256_storeu_ps, splat: _mm256_set1_ps,
    fmadd: _mm256_fmadd_ps, add: _mm256_add_ps, min: _mm256_min_ps, max: _mm256_max_ps,
}
