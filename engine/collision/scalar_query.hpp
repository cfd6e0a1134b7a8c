#pragma once
// The native checker's scalar query: one configuration at a time, forward kinematics fused with
// the obstacle and self-pair tests, over a scene (scene.hpp) it only reads. It owns the scratch
// of one query (frames, placed bodies, the grid's stamps) and the little it remembers between
// queries (the self pair that last hit, the fixed base's reach verdict, the reach test's
// statistics); none of that changes a verdict. Included by collision.cpp alone: its functions
// are inlined into the checker's batch loops.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "engine/collision/collision.hpp"
#include "engine/collision/scene.hpp"

namespace qs {

// What the reach test of a fixed base's frame 0 said (cached per base position).
enum class Known : std::int8_t { Unknown = -1, No = 0, Yes = 1 };

// Whether the ball (c, r) misses every obstacle box, with a margin for rounding in c.
// kPlanar: c.z = 0 and every box spans z = 0, so the z gap is zero.
template <bool kPlanar>
[[nodiscard]] bool ball_clear(const CollisionScene& sc, Vec3 c, double r) {
    if (r < 0) return true;
    const double rr = r + 1e-9 * (std::fabs(c.x) + std::fabs(c.y) + std::fabs(c.z));
    const double r2 = rr * rr;
    const std::size_t n = sc.olx.size();
    bool hit = false;
    for (std::size_t k = 0; k < n; ++k) {
        const double dx = std::max(std::max(sc.olx[k] - c.x, c.x - sc.ohx[k]), 0.0);
        const double dy = std::max(std::max(sc.oly[k] - c.y, c.y - sc.ohy[k]), 0.0);
        if constexpr (kPlanar) {
            hit |= dx * dx + dy * dy <= r2;
        } else {
            const double dz = std::max(std::max(sc.olz[k] - c.z, c.z - sc.ohz[k]), 0.0);
            hit |= dx * dx + dy * dy + dz * dz <= r2;
        }
    }
    return !hit;
}

// The frame-0 reach test of a moving base, per level, is skipped while it rarely succeeds
// (a robot whose reach spans the obstacles): one try in 16 keeps the figures current.
struct BallStats {
    std::uint32_t tries = 0, wins = 0, skipped = 0;
    bool worth_trying() {
        if (tries < 32 || wins * 8 >= tries || ++skipped % 16 == 0) return true;
        return false;
    }
    void record(bool win) {
        ++tries;
        wins += win;
        if (tries == 1024) tries /= 2, wins /= 2;
    }
};

struct ScalarQuery {
    // A planar frame: the rotation's upper 2x2 block (row major) and the origin's x, y.
    struct Frame2 {
        double m0, m1, m3, m4, x, y;
    };

    ScalarQuery(const CollisionScene& sc, const Model& m)
        : fixed_base_known(m.levels.size(), Known::Unknown), ball_stats(m.levels.size()),
          frames(m.chain.links() + 1), frames2(m.chain.links() + 1), body(sc.body), body_box(sc.body.size()) {
        if (sc.broad == BroadPhase::Grid) grid_scratch = sc.grid.make_scratch();
    }

    // The frame-0 reach test of a fixed base depends only on the base position: cached.
    Vec3 fixed_base_at{NAN, NAN, NAN};
    std::vector<Known> fixed_base_known;  // per level
    std::vector<BallStats> ball_stats;    // per level
    // The self pair that last ended a first_collision query, tried first: planning queries come
    // in runs of nearby configurations. It changes only the order of the tests, never the verdict.
    // (The same for obstacle hits cost more than it saved: the body had to be placed twice.)
    std::uint32_t last_pair = kNone;
    // Scratch for one configuration, sized once for the largest level.
    Grid::Scratch grid_scratch;
    std::vector<Pose> frames;
    std::vector<Frame2> frames2;
    std::vector<np::Shape> body;  // world shapes, indexed by body number
    std::vector<Aabb> body_box;

    static constexpr std::uint32_t kNone = 0xffffffffu;

    // Whether a fixed base's frame-0 ball clears every obstacle (cached per base position).
    template <bool kPlanar>
    bool fixed_base_ball_clear(const CollisionScene& sc, const Model& m, std::size_t level_index) {
        const Vec3 at = m.chain.base_pose.pos;
        if (at.x != fixed_base_at.x || at.y != fixed_base_at.y || at.z != fixed_base_at.z) {
            fixed_base_at = at;
            std::fill(fixed_base_known.begin(), fixed_base_known.end(), Known::Unknown);
        }
        Known& known = fixed_base_known[level_index];
        if (known == Known::Unknown) known = ball_clear<kPlanar>(sc, at, sc.reach[level_index][0]) ? Known::Yes : Known::No;
        return known == Known::Yes;
    }

    // Places body i from its link frame. Capsule end points and sphere centres are mapped from
    // link-frame points precomputed once; only boxes need the full rotation product.
    [[gnu::always_inline]] void place_body(const CollisionScene& sc, std::uint32_t i, const Pose& frame) {
        np::Shape& s = body[i];
        if (s.kind == ShapeKind::Box) {
            s.pose = frame * sc.local[i];
        } else {
            s.a = rotate_sparse(frame.rot, sc.local_a[i], sc.sparse_a[i]) + frame.pos;
            s.b = s.kind == ShapeKind::Capsule ? rotate_sparse(frame.rot, sc.local_b[i], sc.sparse_b[i]) + frame.pos : s.a;
        }
        body_box[i] = bounds(s);
    }

    // Planar counterparts of next_frame and place_body (see collide_impl).
    [[gnu::always_inline]] static void next_frame2(const LinkStep& st, const Frame2& p, const double* joints, Frame2& o) {
        place2(p, st.next.pos, st.next_sparsity, o.x, o.y);
        if (st.next_rotates) {
            const double* b = st.next.rot.m;
            o.m0 = p.m0 * b[0] + p.m1 * b[3];
            o.m1 = p.m0 * b[1] + p.m1 * b[4];
            o.m3 = p.m3 * b[0] + p.m4 * b[3];
            o.m4 = p.m3 * b[1] + p.m4 * b[4];
        } else {
            o.m0 = p.m0, o.m1 = p.m1, o.m3 = p.m3, o.m4 = p.m4;
        }
        if (st.axis < 0) return;
        double sn = 0, cs = 1;
        sin_cos(st.sign * joints[st.coordinate], sn, cs);
        const double a0 = o.m0, b0 = o.m1, a1 = o.m3, b1 = o.m4;
        o.m0 = cs * a0 + sn * b0;
        o.m1 = cs * b0 - sn * a0;
        o.m3 = cs * a1 + sn * b1;
        o.m4 = cs * b1 - sn * a1;
    }

    // f * v (x, y) for v of the given sparsity (kinematics.hpp): the full expression's values.
    [[gnu::always_inline]] static void place2(const Frame2& f, Vec3 v, std::int8_t kind, double& x, double& y) {
        switch (kind) {
            case 0: x = f.m0 * v.x + f.x, y = f.m3 * v.x + f.y; break;
            case 1: x = f.m1 * v.y + f.x, y = f.m4 * v.y + f.y; break;
            case 2:
            case 3: x = f.x, y = f.y; break;  // z does not enter the 2x2 block
            default: x = (f.m0 * v.x + f.m1 * v.y) + f.x, y = (f.m3 * v.x + f.m4 * v.y) + f.y; break;
        }
    }

    [[gnu::always_inline]] void place_body2(const CollisionScene& sc, std::uint32_t i, const Frame2& f) {
        np::Shape& s = body[i];
        s.a.z = s.b.z = 0;
        place2(f, sc.local_a[i], sc.sparse_a[i], s.a.x, s.a.y);
        if (s.kind == ShapeKind::Capsule) place2(f, sc.local_b[i], sc.sparse_b[i], s.b.x, s.b.y);
        else s.b = s.a;
        body_box[i] = bounds(s);
    }

    // obstacle_overlap() for a body placed by place_body2 (a disk or capsule at z = 0) in a planar scene.
    [[gnu::always_inline]] static bool overlap2(const CollisionScene& sc, const np::Shape& s, std::size_t k) {
        const np::Shape& o = sc.obstacles[k];
        if (o.kind != ShapeKind::Box) return np::overlap(s, o);
        return sc.aligned[k] ? np::segment_box_within_planar<true>(s.a, s.b, o.pose, o.half, s.radius)
                             : np::segment_box_within_planar(s.a, s.b, o.pose, o.half, s.radius);
    }

    // The obstacle hit by body i (placed), or kNone. kPlanar (placed by place_body2): every
    // box, the body's and the obstacles', spans z = 0 (checked at construction), so the z
    // overlap is certain and is not tested.
    template <bool kPlanar>
    [[gnu::always_inline]] std::uint32_t hit_obstacle(const CollisionScene& sc, std::uint32_t i) {
        const np::Shape& s = body[i];
        const Aabb& q = body_box[i];
        const double *olx = sc.olx.data(), *oly = sc.oly.data(), *olz = sc.olz.data();
        const double *ohx = sc.ohx.data(), *ohy = sc.ohy.data(), *ohz = sc.ohz.data();
        if (sc.broad == BroadPhase::Scan) {
            const std::size_t n = sc.olx.size();
            for (std::size_t k = 0; k < n; ++k) {
                if (!(olx[k] <= q.hi.x && q.lo.x <= ohx[k] && oly[k] <= q.hi.y && q.lo.y <= ohy[k])) continue;
                if constexpr (kPlanar) {
                    if (overlap2(sc, s, k)) return static_cast<std::uint32_t>(k);
                } else if (olz[k] <= q.hi.z && q.lo.z <= ohz[k] && obstacle_overlap(sc, s, k)) {
                    return static_cast<std::uint32_t>(k);
                }
            }
            return kNone;
        }
        std::uint32_t which = kNone;
        if (sc.broad == BroadPhase::Masks) {
            // The masks' candidates in increasing order, each box tested as the scan over all
            // of them did: the same first obstacle.
            (void)sc.masks.any(q, [&](std::uint32_t k) {
                if (!(olx[k] <= q.hi.x && q.lo.x <= ohx[k] && oly[k] <= q.hi.y && q.lo.y <= ohy[k] &&
                      olz[k] <= q.hi.z && q.lo.z <= ohz[k] && obstacle_overlap(sc, s, k)))
                    return false;
                which = k;
                return true;
            });
            return which;
        }
        if (sc.broad == BroadPhase::Cells) {
            // Only obstacles listed in the centre's cell can come within the body's ball, and
            // the rest fail the exact test anyway: the same verdict as the grid's candidates,
            // and since each class lists them in increasing order, the same first obstacle.
            const NearCells& nc = sc.near_cells[sc.body_near_class[i]];
            const std::uint32_t c = nc.cell_of(centre(s));
            for (const std::uint16_t* k = nc.begin(c), *e = nc.end(c); k != e; ++k)
                if (olx[*k] <= q.hi.x && q.lo.x <= ohx[*k] && oly[*k] <= q.hi.y && q.lo.y <= ohy[*k] &&
                    olz[*k] <= q.hi.z && q.lo.z <= ohz[*k] && obstacle_overlap(sc, s, *k))
                    return *k;
            return kNone;
        }
        (void)sc.grid.any(q, grid_scratch, [&](std::uint32_t k) {
            if (!obstacle_overlap(sc, s, k)) return false;
            which = k;
            return true;
        });
        return which;
    }

    // Forward kinematics fused with the obstacle test: each link frame is computed when its
    // first body is reached, so a hit on an early link skips the rest of the chain. With few
    // obstacles, a ball around each new frame bounding every later body ends the obstacle tests
    // once it clears them all (and the query, when the level has no self pairs). Self pairs
    // follow once every body is placed. Returns whether configuration q collides.
    template <bool kWantContact>
    bool collide(const CollisionScene& sc, const Model& m, std::size_t level_index, const double* q, Contact* contact) {
        if (planar_path(sc, m, level_index)) return collide_impl<kWantContact, true>(sc, m, level_index, q, contact);
        return collide_impl<kWantContact, false>(sc, m, level_index, q, contact);
    }

    // The first colliding configuration of a batch, or -1; the path is chosen once per batch.
    template <bool kPlanar>
    std::int64_t first(const CollisionScene& sc, const Model& m, std::size_t level_index, const double* q, std::size_t count,
                       std::size_t stride) {
        for (std::size_t c = 0; c < count; ++c)
            if (collide_impl<false, kPlanar>(sc, m, level_index, q + c * stride, nullptr)) return static_cast<std::int64_t>(c);
        return -1;
    }

    // kPlanar: the chain stays in the plane (checked at construction), so frames keep the upper
    // 2x2 block of the rotation and x, y: the same operations as the 3D path on the entries that
    // are not exact zeros there, hence the same numbers and verdicts.
    template <bool kWantContact, bool kPlanar>
    bool collide_impl(const CollisionScene& sc, const Model& m, std::size_t level_index, const double* q, Contact* contact) {
        const Level& level = m.levels[level_index];
        const Chain& chain = m.chain;
        const double* joints = q + sc.level_joint_offset[level_index];
        if constexpr (kPlanar && !kWantContact) {
            if (first_link_hit(sc, m, level_index, joints)) return true;
        }
        const double* r = sc.reach[level_index].data();
        const std::uint32_t begin = level.body_begin, end = level.body_end;
        const std::uint32_t pair_begin = sc.pairs_begin[level_index], pair_end = sc.pairs_end[level_index];
        const bool has_pairs = pair_begin < pair_end;
        bool clear = sc.obstacles.empty();
        if (sc.ball && !clear) {
            const Vec3 at = base_position(chain, level.base, q);
            if (level.base == BaseMode::None) {
                clear = fixed_base_ball_clear<kPlanar>(sc, m, level_index);
            } else if (BallStats& st = ball_stats[level_index]; st.worth_trying()) {
                clear = ball_clear<kPlanar>(sc, at, r[0]);
                st.record(clear);
            }
            if (clear && !has_pairs) return false;
        }
        if constexpr (kPlanar) {
            Frame2& b = frames2[0];
            switch (level.base) {
                case BaseMode::R2: b = {1, 0, 0, 1, q[0], q[1]}; break;
                case BaseMode::SE2: {
                    double sn = 0, cs = 1;
                    sin_cos(q[2], sn, cs);
                    b = {cs, -sn, sn, cs, q[0], q[1]};
                    break;
                }
                default: {
                    const Pose& t = chain.base_pose;
                    b = {t.rot.m[0], t.rot.m[1], t.rot.m[3], t.rot.m[4], t.pos.x, t.pos.y};
                    break;
                }
            }
        } else {
            frames[0] = base_frame(chain, level, q);
        }
        std::size_t placed = 0;  // frames 0..placed are valid
        // With self pairs the rest of the chain is needed anyway, and a ball test per frame
        // costs about what it saves; without them a clear ball ends the query.
        const bool ball_per_frame = sc.ball && !has_pairs;
        const LinkStep* steps = sc.steps.data();
        for (std::uint32_t i = begin; i < end; ++i) {
            const std::size_t f = m.bodies.frame[i];
            for (; placed < f; ++placed) {
                if constexpr (kPlanar) {
                    next_frame2(steps[placed], frames2[placed], joints, frames2[placed + 1]);
                    if (ball_per_frame && ball_clear<true>(sc, {frames2[placed + 1].x, frames2[placed + 1].y, 0}, r[placed + 1]))
                        return false;
                } else {
                    next_frame(steps[placed], frames[placed], joints, frames[placed + 1]);
                    if (ball_per_frame && ball_clear<false>(sc, frames[placed + 1].pos, r[placed + 1])) return false;
                }
            }
            if constexpr (kPlanar) place_body2(sc, i, frames2[f]);
            else place_body(sc, i, frames[f]);
            if (clear) continue;
            const std::uint32_t which = hit_obstacle<kPlanar>(sc, i);
            if (which != kNone) {
                if constexpr (kWantContact) *contact = {false, i, which};
                return true;
            }
        }
        const SelfPairs& p = *sc.tested_pairs;
        if constexpr (!kWantContact) {
            if (last_pair >= pair_begin && last_pair < pair_end) {
                const std::uint32_t a = p.a[last_pair], b = p.b[last_pair];
                if (overlaps(body_box[a], body_box[b]) && np::overlap(body[a], body[b])) return true;
            }
        }
        for (std::uint32_t k = pair_begin; k < pair_end; ++k) {
            const std::uint32_t a = p.a[k], b = p.b[k];
            if (overlaps(body_box[a], body_box[b]) && np::overlap(body[a], body[b])) {
                if constexpr (kWantContact) *contact = {true, a, b};
                else last_pair = k;
                return true;
            }
        }
        return false;
    }
};

}  // namespace qs
