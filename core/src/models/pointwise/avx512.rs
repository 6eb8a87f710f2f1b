//! The 1x1 convolution's tile on x86-64 with AVX-512F (which has fused multiply-add): six broadcast
//! values by thirty-two lanes (two 512-bit vectors), 12 accumulators of the 32 registers: the AVX2
//! tile at twice its width ([`super::x86`] writes both).

super::x86::x86_tile! {
    isa: Avx512, feature: "avx512f", vector: __m512, lanes: 16,
    zero: _mm512_setzero_ps, load: _mm512_loadu_ps, store: _mm512_storeu_ps, splat: _mm512_set1_ps,
    fmadd: _mm512_fmadd_ps, add: _mm512_add_ps, min: _mm512_min_ps, max: _mm512_max_ps,
}
