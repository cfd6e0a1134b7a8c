#pragma once
// Exact narrow-phase tests between the three primitives, in double precision. Touching counts as
// collision: every test is "distance <= radius sum". Planar geometry sits at z = 0 (boxes with z
// half extent 0.5), so these 3D routines are exact for the plane too.
// Inline because they sit in the innermost loop of the batched checker.
#include <algorithm>
#include <cmath>

#include "engine/core/math.hpp"
#include "engine/core/model.hpp"

namespace qs::np {

// A robot body or obstacle in world coordinates. Capsules carry their segment end points so
// that the pair routines need not rebuild them; for a sphere a = b = centre.
struct Shape {
    ShapeKind kind = ShapeKind::Sphere;
    Pose pose;           // box frame (boxes); centre and axis frame otherwise
    Vec3 half;           // box half extents
    double radius = 0;   // sphere and capsule
    Vec3 a, b;           // capsule segment ends; sphere centre
};

inline double clamp01(double t) { return t < 0 ? 0 : (t > 1 ? 1 : t); }

inline double point_segment_sq(Vec3 p, Vec3 a, Vec3 b) {
    const Vec3 d = b - a, w = p - a;
    const double dd = dot(d, d);
    const double t = dd > 0 ? clamp01(dot(w, d) / dd) : 0.0;
    const Vec3 e = w - t * d;
    return dot(e, e);
}

// Squared distance between segments [a0,a1] and [b0,b1]. The distance over the parameter square
// is convex: its minimum is the interior critical point when that lies strictly inside, else it
// lies on an edge of the square, i.e. is an end point against the other segment. Parallel and
// degenerate (point) segments therefore need no special formulas.
inline double segment_segment_sq(Vec3 a0, Vec3 a1, Vec3 b0, Vec3 b1) {
    const Vec3 d1 = a1 - a0, d2 = b1 - b0, r = a0 - b0;
    const double a = dot(d1, d1), e = dot(d2, d2);
    const Vec3 n = cross(d1, d2);
    // |d1 x d2|^2 = a e - b^2 without the cancellation of the latter.
    const double denom = dot(n, n);
    if (denom > 1e-24 * a * e && a > 0 && e > 0) {
        const double b = dot(d1, d2), c = dot(d1, r), f = dot(d2, r);
        const double s = (b * f - c * e) / denom;
        const double t = (a * f - b * c) / denom;
        if (s > 0 && s < 1 && t > 0 && t < 1) {
            const Vec3 g = (r + s * d1) - t * d2;
            return dot(g, g);
        }
    }
    double m = point_segment_sq(a0, b0, b1);
    m = std::min(m, point_segment_sq(a1, b0, b1));
    m = std::min(m, point_segment_sq(b0, a0, a1));
    m = std::min(m, point_segment_sq(b1, a0, a1));
    return m;
}

// Squared distance from a point given in the box frame to the box [-h, h].
inline double local_point_box_sq(Vec3 p, Vec3 h) {
    const auto out = [](double v, double hv) {
        const double e = v < -hv ? v + hv : (v > hv ? v - hv : 0.0);
        return e * e;
    };
    return out(p.x, h.x) + out(p.y, h.y) + out(p.z, h.z);
}

inline Vec3 to_local(const Pose& box, Vec3 p) {
    const Vec3 w = p - box.pos;
    const double* m = box.rot.m;
    return {m[0] * w.x + m[3] * w.y + m[6] * w.z, m[1] * w.x + m[4] * w.y + m[7] * w.z,
            m[2] * w.x + m[5] * w.y + m[8] * w.z};
}

inline double point_box_sq(Vec3 p, const Pose& box, Vec3 h) { return local_point_box_sq(to_local(box, p), h); }

// Squared distance from the segment [p0, p1] (box frame) to the box [-h, h], or, with
// kEarlyExit, any value <= limit_sq as soon as one is found (else the minimum).
// Along the segment the squared distance is a convex piecewise quadratic in t whose pieces end
// where the segment crosses a slab plane x_i = +-h_i; each piece is minimised in closed form, so
// there is no iteration count or tolerance.
template <bool kEarlyExit>
inline double local_segment_box_sq(Vec3 p0, Vec3 p1, Vec3 h, double limit_sq) {
    const Vec3 d = p1 - p0;
    const double pa[3] = {p0.x, p0.y, p0.z}, pd[3] = {d.x, d.y, d.z}, ph[3] = {h.x, h.y, h.z};
    double cuts[8];
    int n = 0;
    cuts[n++] = 0;
    for (int i = 0; i < 3; ++i) {
        if (pd[i] == 0) continue;
        const double inv = 1 / pd[i];
        const double t0 = (-ph[i] - pa[i]) * inv, t1 = (ph[i] - pa[i]) * inv;
        if (t0 > 0 && t0 < 1) cuts[n++] = t0;
        if (t1 > 0 && t1 < 1) cuts[n++] = t1;
    }
    cuts[n++] = 1;
    for (int i = 2; i < n - 1; ++i)  // insertion sort of the interior cuts
        for (int j = i; j > 1 && cuts[j] < cuts[j - 1]; --j) std::swap(cuts[j], cuts[j - 1]);
    double best = INFINITY;
    for (int k = 0; k + 1 < n; ++k) {
        const double lo = cuts[k], hi = cuts[k + 1];
        const double mid = 0.5 * (lo + hi);
        // On this piece each axis is either inside its slab (no contribution) or outside on
        // one side, contributing (off_i + t d_i)^2.
        double off[3];
        bool active[3];
        double qa = 0, qb = 0;  // the piece's quadratic qa t^2 + qb t + const
        for (int i = 0; i < 3; ++i) {
            const double v = pa[i] + mid * pd[i];
            active[i] = v < -ph[i] || v > ph[i];
            off[i] = v < -ph[i] ? pa[i] + ph[i] : pa[i] - ph[i];
            if (!active[i]) continue;
            qa += pd[i] * pd[i];
            qb += 2 * pd[i] * off[i];
        }
        // qa == 0 leaves only slabs the segment does not move across: the piece is constant.
        const double t = qa > 0 ? std::clamp(-qb / (2 * qa), lo, hi) : mid;
        // Sum the active terms at t rather than the expanded quadratic (no cancellation), and
        // leave out the inactive ones, which rounding at a slab plane could make 1e-17 positive.
        double v = 0;
        for (int i = 0; i < 3; ++i)
            if (active[i]) {
                const double e = off[i] + t * pd[i];
                v += e * e;
            }
        if (v < best) best = v;
        if (kEarlyExit && best <= limit_sq) return best;
    }
    return best;
}

// Whether the segment [p0, p1] (box frame) lies farther than `limit` from the box [-h, h] along
// one of the axes e_i x (p1 - p0), on which the segment projects to a point (the separating axes
// of a segment and a box besides the three faces', which the slab test has tried). A certain
// "apart": the distance along the axis bounds the true distance from below, and the tolerance,
// 1e-9 of the coordinates' scale, is ~10^6 times the rounding here (the axis as computed, the
// segment's extent along it) and in local_segment_box_sq's own result, which would therefore
// exceed limit^2 too. It only saves the piecewise minimisation, for the grazing misses past an
// edge of a wall that most of spatial_snake.qs's capsule-wall pairs reaching it are.
inline bool local_segment_box_cross_apart(Vec3 p0, Vec3 p1, Vec3 h, double limit) {
    const double a[3] = {p0.x, p0.y, p0.z}, b[3] = {p1.x, p1.y, p1.z}, hh[3] = {h.x, h.y, h.z};
    double scale = limit;
    for (int i = 0; i < 3; ++i) scale = std::max({scale, std::fabs(a[i]), std::fabs(b[i]), hh[i]});
    const double reach = limit + 1e-9 * scale;
    const double r2 = reach * reach;
    for (int i = 0; i < 3; ++i) {
        const int u = (i + 1) % 3, v = (i + 2) % 3;
        const double du = b[u] - a[u], dv = b[v] - a[v];
        const double gap = std::fabs(a[u] * dv - a[v] * du) - (hh[u] * std::fabs(dv) + hh[v] * std::fabs(du));
        if (gap > 0 && gap * gap > r2 * (du * du + dv * dv)) return true;
    }
    return false;
}

// The last step of segment_box_within_radii, past its shortcuts: whether the segment [la, lb]
// (box frame) comes within `limit` of the box [-h, h].
inline bool local_segment_box_within(Vec3 la, Vec3 lb, Vec3 h, double limit) {
    if (local_segment_box_cross_apart(la, lb, h, limit)) return false;
    const double l2 = limit * limit;
    return local_segment_box_sq<true>(la, lb, h, l2) <= l2;
}

inline double segment_box_sq(Vec3 a, Vec3 b, const Pose& box, Vec3 h) {
    return local_segment_box_sq<false>(to_local(box, a), to_local(box, b), h, 0);
}

// Bounding-sphere shortcuts decide only clear cases: rounding must not turn a touching pair
// (which counts as a collision) into a rejection, so the spheres are widened (or narrowed) by
// a relative 1e-12 and the exact test decides the rest.
inline constexpr double kSlack = 1 + 1e-12;

// The box's circumscribed and inscribed radii as segment_box_within computes them (so a caller
// may compute them once per box and get the same verdicts).
inline double box_outer_radius(Vec3 h) { return std::sqrt(dot(h, h)); }
inline double box_inner_radius(Vec3 h) { return std::min({h.x, h.y, h.z}); }

// segment_box_within with the box's radii given (box_outer_radius, box_inner_radius).
inline bool segment_box_within_radii(Vec3 a, Vec3 b, const Pose& box, Vec3 h, double limit, double h_outer,
                                     double h_inner) {
    // Exact shortcuts through the box's circumscribed and inscribed spheres: most candidate
    // pairs from the broad phase are decided here without the piecewise minimisation.
    const double c2 = point_segment_sq(box.pos, a, b);
    const double outer = (limit + h_outer) * kSlack;
    if (c2 > outer * outer) return false;
    const double inner = (limit + h_inner) / kSlack;
    if (c2 <= inner * inner) return true;
    // Both ends beyond one slab plane by more than the radius: apart. One end within the radius:
    // touching. Cheap and exact, they leave the piecewise minimisation the few grazing pairs.
    const Vec3 la = to_local(box, a), lb = to_local(box, b);
    const double gx = (h.x + limit) * kSlack, gy = (h.y + limit) * kSlack, gz = (h.z + limit) * kSlack;
    if (std::min(la.x, lb.x) > gx || std::max(la.x, lb.x) < -gx || std::min(la.y, lb.y) > gy ||
        std::max(la.y, lb.y) < -gy || std::min(la.z, lb.z) > gz || std::max(la.z, lb.z) < -gz)
        return false;
    const double l2 = limit * limit;
    if (local_point_box_sq(la, h) <= l2 || local_point_box_sq(lb, h) <= l2) return true;
    return local_segment_box_within(la, lb, h, limit);
}

inline bool segment_box_within(Vec3 a, Vec3 b, const Pose& box, Vec3 h, double limit) {
    return segment_box_within_radii(a, b, box, h, limit, box_outer_radius(h), box_inner_radius(h));
}

// segment_box_within for a plane scene: the segment at z = 0, the box centred at z = 0, turned
// about z, with |h.z| > limit. The 3D routine's z terms are exact zeros there, so the verdict is
// the same. kAligned: the box is not turned (its 2x2 block is the identity), so the products
// with 1 and 0 that take a point into its frame are left out (the same values).
template <bool kAligned = false>
[[gnu::always_inline]] inline bool segment_box_within_planar(Vec3 a, Vec3 b, const Pose& box, Vec3 h, double limit) {
    const double* m = box.rot.m;
    const double ax = a.x - box.pos.x, ay = a.y - box.pos.y, bx = b.x - box.pos.x, by = b.y - box.pos.y;
    // Box-frame coordinates (the transpose of the rotation's upper 2x2 block).
    const double pax = kAligned ? ax : m[0] * ax + m[3] * ay, pay = kAligned ? ay : m[1] * ax + m[4] * ay;
    const double pbx = kAligned ? bx : m[0] * bx + m[3] * by, pby = kAligned ? by : m[1] * bx + m[4] * by;
    const double gx = (h.x + limit) * kSlack, gy = (h.y + limit) * kSlack;
    if (std::min(pax, pbx) > gx || std::max(pax, pbx) < -gx || std::min(pay, pby) > gy || std::max(pay, pby) < -gy)
        return false;
    const double l2 = limit * limit;
    const auto out = [](double v, double hv) {
        const double e = v < -hv ? v + hv : (v > hv ? v - hv : 0.0);
        return e * e;
    };
    if (out(pax, h.x) + out(pay, h.y) <= l2 || out(pbx, h.x) + out(pby, h.y) <= l2) return true;
    if (!(h.z > limit)) return segment_box_within(a, b, box, h, limit);
    return local_segment_box_sq<true>({pax, pay, 0}, {pbx, pby, 0}, h, l2) <= l2;
}

// Added to |R_ij| in the separating-axis test so that near-parallel edge pairs (cross product
// axes of nearly zero length) cannot report a false separation from rounding noise. It grows
// each box by at most ~3e-10 of its half extents.
inline constexpr double kSatEpsilon = 1e-10;

// Separating-axis test of two oriented boxes: 3 + 3 face axes and 9 edge cross products.
// Touching (projections meeting exactly) counts as overlap.
inline bool box_box(const Pose& A, Vec3 ha, const Pose& B, Vec3 hb) {
    {
        // Circumscribed spheres apart: separated; inscribed spheres meeting: overlapping.
        const Vec3 d = B.pos - A.pos;
        const double d2 = dot(d, d);
        const double outer = (std::sqrt(dot(ha, ha)) + std::sqrt(dot(hb, hb))) * kSlack;
        if (d2 > outer * outer) return false;
        const double inner = (std::min({ha.x, ha.y, ha.z}) + std::min({hb.x, hb.y, hb.z})) / kSlack;
        if (d2 <= inner * inner) return true;
    }
    double R[3][3], AR[3][3];
    const double* ra = A.rot.m;
    const double* rb = B.rot.m;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            R[i][j] = ra[i] * rb[j] + ra[3 + i] * rb[3 + j] + ra[6 + i] * rb[6 + j];
            AR[i][j] = std::fabs(R[i][j]) + kSatEpsilon;
        }
    const Vec3 tw = B.pos - A.pos;
    const double t[3] = {ra[0] * tw.x + ra[3] * tw.y + ra[6] * tw.z, ra[1] * tw.x + ra[4] * tw.y + ra[7] * tw.z,
                         ra[2] * tw.x + ra[5] * tw.y + ra[8] * tw.z};
    const double a[3] = {ha.x, ha.y, ha.z}, b[3] = {hb.x, hb.y, hb.z};
    for (int i = 0; i < 3; ++i)
        if (std::fabs(t[i]) > a[i] + b[0] * AR[i][0] + b[1] * AR[i][1] + b[2] * AR[i][2]) return false;
    for (int j = 0; j < 3; ++j) {
        const double tj = t[0] * R[0][j] + t[1] * R[1][j] + t[2] * R[2][j];
        if (std::fabs(tj) > b[j] + a[0] * AR[0][j] + a[1] * AR[1][j] + a[2] * AR[2][j]) return false;
    }
    for (int i = 0; i < 3; ++i) {
        const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
        for (int j = 0; j < 3; ++j) {
            const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
            const double proj = t[i2] * R[i1][j] - t[i1] * R[i2][j];
            const double sa = a[i1] * AR[i2][j] + a[i2] * AR[i1][j];
            const double sb = b[j1] * AR[i][j2] + b[j2] * AR[i][j1];
            if (std::fabs(proj) > sa + sb) return false;
        }
    }
    return true;
}

// Whether two shapes overlap or touch.
inline bool overlap(const Shape& s, const Shape& o) {
    if (s.kind == ShapeKind::Box && o.kind == ShapeKind::Box) return box_box(s.pose, s.half, o.pose, o.half);
    if (s.kind == ShapeKind::Box) return segment_box_within(o.a, o.b, s.pose, s.half, o.radius);
    if (o.kind == ShapeKind::Box) return segment_box_within(s.a, s.b, o.pose, o.half, s.radius);
    // Spheres are capsules of zero length.
    const double r = s.radius + o.radius;
    const double d2 = s.kind == ShapeKind::Sphere && o.kind == ShapeKind::Sphere
                          ? dot(s.a - o.a, s.a - o.a)
                          : (s.kind == ShapeKind::Sphere ? point_segment_sq(s.a, o.a, o.b)
                             : o.kind == ShapeKind::Sphere ? point_segment_sq(o.a, s.a, s.b)
                                                           : segment_segment_sq(s.a, s.b, o.a, o.b));
    return d2 <= r * r;
}

// The signed distance from p to the shape: its distance outside, minus its depth inside.
inline double signed_distance(const Shape& s, Vec3 p) {
    if (s.kind != ShapeKind::Box) return std::sqrt(point_segment_sq(p, s.a, s.b)) - s.radius;
    const Vec3 l = to_local(s.pose, p);
    const double q[3] = {std::fabs(l.x) - s.half.x, std::fabs(l.y) - s.half.y, std::fabs(l.z) - s.half.z};
    double out = 0;
    for (const double v : q) out += v > 0 ? v * v : 0.0;
    return std::sqrt(out) + std::min(std::max({q[0], q[1], q[2]}), 0.0);
}

// Builds the world shape of a body (kind, half, radius) placed at `world`.
[[nodiscard]] Shape make_shape(ShapeKind kind, const Pose& world, Vec3 half, double radius);

}  // namespace qs::np
