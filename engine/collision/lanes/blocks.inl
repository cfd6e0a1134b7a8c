// The lane path's blocks (part of collision_lanes_impl.hpp): W configurations through the whole
// chain, on the planar path (block2) or in space (block3), and the every-verdict sieve.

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
