// The lane path's body (see collision_lanes.hpp), included once per instruction set by
// collision_lanes_{sse2,avx2,avx512}.cpp with QS_LANES (lanes per register), QS_LANES_ENTRY and
// QS_LANES_ALL_ENTRY (the entry points' names) defined. Everything lives in an anonymous
// namespace: each of those translation units keeps its own copy, built for its own instruction
// set, and shares no code.
//
// Each function mirrors a scalar one (named in its comment) operation by operation, in the same
// order and with the same constants, so that every lane holds the bits the scalar path computes
// for that configuration: the verdicts are equal by construction, not by tolerance.
#include <cmath>
#include <cstring>
#include <type_traits>

#include "engine/collision/collision_lanes.hpp"

#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace qs::lanes {
namespace {

constexpr int W = QS_LANES;
static_assert(W >= 2 && W <= static_cast<int>(kMaxLanes));
typedef double vd __attribute__((vector_size(W * 8)));
typedef long long vi __attribute__((vector_size(W * 8)));
typedef double vd_alias __attribute__((vector_size(W * 8), may_alias));
using Bits = unsigned;
constexpr Bits kAllLanes = (1u << W) - 1;

constexpr double kSlack = 1 + 1e-12;  // np::kSlack

// The intrinsics give one broadcast (from memory or a register); GCC 12 builds the loop's
// vector with an unpack and an insert.
[[gnu::always_inline]] inline vd splat(double x) {
#if defined(__AVX512F__) && QS_LANES == 8
    return (vd)_mm512_set1_pd(x);
#elif defined(__AVX__) && QS_LANES == 4
    return (vd)_mm256_set1_pd(x);
#elif defined(__SSE2__) && QS_LANES == 2
    return (vd)_mm_set1_pd(x);
#else
    vd r = {};
    for (int l = 0; l < W; ++l) r[l] = x;
    return r;
#endif
}
[[gnu::always_inline]] inline vi splat_i(long long x) {
    vi r = {};
    for (int l = 0; l < W; ++l) r[l] = x;
    return r;
}
[[gnu::always_inline]] inline vi lt(vd a, vd b) { return (vi)(a < b); }
[[gnu::always_inline]] inline vi le(vd a, vd b) { return (vi)(a <= b); }
[[gnu::always_inline]] inline vi gt(vd a, vd b) { return (vi)(a > b); }
[[gnu::always_inline]] inline vi ge(vd a, vd b) { return (vi)(a >= b); }
// m ? a : b per lane (m all ones or all zeros; the AVX blend reads the sign bit alone).
[[gnu::always_inline]] inline vd sel(vi m, vd a, vd b) {
#if defined(__AVX__) && QS_LANES == 4
    return (vd)_mm256_blendv_pd((__m256d)b, (__m256d)a, (__m256d)m);
#else
    return (vd)((m & (vi)a) | (~m & (vi)b));
#endif
}
// MINPD (x, y) is (x < y) ? x : y and MAXPD (x, y) is (x > y) ? x : y, NaNs and signed zeros
// included. (AVX-512 through GCC's builtins with a full mask: its _mm512_min_pd passes an
// undefined operand through that trips GCC 12's -Wmaybe-uninitialized.)
template <bool kMax>
[[gnu::always_inline]] inline vd minmax_pd(vd x, vd y) {
#if defined(__AVX512F__) && QS_LANES == 8 && defined(__clang__)
    return (vd)(kMax ? _mm512_max_pd((__m512d)x, (__m512d)y) : _mm512_min_pd((__m512d)x, (__m512d)y));
#elif defined(__AVX512F__) && QS_LANES == 8
    return (vd)(kMax ? __builtin_ia32_maxpd512_mask((__v8df)x, (__v8df)y, (__v8df)x, (__mmask8)-1, _MM_FROUND_CUR_DIRECTION)
                     : __builtin_ia32_minpd512_mask((__v8df)x, (__v8df)y, (__v8df)x, (__mmask8)-1, _MM_FROUND_CUR_DIRECTION));
#elif defined(__AVX__) && QS_LANES == 4
    return (vd)(kMax ? _mm256_max_pd((__m256d)x, (__m256d)y) : _mm256_min_pd((__m256d)x, (__m256d)y));
#elif defined(__SSE2__) && QS_LANES == 2
    return (vd)(kMax ? _mm_max_pd((__m128d)x, (__m128d)y) : _mm_min_pd((__m128d)x, (__m128d)y));
#else
    return kMax ? sel(gt(x, y), x, y) : sel(lt(x, y), x, y);
#endif
}
// std::min(a, b) is (b < a) ? b : a and std::max(a, b) is (a < b) ? b : a: the instructions
// above with the operands swapped, one instruction instead of a compare and a blend.
[[gnu::always_inline]] inline vd vmin(vd a, vd b) { return minmax_pd<false>(b, a); }
[[gnu::always_inline]] inline vd vmax(vd a, vd b) { return minmax_pd<true>(b, a); }
// std::sqrt in every lane: SQRTPD rounds as SQRTSD does (correctly); GCC's std::sqrt per lane
// kept a scalar square root and an errno check each.
[[gnu::always_inline]] inline vd vsqrt(vd a) {
#if defined(__AVX512F__) && QS_LANES == 8 && defined(__clang__)
    return (vd)_mm512_sqrt_pd((__m512d)a);
#elif defined(__AVX512F__) && QS_LANES == 8
    return (vd)__builtin_ia32_sqrtpd512_mask((__v8df)a, (__v8df)a, (__mmask8)-1, _MM_FROUND_CUR_DIRECTION);
#elif defined(__AVX__) && QS_LANES == 4
    return (vd)_mm256_sqrt_pd((__m256d)a);
#elif defined(__SSE2__) && QS_LANES == 2
    return (vd)_mm_sqrt_pd((__m128d)a);
#else
    for (int l = 0; l < W; ++l) a[l] = std::sqrt(a[l]);
    return a;
#endif
}
[[gnu::always_inline]] inline vd vfabs(vd a) { return (vd)((vi)a & splat_i(0x7fffffffffffffffLL)); }

[[gnu::always_inline]] inline Bits bits(vi m) {
#if defined(__AVX512F__) && QS_LANES == 8
    return static_cast<Bits>(_mm512_test_epi64_mask((__m512i)m, (__m512i)m));
#elif defined(__AVX__) && QS_LANES == 4
    return static_cast<Bits>(_mm256_movemask_pd((__m256d)m));
#elif defined(__SSE2__) && QS_LANES == 2
    return static_cast<Bits>(_mm_movemask_pd((__m128d)m));
#else
    Bits b = 0;
    for (int l = 0; l < W; ++l) b |= static_cast<Bits>(m[l] != 0) << l;
    return b;
#endif
}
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

struct V3 {
    vd x, y, z;
};

// sin_cos (kinematics.hpp) in every lane; lanes outside [-4 pi, 4 pi] take std::sin and
// std::cos as the scalar function does.
[[gnu::always_inline]] inline void sin_cos(vd angle, vd& s, vd& c) {
    constexpr double kLimit = 4 * 3.141592653589793;
    constexpr double kTwoOverPi = 0.63661977236758134308;
    constexpr double kHalfPiHi = 1.57079632673412561417;
    constexpr double kHalfPiLo = 6.07710050650619224932e-11;
    constexpr double kRound = 6755399441055744.0;
    const vd t = angle * splat(kTwoOverPi) + splat(kRound);
    const vd k = t - splat(kRound);
    const vd r = (angle - k * splat(kHalfPiHi)) - k * splat(kHalfPiLo);
    const vd r2 = r * r;
    const vd sr = r + r * r2 * (splat(-1.0 / 6) + r2 * (splat(1.0 / 120) + r2 * (splat(-1.0 / 5040) + r2 * (splat(1.0 / 362880) +
                  r2 * (splat(-1.0 / 39916800) + r2 * (splat(1.0 / 6227020800) + r2 * splat(-1.0 / 1307674368000)))))));
    const vd cr = splat(1) + r2 * (splat(-0.5) + r2 * (splat(1.0 / 24) + r2 * (splat(-1.0 / 720) + r2 * (splat(1.0 / 40320) +
                  r2 * (splat(-1.0 / 3628800) + r2 * (splat(1.0 / 479001600) + r2 * (splat(-1.0 / 87178291200) +
                  r2 * splat(1.0 / 20922789888000))))))));
    // t = 1.5 * 2^52 + k with k an integer, |k| <= 8: its low mantissa bits are k's two's
    // complement bits, so they give static_cast<int>(k) & 3.
    const vi quadrant = (vi)t & splat_i(3);
    const vi odd = (vi)((quadrant & splat_i(1)) != splat_i(0));
    const vi upper = (vi)((quadrant & splat_i(2)) != splat_i(0));
    const vi flip_c = (vi)(quadrant == splat_i(1)) | (vi)(quadrant == splat_i(2));
    const vd a = sel(odd, cr, sr), b = sel(odd, sr, cr);
    s = sel(upper, -a, a);
    c = sel(flip_c, -b, b);
    const Bits in = bits(ge(angle, splat(-kLimit)) & le(angle, splat(kLimit)));
    if (in != kAllLanes) [[unlikely]] {
        for (int l = 0; l < W; ++l)
            if (!(in >> l & 1)) {
                s[l] = std::sin(angle[l]);
                c[l] = std::cos(angle[l]);
            }
    }
}

// rotate_sparse (kinematics.hpp) of a constant vector v by the rotation r (row major), plus p.
[[gnu::always_inline]] inline V3 rotate_sparse_add(const vd* r, const double* v, std::int8_t kind, const vd* p) {
    V3 o;
    switch (kind) {
        case 0: {
            const vd x = splat(v[0]);
            o = {r[0] * x, r[3] * x, r[6] * x};
            break;
        }
        case 1: {
            const vd y = splat(v[1]);
            o = {r[1] * y, r[4] * y, r[7] * y};
            break;
        }
        case 2: {
            const vd z = splat(v[2]);
            o = {r[2] * z, r[5] * z, r[8] * z};
            break;
        }
        case 3: o = {splat(0), splat(0), splat(0)}; break;
        default: {
            const vd x = splat(v[0]), y = splat(v[1]), z = splat(v[2]);
            o = {r[0] * x + r[1] * y + r[2] * z, r[3] * x + r[4] * y + r[5] * z, r[6] * x + r[7] * y + r[8] * z};
            break;
        }
    }
    return {o.x + p[0], o.y + p[1], o.z + p[2]};
}

// out = a * b for a constant b (Mat3 operator*).
[[gnu::always_inline]] inline void mat_mul_const(const vd* a, const double* b, vd* out) {
    vd c[9];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            c[3 * i + j] = a[3 * i] * splat(b[j]) + a[3 * i + 1] * splat(b[3 + j]) + a[3 * i + 2] * splat(b[6 + j]);
    for (int i = 0; i < 9; ++i) out[i] = c[i];
}

struct Frame3 {
    vd r[9], p[3];
};
struct Frame2 {
    vd m0, m1, m3, m4, x, y;
};

// detail::rotate_columns<K> in place.
template <int K>
[[gnu::always_inline]] inline void rotate_columns(vd* m, vd angle) {
    constexpr int u = (K + 1) % 3, v = (K + 2) % 3;
    vd s, c;
    sin_cos(angle, s, c);
    for (int i = 0; i < 3; ++i) {
        const vd a = m[3 * i + u], b = m[3 * i + v];
        m[3 * i + u] = c * a + s * b;
        m[3 * i + v] = c * b - s * a;
    }
}

// next_frame (kinematics.hpp), in place; joint(st) gives the lanes' coordinate of the step.
template <class Joint>
[[gnu::always_inline]] inline void next_frame(const Step& st, Frame3& f, const Joint& joint) {
    const V3 p = rotate_sparse_add(f.r, st.next_pos, st.next_sparsity, f.p);
    f.p[0] = p.x, f.p[1] = p.y, f.p[2] = p.z;
    if (st.next_rotates) mat_mul_const(f.r, st.next_rot, f.r);
    if (st.axis < 0) return;
    const vd angle = splat(st.sign) * joint(st);
    switch (st.axis) {
        case 0: rotate_columns<0>(f.r, angle); break;
        case 1: rotate_columns<1>(f.r, angle); break;
        default: rotate_columns<2>(f.r, angle); break;
    }
}

// NativeChecker::Impl::place2.
[[gnu::always_inline]] inline void place2(const Frame2& f, const double* v, std::int8_t kind, vd& x, vd& y) {
    switch (kind) {
        case 0: x = f.m0 * splat(v[0]) + f.x, y = f.m3 * splat(v[0]) + f.y; break;
        case 1: x = f.m1 * splat(v[1]) + f.x, y = f.m4 * splat(v[1]) + f.y; break;
        case 2:
        case 3: x = f.x, y = f.y; break;
        default:
            x = (f.m0 * splat(v[0]) + f.m1 * splat(v[1])) + f.x, y = (f.m3 * splat(v[0]) + f.m4 * splat(v[1])) + f.y;
            break;
    }
}

// NativeChecker::Impl::next_frame2, in place, in two parts: the new origin (which the reach
// test needs) and then the rotation (which needs the joint's sin_cos).
[[gnu::always_inline]] inline void next_origin2(const Step& st, Frame2& f) {
    vd x, y;
    place2(f, st.next_pos, st.next_sparsity, x, y);
    f.x = x, f.y = y;
}
template <class Joint>
[[gnu::always_inline]] inline void next_rotation2(const Step& st, Frame2& f, const Joint& joint) {
    if (st.next_rotates) {
        const double* b = st.next_rot;
        const vd m0 = f.m0 * splat(b[0]) + f.m1 * splat(b[3]);
        const vd m1 = f.m0 * splat(b[1]) + f.m1 * splat(b[4]);
        const vd m3 = f.m3 * splat(b[0]) + f.m4 * splat(b[3]);
        const vd m4 = f.m3 * splat(b[1]) + f.m4 * splat(b[4]);
        f.m0 = m0, f.m1 = m1, f.m3 = m3, f.m4 = m4;
    }
    if (st.axis < 0) return;
    vd sn, cs;
    sin_cos(splat(st.sign) * joint(st), sn, cs);
    const vd a0 = f.m0, b0 = f.m1, a1 = f.m3, b1 = f.m4;
    f.m0 = cs * a0 + sn * b0;
    f.m1 = cs * b0 - sn * a0;
    f.m3 = cs * a1 + sn * b1;
    f.m4 = cs * b1 - sn * a1;
}

enum : int { kOlx = 0, kOhx, kOly, kOhy, kOlz, kOhz };  // Model::boxes fields

// Field f of obstacle k's box, broadcast: from Model::boxes, or without it (the masks' scenes)
// from the SoA arrays.
[[gnu::always_inline]] inline vd box(const Model& m, std::uint32_t k, int f) {
    if (m.boxes) return *reinterpret_cast<const vd_alias*>(m.boxes + (k * kBoxFields + static_cast<std::size_t>(f)) * kMaxLanes);
    switch (f) {
        case kOlx: return splat(m.olx[k]);
        case kOhx: return splat(m.ohx[k]);
        case kOly: return splat(m.oly[k]);
        case kOhy: return splat(m.ohy[k]);
        case kOlz: return splat(m.olz[k]);
        default: return splat(m.ohz[k]);
    }
}

// NativeChecker::Impl::ball_clear: the lanes whose ball (c, r) misses every obstacle box.
// kPlanar: cz = 0, whose term the scalar function adds as +0 to a sum of absolute values (the
// same bits without it).
template <bool kPlanar>
[[gnu::always_inline]] inline Bits ball_clear(const Model& m, vd cx, vd cy, vd cz, double r) {
    if (r < 0) return kAllLanes;
    vd spread = vfabs(cx) + vfabs(cy);
    if constexpr (!kPlanar) spread = spread + vfabs(cz);
    const vd rr = splat(r) + splat(1e-9) * spread;
    const vd r2 = rr * rr;
    vi hit = splat_i(0);
    const vd zero = splat(0.0);
    for (std::uint32_t k = 0; k < m.obstacle_count; ++k) {
        const vd dx = vmax(vmax(box(m, k, kOlx) - cx, cx - box(m, k, kOhx)), zero);
        const vd dy = vmax(vmax(box(m, k, kOly) - cy, cy - box(m, k, kOhy)), zero);
        if constexpr (kPlanar) {
            hit |= le(dx * dx + dy * dy, r2);
        } else {
            const vd dz = vmax(vmax(box(m, k, kOlz) - cz, cz - box(m, k, kOhz)), zero);
            hit |= le(dx * dx + dy * dy + dz * dz, r2);
        }
    }
    return ~bits(hit) & kAllLanes;
}

// The frame-0 reach ball of a moving base (its position x, y and, for R3 and SE(3) bases, z):
// the lanes it clears, as block3 tests it first and the every-verdict sieve does (block2, planar
// only, calls ball_clear<true> itself).
[[gnu::always_inline]] inline Bits base_ball_clear(const Model& m, const Query& q, vd x, vd y, vd z) {
    if (q.planar) return ball_clear<true>(m, x, y, splat(0), q.reach[0]);
    const bool in_plane = q.base == kR2 || q.base == kSE2;  // coordinate 2, if any, is a heading
    return ball_clear<false>(m, x, y, in_plane ? splat(0) : z, q.reach[0]);
}

// A body's lane vectors in the scratch: a (3), b (3), box lo (3), hi (3), box pose rot (9), pos (3).
enum : int { kA = 0, kB = 3, kLo = 6, kHi = 9, kRot = 12, kPos = 21 };

// The bounds (collision.cpp) of a placed sphere or capsule.
[[gnu::always_inline]] inline void round_bounds(vd_alias* s, double radius) {
    const vd r = splat(radius);
    for (int a = 0; a < 3; ++a) {
        s[kLo + a] = vmin(s[kA + a], s[kB + a]) - r;
        s[kHi + a] = vmax(s[kA + a], s[kB + a]) + r;
    }
}

// NativeChecker::Impl::place_body2. Only the x and y bounds: every box of the planar path spans
// z = 0, so no planar test reads the z bounds. A sphere's bounds are its centre -+ r, which is
// what std::min and std::max of the centre with itself give.
[[gnu::always_inline]] inline void place_body2(const Body& b, const Frame2& f, vd_alias* s) {
    vd ax, ay;
    place2(f, b.a, b.sparse_a, ax, ay);
    const vd zero = splat(0), r = splat(b.radius);
    s[kA] = ax, s[kA + 1] = ay, s[kA + 2] = zero;
    if (b.kind == kCapsule) {
        vd bx, by;
        place2(f, b.b, b.sparse_b, bx, by);
        s[kB] = bx, s[kB + 1] = by, s[kB + 2] = zero;
        s[kLo] = vmin(ax, bx) - r, s[kLo + 1] = vmin(ay, by) - r;
        s[kHi] = vmax(ax, bx) + r, s[kHi + 1] = vmax(ay, by) + r;
    } else {
        s[kB] = ax, s[kB + 1] = ay, s[kB + 2] = zero;
        s[kLo] = ax - r, s[kLo + 1] = ay - r;
        s[kHi] = ax + r, s[kHi + 1] = ay + r;
    }
}

// NativeChecker::Impl::place_body.
[[gnu::always_inline]] inline void place_body(const Body& b, const Frame3& f, vd_alias* s) {
    if (b.kind == kBox) {
        vd rot[9];
        mat_mul_const(f.r, b.local_rot, rot);
        for (int i = 0; i < 9; ++i) s[kRot + i] = rot[i];
        const vd x = splat(b.local_pos[0]), y = splat(b.local_pos[1]), z = splat(b.local_pos[2]);
        const vd p[3] = {f.r[0] * x + f.r[1] * y + f.r[2] * z, f.r[3] * x + f.r[4] * y + f.r[5] * z,
                         f.r[6] * x + f.r[7] * y + f.r[8] * z};
        const vd hx = splat(b.half[0]), hy = splat(b.half[1]), hz = splat(b.half[2]);
        for (int a = 0; a < 3; ++a) {
            const vd pos = p[a] + f.p[a];
            s[kPos + a] = pos;
            const vd e = vfabs(rot[3 * a]) * hx + vfabs(rot[3 * a + 1]) * hy + vfabs(rot[3 * a + 2]) * hz;
            s[kLo + a] = pos - e;
            s[kHi + a] = pos + e;
        }
        return;
    }
    const V3 a = rotate_sparse_add(f.r, b.a, b.sparse_a, f.p);
    s[kA] = a.x, s[kA + 1] = a.y, s[kA + 2] = a.z;
    if (b.kind == kCapsule) {
        const V3 e = rotate_sparse_add(f.r, b.b, b.sparse_b, f.p);
        s[kB] = e.x, s[kB + 1] = e.y, s[kB + 2] = e.z;
    } else {
        s[kB] = a.x, s[kB + 1] = a.y, s[kB + 2] = a.z;
    }
    round_bounds(s, b.radius);
}

// One lane of a placed body, for the scalar narrow phase.
inline Shape lane_shape(const Body& b, const vd_alias* s, int l) {
    Shape o;
    o.kind = b.kind;
    for (int i = 0; i < 9; ++i) o.rot[i] = s[kRot + i][l];
    for (int a = 0; a < 3; ++a) {
        o.pos[a] = s[kPos + a][l];
        o.a[a] = s[kA + a][l];
        o.b[a] = s[kB + a][l];
        o.half[a] = b.half[a];
    }
    o.radius = b.radius;
    return o;
}


// np::point_segment_sq(p, a, b) for points and segments of the lanes.
[[gnu::always_inline]] inline vd point_segment_sq(const V3& p, const V3& a, const V3& b) {
    const vd dx = b.x - a.x, dy = b.y - a.y, dz = b.z - a.z;
    const vd wx = p.x - a.x, wy = p.y - a.y, wz = p.z - a.z;
    const vd dd = dx * dx + dy * dy + dz * dz;
    const vd t0 = (wx * dx + wy * dy + wz * dz) / dd;
    const vd t1 = sel(lt(t0, splat(0.0)), splat(0.0), sel(gt(t0, splat(1.0)), splat(1.0), t0));
    const vd t = sel(gt(dd, splat(0.0)), t1, splat(0.0));
    const vd ex = wx - t * dx, ey = wy - t * dy, ez = wz - t * dz;
    return ex * ex + ey * ey + ez * ez;
}

// The same for a constant point and the segment of a placed body (a = b for a sphere).
[[gnu::always_inline]] inline vd point_segment_sq(const double* p, const vd_alias* s) {
    return point_segment_sq(V3{splat(p[0]), splat(p[1]), splat(p[2])}, V3{s[kA], s[kA + 1], s[kA + 2]},
                            V3{s[kB], s[kB + 1], s[kB + 2]});
}

// np::segment_segment_sq in the lanes, operation by operation: the interior critical point
// where its conditions hold, else the least of the four end point distances.
[[gnu::always_inline]] inline vd segment_segment_sq(const V3& a0, const V3& a1, const V3& b0, const V3& b1) {
    const V3 d1{a1.x - a0.x, a1.y - a0.y, a1.z - a0.z}, d2{b1.x - b0.x, b1.y - b0.y, b1.z - b0.z};
    const V3 r{a0.x - b0.x, a0.y - b0.y, a0.z - b0.z};
    const auto dot = [](const V3& u, const V3& v) { return u.x * v.x + u.y * v.y + u.z * v.z; };
    const vd a = dot(d1, d1), e = dot(d2, d2);
    const V3 n{d1.y * d2.z - d1.z * d2.y, d1.z * d2.x - d1.x * d2.z, d1.x * d2.y - d1.y * d2.x};
    const vd denom = dot(n, n);
    const vd zero = splat(0.0), one = splat(1.0);
    const vi well = gt(denom, splat(1e-24) * a * e) & gt(a, zero) & gt(e, zero);
    const vd b = dot(d1, d2), c = dot(d1, r), f = dot(d2, r);
    const vd sp = (b * f - c * e) / denom;
    const vd tp = (a * f - b * c) / denom;
    const vi inner = well & gt(sp, zero) & lt(sp, one) & gt(tp, zero) & lt(tp, one);
    const V3 g{(r.x + sp * d1.x) - tp * d2.x, (r.y + sp * d1.y) - tp * d2.y, (r.z + sp * d1.z) - tp * d2.z};
    vd m = point_segment_sq(a0, b0, b1);
    m = vmin(m, point_segment_sq(a1, b0, b1));
    m = vmin(m, point_segment_sq(b0, a0, a1));
    m = vmin(m, point_segment_sq(b1, a0, a1));
    return sel(inner, dot(g, g), m);
}

// The lanes in `lanes` where body b (placed in s) overlaps obstacle k, as the scalar overlap()
// decides: the cheap shortcuts of its first test in the lanes, the rest per lane in the scalar
// function itself. Unless kAll, only the lowest hit matters to the caller, and lanes above a
// certain hit are not sent to the scalar test.
// The lanes of `maybe` in increasing order through the scalar exact test: the lanes that hit
// (kAll), or the lowest one (the lanes above it do not matter), or 0. Out of line: most
// candidates are decided by the shortcuts in the lanes.
template <bool kAll>
[[gnu::noinline]] inline Bits exact_scalar(const Model& m, const Body& b, const vd_alias* s, std::uint32_t k, Bits maybe) {
    Bits yes = 0;
    for (; maybe; maybe &= maybe - 1) {
        const int l = __builtin_ctz(maybe);
        if (m.obstacle_exact(m.context, lane_shape(b, s, l), k)) {
            yes |= 1u << l;
            if constexpr (!kAll) break;
        }
    }
    return yes;
}

template <bool kPlanar, bool kAll = false>
[[gnu::always_inline]] inline Bits exact_obstacle(const Model& m, const Body& b, const vd_alias* s, std::uint32_t k,
                                                  Bits lanes) {
    const Obstacle& o = m.obstacles[k];
    Bits yes = 0, maybe = lanes;
    if (b.kind != kBox && o.kind == kBox) {
        const double limit = b.radius;
        if constexpr (kPlanar) {
            // np::segment_box_within_planar up to its piecewise minimisation.
            const vd px = splat(o.pos[0]), py = splat(o.pos[1]);
            const vd ax = s[kA] - px, ay = s[kA + 1] - py;
            vd pax = ax, pay = ay;
            if (!o.aligned) pax = splat(o.rot[0]) * ax + splat(o.rot[3]) * ay, pay = splat(o.rot[1]) * ax + splat(o.rot[4]) * ay;
            const double gxs = (o.half[0] + limit) * kSlack, gys = (o.half[1] + limit) * kSlack;
            const vd gx = splat(gxs), gy = splat(gys), hx = splat(o.half[0]), hy = splat(o.half[1]), zero = splat(0);
            // The scalar out(v, h) is e * e with e = v + h below -h, v - h above h, else 0: here
            // max(0, |v| - h), which is e up to its sign (rounding is symmetric), 0 in between
            // (|v| - h <= 0 there) and, as std::max(0.0, x), 0 for a NaN as the scalar e is.
            const auto out = [zero](vd v, vd h) {
                const vd e = vmax(zero, vfabs(v) - h);
                return e * e;
            };
            const vd l2 = splat(limit * limit);
            vi apart, touch;
            if (b.kind == kSphere) {  // a = b: min and max of an end with itself are that end
                apart = gt(vfabs(pax), gx) | gt(vfabs(pay), gy);  // pax > gx || pax < -gx, for NaNs too
                touch = le(out(pax, hx) + out(pay, hy), l2);
            } else {
                const vd bx = s[kB] - px, by = s[kB + 1] - py;
                vd pbx = bx, pby = by;
                if (!o.aligned)
                    pbx = splat(o.rot[0]) * bx + splat(o.rot[3]) * by, pby = splat(o.rot[1]) * bx + splat(o.rot[4]) * by;
                const vd ngx = splat(-gxs), ngy = splat(-gys);
                apart = gt(vmin(pax, pbx), gx) | lt(vmax(pax, pbx), ngx) | gt(vmin(pay, pby), gy) | lt(vmax(pay, pby), ngy);
                touch = le(out(pax, hx) + out(pay, hy), l2) | le(out(pbx, hx) + out(pby, hy), l2);
            }
            const Bits no = bits(apart) & lanes;
            yes = bits(touch) & lanes & ~no;
            maybe = lanes & ~no & ~yes;
        } else if (!m.world_planar) {
            // np::segment_box_within_radii up to its piecewise minimisation: the sphere
            // shortcuts, then (thin boxes, such as walls, are decided by neither) the slab test
            // and the end point test in the box frame.
            const vd c2 = point_segment_sq(o.pos, s);
            const double outer = (limit + o.outer) * kSlack;
            const double inner = (limit + o.inner) / kSlack;
            Bits no = bits(gt(c2, splat(outer * outer))) & lanes;
            yes = bits(le(c2, splat(inner * inner))) & lanes & ~no;
            maybe = lanes & ~no & ~yes;
            if (maybe) {
                // to_local (narrowphase.hpp); for a box whose rotation is the identity its
                // products with 1 and 0 give w itself (up to the sign of a zero).
                vd la[3], lb[3];
                const vd wa[3] = {s[kA] - splat(o.pos[0]), s[kA + 1] - splat(o.pos[1]), s[kA + 2] - splat(o.pos[2])};
                const vd wb[3] = {s[kB] - splat(o.pos[0]), s[kB + 1] - splat(o.pos[1]), s[kB + 2] - splat(o.pos[2])};
                for (int a = 0; a < 3; ++a) {
                    if (o.aligned) {
                        la[a] = wa[a], lb[a] = wb[a];
                    } else {
                        const vd r0 = splat(o.rot[a]), r1 = splat(o.rot[3 + a]), r2 = splat(o.rot[6 + a]);
                        la[a] = r0 * wa[0] + r1 * wa[1] + r2 * wa[2];
                        lb[a] = r0 * wb[0] + r1 * wb[1] + r2 * wb[2];
                    }
                }
                vi apart = splat_i(0);
                for (int a = 0; a < 3; ++a) {
                    const double g = (o.half[a] + limit) * kSlack;
                    apart |= gt(vmin(la[a], lb[a]), splat(g)) | lt(vmax(la[a], lb[a]), splat(-g));
                }
                no = bits(apart) & maybe;
                maybe &= ~no;
                if (maybe) {
                    const auto out = [](vd v, double hv) {
                        const vd h = splat(hv), nh = splat(-hv);
                        const vd e = sel(lt(v, nh), v + h, sel(gt(v, h), v - h, splat(0.0)));
                        return e * e;
                    };
                    const vd l2 = splat(limit * limit);
                    const vd da = out(la[0], o.half[0]) + out(la[1], o.half[1]) + out(la[2], o.half[2]);
                    const vd db = out(lb[0], o.half[0]) + out(lb[1], o.half[1]) + out(lb[2], o.half[2]);
                    yes |= bits(le(da, l2) | le(db, l2)) & maybe;
                    maybe &= ~yes;
                }
            }
        }
    } else if (b.kind == kCapsule && o.kind == kSphere) {
        // np::overlap's capsule-sphere test, whole (the planar snake's disks sent every
        // candidate lane to the scalar test).
        const double r = b.radius + o.radius;
        yes = bits(le(point_segment_sq(o.pos, s), splat(r * r))) & lanes;
        maybe = 0;
    }
    // Unless every verdict is wanted, lanes above the lowest certain hit do not matter.
    if (!kAll && yes) maybe &= below(__builtin_ctz(yes));
    if (maybe) [[unlikely]] yes |= exact_scalar<kAll>(m, b, s, k, maybe);
    return yes;
}

// exact_obstacle for one lane l of a sphere or capsule body against a box in space, in scalar
// code: ObstacleMode::Cells tests lane by lane, and the vector form spent a register's work on one
// lane. The stages of np::segment_box_within_radii up to its piecewise minimisation (which the
// scalar function itself decides), each with the same operations, the end point test moved
// first.
inline bool exact_box_one(const Model& m, const Body& b, const vd_alias* s, std::uint32_t k, int l) {
    const Obstacle& o = m.obstacles[k];
    const double limit = b.radius;
    const double a[3] = {s[kA][l], s[kA + 1][l], s[kA + 2][l]}, e[3] = {s[kB][l], s[kB + 1][l], s[kB + 2][l]};
    double la[3], lb[3];
    const double wa[3] = {a[0] - o.pos[0], a[1] - o.pos[1], a[2] - o.pos[2]};
    const double wb[3] = {e[0] - o.pos[0], e[1] - o.pos[1], e[2] - o.pos[2]};
    for (int i = 0; i < 3; ++i) {
        if (o.aligned) {
            la[i] = wa[i], lb[i] = wb[i];
        } else {
            la[i] = o.rot[i] * wa[0] + o.rot[3 + i] * wa[1] + o.rot[6 + i] * wa[2];
            lb[i] = o.rot[i] * wb[0] + o.rot[3 + i] * wb[1] + o.rot[6 + i] * wb[2];
        }
    }
    // The end point test first: on spatial_snake.qs it decides most of the pairs that get here
    // (all of them hits) and needs no division. Every stage is certain (the sphere shortcuts
    // and the slab test by their 1e-12 slack, the end point test exactly), so their order
    // changes no verdict: a pair one stage decides, no other stage decides the other way.
    // out(v, h) as max(0, |v| - h), squared: the scalar e up to its sign, with no branch.
    const auto out = [](double v, double hv) {
        const double d = std::max(0.0, std::fabs(v) - hv);
        return d * d;
    };
    const double l2 = limit * limit;
    if (out(la[0], o.half[0]) + out(la[1], o.half[1]) + out(la[2], o.half[2]) <= l2 ||
        out(lb[0], o.half[0]) + out(lb[1], o.half[1]) + out(lb[2], o.half[2]) <= l2)
        return true;
    double c2;
    {  // np::point_segment_sq(box centre, a, e)
        const double dx = e[0] - a[0], dy = e[1] - a[1], dz = e[2] - a[2];
        const double wx = o.pos[0] - a[0], wy = o.pos[1] - a[1], wz = o.pos[2] - a[2];
        const double dd = dx * dx + dy * dy + dz * dz;
        double t = 0.0;
        if (dd > 0) {
            t = (wx * dx + wy * dy + wz * dz) / dd;
            t = t < 0 ? 0 : (t > 1 ? 1 : t);
        }
        const double ex = wx - t * dx, ey = wy - t * dy, ez = wz - t * dz;
        c2 = ex * ex + ey * ey + ez * ez;
    }
    const double outer = (limit + o.outer) * kSlack;
    if (c2 > outer * outer) return false;
    const double inner = (limit + o.inner) / kSlack;
    if (c2 <= inner * inner) return true;
    for (int i = 0; i < 3; ++i) {
        const double g = (o.half[i] + limit) * kSlack;
        if ((lb[i] < la[i] ? lb[i] : la[i]) > g || (la[i] < lb[i] ? lb[i] : la[i]) < -g) return false;  // std::min, std::max
    }
    // la, lb are to_local's values (an aligned box's only up to the sign of a zero, which
    // neither the squares nor the comparisons there see).
    return m.segment_box_rest(la, lb, o.half, limit);
}

// Obstacle k against the lanes of body b still in `lanes`; drops the lanes hit (kAll), or every
// lane from the lowest hit up.
// kPlanar: every box, the bodies' (place_body2) and the obstacles', spans z = 0
// (NativeChecker::Impl::planar), so the z overlap is certain.
// exact_obstacle<false> stays out of line: inlined, it made the block slower at the same
// instruction count (BENCHMARKS.md, "Collision throughput").
template <bool kAll>
[[gnu::noinline]] inline Bits exact_obstacle3(const Model& m, const Body& b, const vd_alias* s, std::uint32_t k, Bits lanes) {
    return exact_obstacle<false, kAll>(m, b, s, k, lanes);
}

// The lanes where body b's box (placed in s) meets box k of Model::boxes (overlaps, broadphase.hpp).
template <bool kPlanar>
[[gnu::always_inline]] inline Bits box_meets(const Model& m, const vd_alias* s, std::uint32_t k) {
    vi over = le(box(m, k, kOlx), s[kHi]) & le(s[kLo], box(m, k, kOhx)) & le(box(m, k, kOly), s[kHi + 1]) &
              le(s[kLo + 1], box(m, k, kOhy));
    if constexpr (!kPlanar) over &= le(box(m, k, kOlz), s[kHi + 2]) & le(s[kLo + 2], box(m, k, kOhz));
    return bits(over);
}

template <bool kPlanar, bool kAll>
[[gnu::always_inline]] inline void test_obstacle(const Model& m, const Body& b, const vd_alias* s, std::uint32_t k,
                                                 Bits& lanes) {
    const Bits cand = box_meets<kPlanar>(m, s, k) & lanes;
    if (!cand) return;
    const Bits yes = kPlanar ? exact_obstacle<true, kAll>(m, b, s, k, cand) : exact_obstacle3<kAll>(m, b, s, k, cand);
    if (yes) lanes &= kAll ? ~yes : below(__builtin_ctz(yes));
}

// NearCells::cell_of in every lane: the lanes whose point lies in the cells, their cells in
// `cell`. The truncated coordinates are integers below 4096 and their combination below 2^17,
// exact in doubles: the scalar function's unsigned arithmetic.
[[gnu::always_inline]] inline Bits near_cells(const Near& n, vd x, vd y, vd z, std::uint32_t* cell) {
    const vd tx = (x - splat(n.lo[0])) * splat(n.inv[0]), ty = (y - splat(n.lo[1])) * splat(n.inv[1]),
             tz = (z - splat(n.lo[2])) * splat(n.inv[2]);
    const vd zero = splat(0.0);
    const vi in = ge(tx, zero) & lt(tx, splat(n.limit[0])) & ge(ty, zero) & lt(ty, splat(n.limit[1])) & ge(tz, zero) &
                  lt(tz, splat(n.limit[2]));
    // Lanes outside give any value here (they are not read).
#if defined(__AVX512F__) && QS_LANES == 8 && defined(__clang__)
    const auto trunc = [](vd t) { return (vd)_mm512_roundscale_pd((__m512d)t, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC); };
#elif defined(__AVX512F__) && QS_LANES == 8  // GCC's builtin with a defined pass-through (see minmax_pd)
    const auto trunc = [](vd t) {
        return (vd)__builtin_ia32_rndscalepd_mask((__v8df)t, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC, (__v8df)t, (__mmask8)-1,
                                                  _MM_FROUND_CUR_DIRECTION);
    };
#elif defined(__AVX__) && QS_LANES == 4
    const auto trunc = [](vd t) { return (vd)_mm256_round_pd((__m256d)t, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC); };
#elif defined(__SSE2__) && QS_LANES == 2
    const auto trunc = [](vd t) { return (vd)_mm_cvtepi32_pd(_mm_cvttpd_epi32((__m128d)t)); };
#else
    const auto trunc = [](vd t) {
        for (int l = 0; l < W; ++l) t[l] = t[l] >= 0 && t[l] < 4096 ? static_cast<double>(static_cast<std::uint32_t>(t[l])) : 0;
        return t;
    };
#endif
    const vd c = (trunc(tz) * splat(n.n[1]) + trunc(ty)) * splat(n.n[0]) + trunc(tx);
#if defined(__AVX512F__) && QS_LANES == 8
    // _mm256_cvttpd_epi32 on each half: GCC 12's _mm512_cvttpd_epi32 passes an undefined operand.
    _mm_storeu_si128(reinterpret_cast<__m128i*>(cell), _mm256_cvttpd_epi32((__m256d)__builtin_shufflevector(c, c, 0, 1, 2, 3)));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(cell + 4), _mm256_cvttpd_epi32((__m256d)__builtin_shufflevector(c, c, 4, 5, 6, 7)));
#elif defined(__AVX__) && QS_LANES == 4
    _mm_storeu_si128(reinterpret_cast<__m128i*>(cell), _mm256_cvttpd_epi32((__m256d)c));
#elif defined(__SSE2__) && QS_LANES == 2
    _mm_storel_epi64(reinterpret_cast<__m128i*>(cell), _mm_cvttpd_epi32((__m128d)c));
#else
    for (int l = 0; l < W; ++l) cell[l] = static_cast<std::uint32_t>(c[l]);
#endif
    return bits(in);
}

// Lane l's body box (kLo, kHi) in the layout of Near::box4.
#if defined(__AVX__)
struct LaneBox {
    __m256d lo, hi;
};
[[gnu::always_inline]] inline LaneBox lane_box(const vd_alias* s, int l) {
    return {_mm256_setr_pd(s[kLo][l], s[kLo + 1][l], s[kLo + 2][l], 0.0), _mm256_setr_pd(s[kHi][l], s[kHi + 1][l], s[kHi + 2][l], 0.0)};
}
// overlaps (broadphase.hpp): lo <= hi on every axis both ways (false for NaNs, as <= is).
[[gnu::always_inline]] inline bool box4_meets(const LaneBox& b, const double* o) {
    const __m256d m = _mm256_and_pd(_mm256_cmp_pd(_mm256_load_pd(o), b.hi, _CMP_LE_OQ),
                                    _mm256_cmp_pd(b.lo, _mm256_load_pd(o + 4), _CMP_LE_OQ));
    return _mm256_movemask_pd(m) == 15;
}
#elif defined(__SSE2__)
struct LaneBox {
    __m128d lo_xy, lo_z, hi_xy, hi_z;
};
[[gnu::always_inline]] inline LaneBox lane_box(const vd_alias* s, int l) {
    return {_mm_setr_pd(s[kLo][l], s[kLo + 1][l]), _mm_setr_pd(s[kLo + 2][l], 0.0), _mm_setr_pd(s[kHi][l], s[kHi + 1][l]),
            _mm_setr_pd(s[kHi + 2][l], 0.0)};
}
[[gnu::always_inline]] inline bool box4_meets(const LaneBox& b, const double* o) {
    const __m128d xy = _mm_and_pd(_mm_cmple_pd(_mm_load_pd(o), b.hi_xy), _mm_cmple_pd(b.lo_xy, _mm_load_pd(o + 4)));
    const __m128d z = _mm_and_pd(_mm_cmple_pd(_mm_load_pd(o + 2), b.hi_z), _mm_cmple_pd(b.lo_z, _mm_load_pd(o + 6)));
    return _mm_movemask_pd(_mm_and_pd(xy, z)) == 3;
}
#else
struct LaneBox {
    double lo[3], hi[3];
};
inline LaneBox lane_box(const vd_alias* s, int l) {
    return {{s[kLo][l], s[kLo + 1][l], s[kLo + 2][l]}, {s[kHi][l], s[kHi + 1][l], s[kHi + 2][l]}};
}
inline bool box4_meets(const LaneBox& b, const double* o) {
    return o[0] <= b.hi[0] && b.lo[0] <= o[4] && o[1] <= b.hi[1] && b.lo[1] <= o[5] && o[2] <= b.hi[2] && b.lo[2] <= o[6];
}
#endif

// The lanes (of `lanes`) where body b hits an obstacle (kAll), or the lowest of them; 0 for none.
template <bool kPlanar, bool kAll>
[[gnu::always_inline]] inline Bits hit_obstacle(const Model& m, const Body& b, const vd_alias* s, Bits lanes) {
    const Bits start = lanes;
    if (m.obstacle_mode == ObstacleMode::Scan && !m.group_count) {
        for (std::uint32_t k = 0; k < m.obstacle_count && lanes; ++k) test_obstacle<kPlanar, kAll>(m, b, s, k, lanes);
    } else if (m.obstacle_mode == ObstacleMode::Scan) {
        for (std::uint32_t g = 0; g < m.group_count && lanes; ++g) {
            const std::uint32_t first = m.group_begin[g], end = m.group_begin[g + 1];
            if (end - first > 1 && !(box_meets<kPlanar>(m, s, m.obstacle_count + g) & lanes)) continue;
            for (std::uint32_t j = first; j < end && lanes; ++j)
                test_obstacle<kPlanar, kAll>(m, b, s, m.group_member[j], lanes);
        }
    } else if (m.obstacle_mode == ObstacleMode::Cells) {
        // Lane by lane, lowest first: a lane's first hit decides it (and, unless kAll, the
        // block's answer). The centre as
        // NativeChecker::Impl::centre computes it, its cell as NearCells::cell_of, in the lanes.
        const vd half = splat(0.5);
        const vd cx = b.kind == kBox ? s[kPos] : half * (s[kA] + s[kB]);
        const vd cy = b.kind == kBox ? s[kPos + 1] : half * (s[kA + 1] + s[kB + 1]);
        const vd cz = b.kind == kBox ? s[kPos + 2] : half * (s[kA + 2] + s[kB + 2]);
        const Near& n = m.near;
        const Near::Lists& li = n.lists[b.near_class];
        std::uint32_t cell[W];
        const Bits in = near_cells(n, cx, cy, cz, cell) & lanes;
        // Outside the cells: no obstacle beyond far_lo, far_hi, else every obstacle.
        Bits every = lanes & ~in;
        if (every) {
            const vi far = lt(cx, splat(li.far_lo[0])) | gt(cx, splat(li.far_hi[0])) | lt(cy, splat(li.far_lo[1])) |
                           gt(cy, splat(li.far_hi[1])) | lt(cz, splat(li.far_lo[2])) | gt(cz, splat(li.far_hi[2]));
            every &= ~bits(far);
        }
        const bool box_one = b.kind != kBox && !m.world_planar;
        Bits hits = 0;
        for (Bits r = in | every; r; r &= r - 1) {
            const int l = __builtin_ctz(r);
            const std::uint32_t c = in >> l & 1 ? cell[l] : n.outside + 1;
            std::uint32_t j = li.start[c];
            const std::uint32_t e = li.start[c + 1];
            if (j == e) continue;  // many cells list nothing
            const LaneBox lb = lane_box(s, l);
            for (; j < e; ++j) {
                const std::uint32_t k = li.items[j];
                // overlaps(body_box, obstacle box) (broadphase.hpp), then the exact test.
                if (!box4_meets(lb, n.box4 + 8 * k)) continue;
                if (box_one && m.obstacles[k].kind == kBox ? exact_box_one(m, b, s, k, l)
                                                           : exact_obstacle<kPlanar>(m, b, s, k, 1u << l) != 0) {
                    if constexpr (!kAll) return 1u << l;
                    hits |= 1u << l;
                    break;
                }
            }
        }
        return hits;
    } else {
        // The candidates of the lanes' union box (any box holding theirs gives a superset; the
        // lanes' own boxes are tested in test_obstacle), reduced across the register in log2(W)
        // shuffles rather than lane by lane.
        // A NaN lane is left out as the lane by lane loop left it out (its box tests fail).
        vi bit = {};
        for (int l = 0; l < W; ++l) bit[l] = 1LL << l;
        const vi on = (vi)((splat_i(static_cast<long long>(lanes)) & bit) != splat_i(0));
        double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
        for (int a = 0; a < (kPlanar ? 2 : 3); ++a) {  // planar: no z bounds (place_body2), masks of x and y
            vd vlo = sel(on & (vi)(s[kLo + a] == s[kLo + a]), s[kLo + a], splat(INFINITY));
            vd vhi = sel(on & (vi)(s[kHi + a] == s[kHi + a]), s[kHi + a], splat(-INFINITY));
#if QS_LANES == 8
            vlo = vmin(vlo, __builtin_shufflevector(vlo, vlo, 4, 5, 6, 7, 0, 1, 2, 3));
            vhi = vmax(vhi, __builtin_shufflevector(vhi, vhi, 4, 5, 6, 7, 0, 1, 2, 3));
#endif
#if QS_LANES == 8
            vlo = vmin(vlo, __builtin_shufflevector(vlo, vlo, 2, 3, 0, 1, 6, 7, 4, 5));
            vhi = vmax(vhi, __builtin_shufflevector(vhi, vhi, 2, 3, 0, 1, 6, 7, 4, 5));
#elif QS_LANES == 4
            vlo = vmin(vlo, __builtin_shufflevector(vlo, vlo, 2, 3, 0, 1));
            vhi = vmax(vhi, __builtin_shufflevector(vhi, vhi, 2, 3, 0, 1));
#endif
            lo[a] = vlo[0] < vlo[1] ? vlo[0] : vlo[1];
            hi[a] = vhi[0] > vhi[1] ? vhi[0] : vhi[1];
        }
        // AxisMasks::any_impl for one word, here rather than through a callback.
        const Masks& mk = m.masks;
        const auto bin = [&](double v, int a) {  // AxisMasks::bin: std::min(std::max(0.0, t), 63.0)
            double t = (v - mk.lo[a]) * mk.inv[a];
            t = 0.0 < t ? t : 0.0;
            t = double{kMaskBins - 1} < t ? double{kMaskBins - 1} : t;
            return static_cast<std::uint32_t>(t);
        };
        std::uint64_t cand = mk.all;
        for (int a = 0; a < mk.axes; ++a)
            cand &= mk.starts[a * kMaskBins + bin(hi[a], a)] & mk.ends[a * kMaskBins + bin(lo[a], a)];
        for (; cand && lanes; cand &= cand - 1)
            test_obstacle<kPlanar, kAll>(m, b, s, static_cast<std::uint32_t>(__builtin_ctzll(cand)), lanes);
    }
    // kAll: the lanes gone are those hit; else every lane from the lowest hit up.
    const Bits gone = start & ~lanes;
    return kAll ? gone : gone & (0u - gone);
}

// Coordinates j and j + 1 of W configurations, from rows p(0) .. p(W - 1) each already at j (a
// callable rather than an array of pointers, which GCC kept in memory): two-double loads and
// unpacks instead of one insert per lane and coordinate (with 8 lanes GCC had built each pair
// from sixteen inserts). Without a vector path: false, and nothing loaded.
template <class Row>
[[gnu::always_inline]] inline bool pair_from_rows(const Row& p, vd& a, vd& b) {
#if defined(__AVX512F__) && QS_LANES == 8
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
#elif defined(__AVX__) && QS_LANES == 4
    const __m256d r02 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p(0))), _mm_loadu_pd(p(2)), 1);
    const __m256d r13 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p(1))), _mm_loadu_pd(p(3)), 1);
    a = (vd)_mm256_unpacklo_pd(r02, r13);
    b = (vd)_mm256_unpackhi_pd(r02, r13);
    return true;
#elif defined(__SSE2__) && QS_LANES == 2
    const __m128d r0 = _mm_loadu_pd(p(0)), r1 = _mm_loadu_pd(p(1));
    a = (vd)_mm_unpacklo_pd(r0, r1);
    b = (vd)_mm_unpackhi_pd(r0, r1);
    return true;
#else
    (void)p, (void)a, (void)b;
    return false;
#endif
}

// A block's configurations: coordinate j of each lane. Lanes past the batch's end repeat its
// last configuration (their verdicts are ignored).
struct Configs {
    const double* base;
    std::size_t stride, valid;

    Configs(const Query& q, std::size_t c0)
        : base(q.configs + c0 * q.stride), stride(q.stride),
          valid(q.count - c0 < static_cast<std::size_t>(W) ? q.count - c0 : W) {}
    [[nodiscard]] bool full() const { return valid == static_cast<std::size_t>(W); }
    [[gnu::always_inline]] vd load(std::size_t j) const {
        vd v = {};
        if (full()) {
            for (int l = 0; l < W; ++l) v[l] = base[static_cast<std::size_t>(l) * stride + j];
        } else {
            for (int l = 0; l < W; ++l)
                v[l] = base[(static_cast<std::size_t>(l) < valid ? static_cast<std::size_t>(l) : valid - 1) * stride + j];
        }
        return v;
    }
    // Coordinates j and j + 1 (j + 1 < stride) together (pair_from_rows).
    [[gnu::always_inline]] void load_pair(std::size_t j, vd& a, vd& b) const {
        if (full()) {
            if (pair_from_rows([&](std::size_t l) { return base + l * stride + j; }, a, b)) return;
        }
        a = load(j), b = load(j + 1);
    }
};

// The same for configurations picked out of the batch: those at q.pending_index[c0 ..], as the
// every-verdict sieve leaves them (no copy).
struct PickedConfigs {
    const double* row[W];
    std::size_t valid;

    PickedConfigs(const Query& q, std::size_t c0)
        : valid(q.count - c0 < static_cast<std::size_t>(W) ? q.count - c0 : W) {
        for (std::size_t l = 0; l < static_cast<std::size_t>(W); ++l)
            row[l] = q.configs + q.pending_index[c0 + (l < valid ? l : valid - 1)] * q.stride;
    }
    [[gnu::always_inline]] vd load(std::size_t j) const {
        vd v = {};
        for (int l = 0; l < W; ++l) v[l] = row[l][j];
        return v;
    }
    [[gnu::always_inline]] void load_pair(std::size_t j, vd& a, vd& b) const {
        if (!pair_from_rows([&](std::size_t l) { return row[l] + j; }, a, b)) a = load(j), b = load(j + 1);
    }
};

// The self pairs of the query's level among the lanes still alive (bodies placed in the
// scratch), their hits recorded in `o`. kPlanar: the bodies' z bounds are not kept (place_body2)
// and always overlap ([-r, r] each), so they are not tested.
template <bool kPlanar, bool kAll>
[[gnu::always_inline]] inline void self_pairs(const Model& m, const Query& q, const vd_alias* scratch, Outcome<kAll>& o) {
    const std::uint32_t* at = q.pair_scratch;
    for (std::uint32_t k = q.pair_begin; k < q.pair_end && o.alive; ++k, at += 2) {
        const vd_alias* sa = scratch + at[0];
        const vd_alias* sb = scratch + at[1];
        // overlaps(body_box[a], body_box[b]) (broadphase.hpp).
        vi over = le(sa[kLo], sb[kHi]) & le(sb[kLo], sa[kHi]) & le(sa[kLo + 1], sb[kHi + 1]) & le(sb[kLo + 1], sa[kHi + 1]);
        if constexpr (!kPlanar) over &= le(sa[kLo + 2], sb[kHi + 2]) & le(sb[kLo + 2], sa[kHi + 2]);
        Bits cand = bits(over) & o.alive;
        if (!cand) continue;
        const std::uint32_t ia = m.pair_a[k], ib = m.pair_b[k];
        if (m.bodies[ia].kind == kCapsule && m.bodies[ib].kind == kCapsule) {
            // np::overlap's capsule pair, whole, in the lanes (kuka_iiwa.qs: the pairs' scalar
            // tests were a seventh of its instructions). On the planar path the ends' z is
            // 0 in the scratch (place_body2) as in the scalar path's shapes, so the same
            // operations give the same bits there too.
            const V3 a0{sa[kA], sa[kA + 1], sa[kA + 2]}, a1{sa[kB], sa[kB + 1], sa[kB + 2]};
            const V3 b0{sb[kA], sb[kA + 1], sb[kA + 2]}, b1{sb[kB], sb[kB + 1], sb[kB + 2]};
            const double rr = m.bodies[ia].radius + m.bodies[ib].radius;
            const Bits hit = bits(le(segment_segment_sq(a0, a1, b0, b1), splat(rr * rr))) & cand;
            if (hit) o.record(hit);
            continue;
        }
        for (Bits r = cand; r; r &= r - 1) {
            const int l = __builtin_ctz(r);
            if (m.pair_exact(m.context, lane_shape(m.bodies[ia], sa, l), lane_shape(m.bodies[ib], sb, l))) {
                o.record(1u << l);
                if constexpr (!kAll) break;
            }
        }
    }
}

// Body b (placed in s) against the obstacles in the lanes of `test`, the hits recorded in `o`.
// Whether no lane is left alive.
template <bool kPlanar, bool kAll>
[[gnu::always_inline]] inline bool obstacles_end(const Model& m, const Body& b, const vd_alias* s, Bits test,
                                                 Outcome<kAll>& o) {
    if (!test) return false;
    const Bits h = hit_obstacle<kPlanar, kAll>(m, b, s, test);
    if (!h) return false;
    o.record(h);
    return !o.alive;
}

// What a block runs: kPastBall for the every-verdict sieve (all_sieved), on a level without self
// pairs, where a lane the frame-0 reach ball clears is free.
enum Stage : int {
    kWhole = 0,     // the whole chain
    kPastBall = 1,  // all but the frame-0 reach ball, for lanes it left undecided
};

// The block at c0 on the planar path (Query::planar): its colliding lanes, all of them (kAll) or
// the lowest, in `hit`; the scalar path's collide_impl<false, true> in the lanes.
template <bool kAll, int kStage = kWhole>
inline Outcome<kAll> block2(const Model& m, const Query& q, std::size_t c0) {
    const std::conditional_t<kStage == kPastBall, PickedConfigs, Configs> c(q, c0);
    Outcome<kAll> o{below(static_cast<int>(c.valid))};
    const bool has_pairs = q.pair_begin < q.pair_end;
    Bits clear0 = m.obstacle_count == 0 ? kAllLanes : 0;  // lanes whose every body is clear of every obstacle
    Frame2 f;
    // An SE(2) base's rotation is computed when a body or frame first needs it: bodies at the
    // base origin (narrow_passage's disk) often end the block before (a hit, or clear balls).
    bool turn_pending = false;
    if (q.base == kNone) {
        f = {splat(m.base_rot[0]), splat(m.base_rot[1]), splat(m.base_rot[3]), splat(m.base_rot[4]),
             splat(m.base_pos[0]), splat(m.base_pos[1])};
        if (q.fixed_clear == FixedClear::Yes) clear0 = kAllLanes;
    } else {  // R2, SE2
        c.load_pair(0, f.x, f.y);
        if (q.base == kR2) f.m0 = splat(1), f.m1 = splat(0), f.m3 = splat(0), f.m4 = splat(1);
        else turn_pending = true;
        if (!clear0 && m.ball && kStage != kPastBall) clear0 = ball_clear<true>(m, f.x, f.y, splat(0), q.reach[0]);
    }
    if (!has_pairs) {
        o.alive &= ~clear0;
        if (!o.alive) return o;
    }
    const auto turn = [&] {
        vd sn, cs;
        sin_cos(c.load(2), sn, cs);
        f.m0 = cs, f.m1 = -sn, f.m3 = sn, f.m4 = cs;
        turn_pending = false;
    };
    // A joint's coordinate is loaded when the chain reaches it.
    const auto joint = [&](const Step& st) { return c.load(q.joint_offset + static_cast<std::size_t>(st.coordinate)); };
    const bool ball_per_frame = m.ball && !has_pairs && m.obstacle_count > 0;
    vd_alias* scratch = reinterpret_cast<vd_alias*>(q.scratch);
    std::uint32_t placed = 0;
    for (std::uint32_t i = q.body_begin; i < q.body_end; ++i) {
        const Body& b = m.bodies[i];
        for (; placed < b.frame; ++placed) {
            const Step& st = m.steps[placed];
            if (turn_pending) turn();
            next_origin2(st, f);
            // The reach test needs the new origin only: before the joint's sin_cos.
            if (ball_per_frame) {
                o.alive &= ~ball_clear<true>(m, f.x, f.y, splat(0), q.reach[placed + 1]);
                if (!o.alive) return o;
            }
            next_rotation2(st, f, joint);
        }
        if (turn_pending && (b.sparse_a < 2 || (b.kind == kCapsule && b.sparse_b < 2))) turn();
        vd_alias* s = scratch + (i - q.body_begin) * kPerBody;
        place_body2(b, f, s);
        if (obstacles_end<true>(m, b, s, o.alive & ~clear0, o)) return o;
    }
    self_pairs<true>(m, q, scratch, o);
    return o;
}

// The same for the 3D path: the scalar path's collide_impl<false, false> in the lanes.
template <bool kAll, int kStage = kWhole>
inline Outcome<kAll> block3(const Model& m, const Query& q, std::size_t c0) {
    const std::conditional_t<kStage == kPastBall, PickedConfigs, Configs> c(q, c0);
    Outcome<kAll> o{below(static_cast<int>(c.valid))};
    const bool has_pairs = q.pair_begin < q.pair_end;
    Bits clear0 = 0;  // lanes whose every body is known clear of every obstacle
    vd q0 = {}, q1 = {}, q2 = {};
    if (q.base != kNone) c.load_pair(0, q0, q1);
    if (q.base == kSE2 || q.base == kR3 || q.base == kSE3) q2 = c.load(2);
    if (m.obstacle_count == 0) {
        clear0 = kAllLanes;
    } else if (m.ball && kStage != kPastBall) {
        if (q.base == kNone) clear0 = q.fixed_clear == FixedClear::Yes ? kAllLanes : 0;
        else clear0 = base_ball_clear(m, q, q0, q1, q2);
    }
    if (!has_pairs) {
        o.alive &= ~clear0;
        if (!o.alive) return o;
    }
    // A joint's coordinate is loaded when the chain reaches it.
    const auto joint = [&](const Step& st) { return c.load(q.joint_offset + static_cast<std::size_t>(st.coordinate)); };
    Frame3 f3;
    // base_frame (kinematics.cpp).
    const vd zero = splat(0), one = splat(1);
    for (int i = 0; i < 9; ++i) f3.r[i] = (i % 4 == 0) ? one : zero;
    switch (q.base) {
        case kNone:
            for (int i = 0; i < 9; ++i) f3.r[i] = splat(m.base_rot[i]);
            for (int a = 0; a < 3; ++a) f3.p[a] = splat(m.base_pos[a]);
            break;
        case kR2: f3.p[0] = q0, f3.p[1] = q1, f3.p[2] = zero; break;
        case kSE2: {
            f3.p[0] = q0, f3.p[1] = q1, f3.p[2] = zero;
            vd s, co;
            sin_cos(q2, s, co);
            f3.r[0] = co, f3.r[1] = -s, f3.r[3] = s, f3.r[4] = co;
            break;
        }
        case kR3: f3.p[0] = q0, f3.p[1] = q1, f3.p[2] = q2; break;
        default: {
            f3.p[0] = q0, f3.p[1] = q1, f3.p[2] = q2;
            vd x = c.load(3), y = c.load(4), z = c.load(5), w = c.load(6);
            vd n = x * x + y * y + z * z + w * w;
            n = vsqrt(n);
            const vi pos = gt(n, zero);
            x = sel(pos, x / n, zero), y = sel(pos, y / n, zero), z = sel(pos, z / n, zero), w = sel(pos, w / n, one);
            const vd xx = x * x, yy = y * y, zz = z * z;
            const vd xy = x * y, xz = x * z, yz = y * z;
            const vd wx = w * x, wy = w * y, wz = w * z;
            const vd two = splat(2);
            f3.r[0] = one - two * (yy + zz), f3.r[1] = two * (xy - wz), f3.r[2] = two * (xz + wy);
            f3.r[3] = two * (xy + wz), f3.r[4] = one - two * (xx + zz), f3.r[5] = two * (yz - wx);
            f3.r[6] = two * (xz - wy), f3.r[7] = two * (yz + wx), f3.r[8] = one - two * (xx + yy);
            break;
        }
    }
    const bool ball_per_frame = m.ball && !has_pairs && m.obstacle_count > 0;
    vd_alias* scratch = reinterpret_cast<vd_alias*>(q.scratch);
    std::uint32_t placed = 0;
    for (std::uint32_t i = q.body_begin; i < q.body_end; ++i) {
        const Body& b = m.bodies[i];
        for (; placed < b.frame; ++placed) {
            next_frame(m.steps[placed], f3, joint);
            if (ball_per_frame) o.alive &= ~ball_clear<false>(m, f3.p[0], f3.p[1], f3.p[2], q.reach[placed + 1]);
            if (!o.alive) return o;
        }
        vd_alias* s = scratch + (i - q.body_begin) * kPerBody;
        place_body(b, f3, s);
        if (obstacles_end<false>(m, b, s, o.alive & ~clear0, o)) return o;
    }
    self_pairs<false>(m, q, scratch, o);
    return o;
}

// Every verdict for a moving base without self pairs among few obstacles (narrow_passage.qs): a
// chunk of the batch goes through the frame-0 reach ball first, W configurations at a time; only
// the configurations it leaves undecided, W to a block, go through the chain (kPastBall). Most
// of a scene's configurations are often clear of that ball, but a block only ends there when
// all of its lanes are. (Testing the base's disk in this first stage as well, inline or as a
// block of its own, cost more than it saved on narrow_passage.qs: BENCHMARKS.md.)
std::size_t all_sieved(const Model& m, const Query& q, std::uint8_t* in_collision) {
    Query open_q = q;
    std::memset(in_collision, 0, q.count);
    std::size_t hits = 0;
    const auto record = [&](Bits hit, std::size_t b0) {
        const std::size_t n = open_q.count - b0 < static_cast<std::size_t>(W) ? open_q.count - b0 : W;
        for (std::size_t l = 0; l < n; ++l) in_collision[q.pending_index[b0 + l]] |= static_cast<std::uint8_t>(hit >> l & 1u);
        hits += static_cast<std::size_t>(__builtin_popcount(hit));
    };
    for (std::size_t c0 = 0; c0 < q.count;) {
        std::size_t open = 0;
        for (; c0 < q.count && open + W <= kSieveChunk; c0 += W) {
            // The blocks' frame-0 ball test here rather than in a block that stops after it: a
            // configuration the ball clears costs no call and no block set-up.
            const Configs c(q, c0);
            vd x, y;
            c.load_pair(0, x, y);
            const Bits clear = base_ball_clear(m, q, x, y, q.base == kR3 || q.base == kSE3 ? c.load(2) : splat(0));
            // Every lane's index stored, the count advanced by the lane's bit: no branch on how
            // many lanes are open, which the predictor cannot guess.
            const Bits open_lanes = ~clear & below(static_cast<int>(c.valid));
            for (int l = 0; l < W; ++l) {
                q.pending_index[open] = static_cast<std::uint32_t>(c0 + static_cast<std::size_t>(l));
                open += open_lanes >> l & 1u;
            }
        }
        open_q.count = open;
        for (std::size_t b0 = 0; b0 < open; b0 += W)
            record((q.planar ? block2<true, kPastBall>(m, open_q, b0) : block3<true, kPastBall>(m, open_q, b0)).hit, b0);
    }
    return hits;
}

}  // namespace

std::int64_t QS_LANES_ENTRY(const Model& m, const Query& q) {
    for (std::size_t c0 = 0; c0 < q.count; c0 += W) {
        const Bits h = (q.planar ? block2<false>(m, q, c0) : block3<false>(m, q, c0)).hit;
        if (h) return static_cast<std::int64_t>(c0) + __builtin_ctz(h);
    }
    return -1;
}

std::size_t QS_LANES_ALL_ENTRY(const Model& m, const Query& q, std::uint8_t* in_collision) {
    if (q.base != kNone && m.ball && m.obstacle_count > 0 && q.pair_begin == q.pair_end && q.count <= UINT32_MAX)
        return all_sieved(m, q, in_collision);
    std::size_t hits = 0;
    for (std::size_t c0 = 0; c0 < q.count; c0 += W) {
        const Bits h = (q.planar ? block2<true>(m, q, c0) : block3<true>(m, q, c0)).hit;
        const std::size_t n = q.count - c0 < static_cast<std::size_t>(W) ? q.count - c0 : W;
        for (std::size_t l = 0; l < n; ++l) in_collision[c0 + l] = static_cast<std::uint8_t>(h >> l & 1u);
        hits += static_cast<std::size_t>(__builtin_popcount(h));  // lanes past the batch are never hit
    }
    return hits;
}

}  // namespace qs::lanes
