// The lane path's kinematics and placement (part of collision_lanes_impl.hpp): link frames in
// the lanes, as kinematics.hpp and the scalar query (scalar_query.hpp) compute them, and the
// placed bodies in the scratch.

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

// ScalarQuery::place2 (scalar_query.hpp).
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

// ScalarQuery::next_frame2, in place, in two parts: the new origin (which the reach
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

// A body's lane vectors in the scratch: a (3), b (3), box lo (3), hi (3), box pose rot (9), pos (3).
enum : int { kA = 0, kB = 3, kLo = 6, kHi = 9, kRot = 12, kPos = 21 };

// The bounds (scene.hpp) of a placed sphere or capsule.
[[gnu::always_inline]] inline void round_bounds(vd_alias* s, double radius) {
    const vd r = splat(radius);
    for (int a = 0; a < 3; ++a) {
        s[kLo + a] = vmin(s[kA + a], s[kB + a]) - r;
        s[kHi + a] = vmax(s[kA + a], s[kB + a]) + r;
    }
}

// ScalarQuery::place_body2. Only the x and y bounds: every box of the planar path spans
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

// ScalarQuery::place_body.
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

