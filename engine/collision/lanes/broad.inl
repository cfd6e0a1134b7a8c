// The lane path's broad phase (part of collision_lanes_impl.hpp): the reach balls, the obstacle
// boxes against the lanes' body boxes, and a body's candidates by Model::obstacle_mode.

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

// ball_clear (scalar_query.hpp): the lanes whose ball (c, r) misses every obstacle box.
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
    const vd c = (vtrunc(tz) * splat(n.n[1]) + vtrunc(ty)) * splat(n.n[0]) + vtrunc(tx);
    store_cells(c, cell);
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
        // centre (scene.hpp) computes it, its cell as NearCells::cell_of, in the lanes.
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
