// The lane path's narrow phase (part of collision_lanes_impl.hpp): the exact tests of a placed
// body against an obstacle and of the self pairs, their cheap accept and reject shortcuts in the
// lanes and the rest, lane by lane, in the scalar narrow phase (Model's callbacks).

constexpr double kSlack = 1 + 1e-12;  // np::kSlack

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
// (CollisionScene::planar), so the z overlap is certain.
// exact_obstacle<false> stays out of line: inlined, it made the block slower at the same
// instruction count (BENCHMARKS.md, "Collision throughput").
template <bool kAll>
[[gnu::noinline]] inline Bits exact_obstacle3(const Model& m, const Body& b, const vd_alias* s, std::uint32_t k, Bits lanes) {
    return exact_obstacle<false, kAll>(m, b, s, k, lanes);
}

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
