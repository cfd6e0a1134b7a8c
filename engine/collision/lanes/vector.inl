// The lane path's vectors and their primitives (part of collision_lanes_impl.hpp; inside
// qs::lanes' anonymous namespace). W doubles a register; every operation that needs an
// instruction of its own is defined once per instruction set below, in one group each (AVX-512,
// 8 lanes; AVX, 4; SSE2, 2; plain vector code for any other target), each primitive with the
// same meaning in every group. What they all share follows the groups.

constexpr int W = QS_LANES;
static_assert(W >= 2 && W <= static_cast<int>(kMaxLanes));
typedef double vd __attribute__((vector_size(W * 8)));
typedef long long vi __attribute__((vector_size(W * 8)));
typedef double vd_alias __attribute__((vector_size(W * 8), may_alias));
using Bits = unsigned;
constexpr Bits kAllLanes = (1u << W) - 1;

[[gnu::always_inline]] inline vi splat_i(long long x) {
    vi r = {};
    for (int l = 0; l < W; ++l) r[l] = x;
    return r;
}
[[gnu::always_inline]] inline vi lt(vd a, vd b) { return (vi)(a < b); }
[[gnu::always_inline]] inline vi le(vd a, vd b) { return (vi)(a <= b); }
[[gnu::always_inline]] inline vi gt(vd a, vd b) { return (vi)(a > b); }
[[gnu::always_inline]] inline vi ge(vd a, vd b) { return (vi)(a >= b); }
// m ? a : b per lane, in bit operations (m all ones or all zeros).
[[gnu::always_inline]] inline vd sel_bits(vi m, vd a, vd b) { return (vd)((m & (vi)a) | (~m & (vi)b)); }

// Each group defines:
//   splat(x): x in every lane. The intrinsics give one broadcast (from memory or a register);
//     GCC 12 builds the loop's vector with an unpack and an insert.
//   sel(m, a, b): m ? a : b per lane (m all ones or all zeros; the AVX blend reads the sign bit
//     alone).
//   minmax_pd<kMax>(x, y): MINPD (x, y) is (x < y) ? x : y and MAXPD (x, y) is (x > y) ? x : y,
//     NaNs and signed zeros included.
//   vsqrt(a): std::sqrt in every lane: SQRTPD rounds as SQRTSD does (correctly); GCC's
//     std::sqrt per lane kept a scalar square root and an errno check each.
//   bits(m): lane l's mask as bit l.
//   vtrunc(t): each lane truncated toward zero, for t in [0, 4096) (other lanes: any value).
//   store_cells(c, cell): cell[l] = c[l] as an integer, for whole c[l] below 2^31.
//   pair_from_rows(p, a, b): coordinates j and j + 1 of W configurations, from rows p(0) ..
//     p(W - 1) each already at j (a callable rather than an array of pointers, which GCC kept
//     in memory): two-double loads and unpacks instead of one insert per lane and coordinate
//     (with 8 lanes GCC had built each pair from sixteen inserts). Without a vector path:
//     false, and nothing loaded.
// AVX-512 goes through GCC's builtins with a full mask: its _mm512_min_pd (and the like) passes
// an undefined operand through that trips GCC 12's -Wmaybe-uninitialized.
#if defined(__AVX512F__) && QS_LANES == 8

[[gnu::always_inline]] inline vd splat(double x) { return (vd)_mm512_set1_pd(x); }
[[gnu::always_inline]] inline vd sel(vi m, vd a, vd b) { return sel_bits(m, a, b); }
template <bool kMax>
[[gnu::always_inline]] inline vd minmax_pd(vd x, vd y) {
#if defined(__clang__)
    return (vd)(kMax ? _mm512_max_pd((__m512d)x, (__m512d)y) : _mm512_min_pd((__m512d)x, (__m512d)y));
#else
    return (vd)(kMax ? __builtin_ia32_maxpd512_mask((__v8df)x, (__v8df)y, (__v8df)x, (__mmask8)-1, _MM_FROUND_CUR_DIRECTION)
                     : __builtin_ia32_minpd512_mask((__v8df)x, (__v8df)y, (__v8df)x, (__mmask8)-1, _MM_FROUND_CUR_DIRECTION));
#endif
}
[[gnu::always_inline]] inline vd vsqrt(vd a) {
#if defined(__clang__)
    return (vd)_mm512_sqrt_pd((__m512d)a);
#else
    return (vd)__builtin_ia32_sqrtpd512_mask((__v8df)a, (__v8df)a, (__mmask8)-1, _MM_FROUND_CUR_DIRECTION);
#endif
}
[[gnu::always_inline]] inline Bits bits(vi m) { return static_cast<Bits>(_mm512_test_epi64_mask((__m512i)m, (__m512i)m)); }
[[gnu::always_inline]] inline vd vtrunc(vd t) {
#if defined(__clang__)
    return (vd)_mm512_roundscale_pd((__m512d)t, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC);
#else  // GCC's builtin with a defined pass-through
    return (vd)__builtin_ia32_rndscalepd_mask((__v8df)t, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC, (__v8df)t, (__mmask8)-1,
                                              _MM_FROUND_CUR_DIRECTION);
#endif
}
[[gnu::always_inline]] inline void store_cells(vd c, std::uint32_t* cell) {
    // _mm256_cvttpd_epi32 on each half: GCC 12's _mm512_cvttpd_epi32 passes an undefined operand.
    _mm_storeu_si128(reinterpret_cast<__m128i*>(cell), _mm256_cvttpd_epi32((__m256d)__builtin_shufflevector(c, c, 0, 1, 2, 3)));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(cell + 4), _mm256_cvttpd_epi32((__m256d)__builtin_shufflevector(c, c, 4, 5, 6, 7)));
}
template <class Row>
[[gnu::always_inline]] inline bool pair_from_rows(const Row& p, vd& a, vd& b) {
    typedef double v4 __attribute__((vector_size(32)));
    const auto half = [](const double* x, const double* y) {
        return (v4)_mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(x)), _mm_loadu_pd(y), 1);
    };
    // Shuffles rather than _mm512_insertf64x4 and _mm512_unpack*_pd, whose undefined merge
    // source GCC 12 warns of; the same instructions.
    const vd even = __builtin_shufflevector(half(p(0), p(2)), half(p(4), p(6)), 0, 1, 2, 3, 4, 5, 6, 7);
    const vd odd = __builtin_shufflevector(half(p(1), p(3)), half(p(5), p(7)), 0, 1, 2, 3, 4, 5, 6, 7);
    a = __builtin_shufflevector(even, odd, 0, 8, 2, 10, 4, 12, 6, 14);
    b = __builtin_shufflevector(even, odd, 1, 9, 3, 11, 5, 13, 7, 15);
    return true;
}

#elif defined(__AVX__) && QS_LANES == 4

[[gnu::always_inline]] inline vd splat(double x) { return (vd)_mm256_set1_pd(x); }
[[gnu::always_inline]] inline vd sel(vi m, vd a, vd b) { return (vd)_mm256_blendv_pd((__m256d)b, (__m256d)a, (__m256d)m); }
template <bool kMax>
[[gnu::always_inline]] inline vd minmax_pd(vd x, vd y) {
    return (vd)(kMax ? _mm256_max_pd((__m256d)x, (__m256d)y) : _mm256_min_pd((__m256d)x, (__m256d)y));
}
[[gnu::always_inline]] inline vd vsqrt(vd a) { return (vd)_mm256_sqrt_pd((__m256d)a); }
[[gnu::always_inline]] inline Bits bits(vi m) { return static_cast<Bits>(_mm256_movemask_pd((__m256d)m)); }
[[gnu::always_inline]] inline vd vtrunc(vd t) { return (vd)_mm256_round_pd((__m256d)t, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC); }
[[gnu::always_inline]] inline void store_cells(vd c, std::uint32_t* cell) {
    _mm_storeu_si128(reinterpret_cast<__m128i*>(cell), _mm256_cvttpd_epi32((__m256d)c));
}
template <class Row>
[[gnu::always_inline]] inline bool pair_from_rows(const Row& p, vd& a, vd& b) {
    const __m256d r02 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p(0))), _mm_loadu_pd(p(2)), 1);
    const __m256d r13 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p(1))), _mm_loadu_pd(p(3)), 1);
    a = (vd)_mm256_unpacklo_pd(r02, r13);
    b = (vd)_mm256_unpackhi_pd(r02, r13);
    return true;
}

#elif defined(__SSE2__) && QS_LANES == 2

[[gnu::always_inline]] inline vd splat(double x) { return (vd)_mm_set1_pd(x); }
[[gnu::always_inline]] inline vd sel(vi m, vd a, vd b) { return sel_bits(m, a, b); }
template <bool kMax>
[[gnu::always_inline]] inline vd minmax_pd(vd x, vd y) {
    return (vd)(kMax ? _mm_max_pd((__m128d)x, (__m128d)y) : _mm_min_pd((__m128d)x, (__m128d)y));
}
[[gnu::always_inline]] inline vd vsqrt(vd a) { return (vd)_mm_sqrt_pd((__m128d)a); }
[[gnu::always_inline]] inline Bits bits(vi m) { return static_cast<Bits>(_mm_movemask_pd((__m128d)m)); }
[[gnu::always_inline]] inline vd vtrunc(vd t) { return (vd)_mm_cvtepi32_pd(_mm_cvttpd_epi32((__m128d)t)); }
[[gnu::always_inline]] inline void store_cells(vd c, std::uint32_t* cell) {
    _mm_storel_epi64(reinterpret_cast<__m128i*>(cell), _mm_cvttpd_epi32((__m128d)c));
}
template <class Row>
[[gnu::always_inline]] inline bool pair_from_rows(const Row& p, vd& a, vd& b) {
    const __m128d r0 = _mm_loadu_pd(p(0)), r1 = _mm_loadu_pd(p(1));
    a = (vd)_mm_unpacklo_pd(r0, r1);
    b = (vd)_mm_unpackhi_pd(r0, r1);
    return true;
}

#else  // plain vector code

[[gnu::always_inline]] inline vd splat(double x) {
    vd r = {};
    for (int l = 0; l < W; ++l) r[l] = x;
    return r;
}
[[gnu::always_inline]] inline vd sel(vi m, vd a, vd b) { return sel_bits(m, a, b); }
template <bool kMax>
[[gnu::always_inline]] inline vd minmax_pd(vd x, vd y) {
    return kMax ? sel(gt(x, y), x, y) : sel(lt(x, y), x, y);
}
[[gnu::always_inline]] inline vd vsqrt(vd a) {
    for (int l = 0; l < W; ++l) a[l] = std::sqrt(a[l]);
    return a;
}
[[gnu::always_inline]] inline Bits bits(vi m) {
    Bits b = 0;
    for (int l = 0; l < W; ++l) b |= static_cast<Bits>(m[l] != 0) << l;
    return b;
}
[[gnu::always_inline]] inline vd vtrunc(vd t) {
    for (int l = 0; l < W; ++l) t[l] = t[l] >= 0 && t[l] < 4096 ? static_cast<double>(static_cast<std::uint32_t>(t[l])) : 0;
    return t;
}
[[gnu::always_inline]] inline void store_cells(vd c, std::uint32_t* cell) {
    for (int l = 0; l < W; ++l) cell[l] = static_cast<std::uint32_t>(c[l]);
}
template <class Row>
[[gnu::always_inline]] inline bool pair_from_rows(const Row& p, vd& a, vd& b) {
    (void)p, (void)a, (void)b;
    return false;
}

#endif

// std::min(a, b) is (b < a) ? b : a and std::max(a, b) is (a < b) ? b : a: the instructions
// above with the operands swapped, one instruction instead of a compare and a blend.
[[gnu::always_inline]] inline vd vmin(vd a, vd b) { return minmax_pd<false>(b, a); }
[[gnu::always_inline]] inline vd vmax(vd a, vd b) { return minmax_pd<true>(b, a); }
[[gnu::always_inline]] inline vd vfabs(vd a) { return (vd)((vi)a & splat_i(0x7fffffffffffffffLL)); }

[[gnu::always_inline]] inline Bits below(int lane) { return (1u << lane) - 1; }

// What a block has decided of its lanes. kAll (a verdict for every configuration): a hit takes
// its own lane out. Else only the lowest hit is wanted, so a hit takes out the lanes above it as
// well, and `hit` holds at most one lane (the lowest found so far).
template <bool kAll>
struct Outcome {
    Bits alive;    // lanes neither hit nor cleared yet
    Bits hit = 0;  // lanes found in collision
    [[gnu::always_inline]] void record(Bits h) {  // h != 0, within alive
        if constexpr (kAll) {
            hit |= h;
            alive &= ~h;
        } else {
            const int l = __builtin_ctz(h);
            hit = 1u << l;
            alive &= below(l);
        }
    }
};
