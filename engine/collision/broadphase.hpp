#pragma once
// Obstacle broad phases over axis-aligned boxes, built once, queried without allocation:
//   Grid: a uniform grid of cells, each listing the items whose box meets it (compressed rows),
//         queried with a caller-owned stamp per item so that an item met in several cells is
//         tested once. The checker uses the grid: a body's box meets few cells and a cell holds
//         few items, where a bounding-volume tree costs a dozen node tests per body.
//   AxisMasks: for up to 256 items, per axis and bin, bit masks of the items that start at or
//         before the bin and of those that end at or after it; a query ANDs four masks per axis
//         (no cells, no stamps). The checker uses it up to 64 obstacles.
//   NearCells: a uniform grid whose cells list the items within a radius of the cell: a body in
//         a ball of that radius takes the one cell of the ball's centre (no range, no stamps).
//         The checker uses it in space beyond the masks.
#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/core/math.hpp"

namespace qs {

struct Aabb {
    Vec3 lo, hi;
};

inline bool overlaps(const Aabb& a, const Aabb& b) {
    return a.lo.x <= b.hi.x && b.lo.x <= a.hi.x && a.lo.y <= b.hi.y && b.lo.y <= a.hi.y &&
           a.lo.z <= b.hi.z && b.lo.z <= a.hi.z;
}

class Grid {
public:
    // Per-query scratch: a stamp per item and the current query's stamp.
    struct Scratch {
        std::vector<std::uint32_t> stamp;
        std::uint32_t now = 0;
    };

    Grid() = default;
    // `planar`: every box spans z = 0, so the grid has one layer. Roughly `cells_per_item` cells
    // per item, none smaller than the median item box.
    explicit Grid(std::span<const Aabb> boxes, bool planar, double cells_per_item = 4);

    [[nodiscard]] Scratch make_scratch() const { return {std::vector<std::uint32_t>(boxes_.size(), 0), 0}; }

    // Calls hit(item) once for every item whose box overlaps `query`, until hit returns true;
    // returns whether it did.
    template <class Hit>
    bool any(const Aabb& query, Scratch& scratch, Hit&& hit) const {
        if (boxes_.empty()) return false;
        if (query.hi.x < lo_.x || query.hi.y < lo_.y || query.hi.z < lo_.z || query.lo.x > hi_.x ||
            query.lo.y > hi_.y || query.lo.z > hi_.z)
            return false;
        if (++scratch.now == 0) {  // wrapped: forget every stamp
            std::fill(scratch.stamp.begin(), scratch.stamp.end(), 0u);
            scratch.now = 1;
        }
        const std::uint32_t now = scratch.now;
        const std::uint32_t x0 = cell(query.lo.x, lo_.x, inv_.x, n_[0]), x1 = cell(query.hi.x, lo_.x, inv_.x, n_[0]);
        const std::uint32_t y0 = cell(query.lo.y, lo_.y, inv_.y, n_[1]), y1 = cell(query.hi.y, lo_.y, inv_.y, n_[1]);
        const std::uint32_t z0 = cell(query.lo.z, lo_.z, inv_.z, n_[2]), z1 = cell(query.hi.z, lo_.z, inv_.z, n_[2]);
        for (std::uint32_t z = z0; z <= z1; ++z)
            for (std::uint32_t y = y0; y <= y1; ++y) {
                const std::uint32_t row = (z * n_[1] + y) * n_[0];
                const std::uint32_t begin = start_[row + x0], end = start_[row + x1 + 1];
                for (std::uint32_t k = begin; k < end; ++k) {
                    const std::uint32_t item = items_[k];
                    if (scratch.stamp[item] == now) continue;
                    scratch.stamp[item] = now;
                    if (overlaps(boxes_[item], query) && hit(item)) return true;
                }
            }
        return false;
    }

    [[nodiscard]] std::size_t cells() const { return start_.empty() ? 0 : start_.size() - 1; }
    [[nodiscard]] std::size_t entries() const { return items_.size(); }

private:
    // Branch-free clamp into [0, n - 1] (random queries make the branches unpredictable).
    static std::uint32_t cell(double v, double lo, double inv, std::uint32_t n) {
        const double c = std::min(std::max((v - lo) * inv, 0.0), static_cast<double>(n - 1));
        return static_cast<std::uint32_t>(c);
    }

    Vec3 lo_, hi_, inv_;  // grid bounds and cells per unit length
    std::uint32_t n_[3] = {1, 1, 1};
    // Cells in x-major rows; a row's cells are consecutive so that a query's x range in one row
    // is one span of items_ (an item meeting several of those cells appears several times).
    std::vector<std::uint32_t> start_;  // cells + 1 offsets into items_
    std::vector<std::uint32_t> items_;
    std::vector<Aabb> boxes_;
};

// NearCells: a uniform grid over a region, each cell listing (in increasing order) the items whose
// box comes within `radius` of the cell. Every item within `radius` of a point of the cell is
// listed, so a body inside a ball of that radius around a point p needs the one cell of p: no
// range of cells, no stamps against an item met twice. Outside the region a point farther than
// `radius` from every box gets none, any other every item (the region covers the boxes grown by
// the radius where bodies can be; the rest must stay correct, not fast).
class NearCells {
public:
    NearCells() = default;
    // `region`: where query points are expected; cells of about `cell` on each side, at most
    // `max_cells` of them (else the instance stays empty()). `all`: the union of the boxes.
    NearCells(std::span<const Aabb> boxes, const Aabb& all, const Aabb& region, double radius, double cell,
              std::size_t max_cells);

    [[nodiscard]] bool empty() const { return start_.empty(); }
    // The cell of p; outside the region cells() (no item) or cells() + 1 (every item).
    [[nodiscard]] std::uint32_t cell_of(Vec3 p) const {
        const double tx = (p.x - lo_[0]) * inv_[0], ty = (p.y - lo_[1]) * inv_[1], tz = (p.z - lo_[2]) * inv_[2];
        if (!(tx >= 0 && tx < nd_[0] && ty >= 0 && ty < nd_[1] && tz >= 0 && tz < nd_[2])) [[unlikely]]
            return outside(p);
        return (static_cast<std::uint32_t>(tz) * n_[1] + static_cast<std::uint32_t>(ty)) * n_[0] +
               static_cast<std::uint32_t>(tx);
    }
    [[nodiscard]] std::uint32_t outside(Vec3 p) const {
        const bool far = p.x < far_lo_[0] || p.x > far_hi_[0] || p.y < far_lo_[1] || p.y > far_hi_[1] ||
                         p.z < far_lo_[2] || p.z > far_hi_[2];
        return far ? outside_ : outside_ + 1;
    }
    // Items of a cell from cell_of.
    [[nodiscard]] const std::uint16_t* begin(std::uint32_t c) const { return items_.data() + start_[c]; }
    [[nodiscard]] const std::uint16_t* end(std::uint32_t c) const { return items_.data() + start_[c + 1]; }
    [[nodiscard]] std::size_t cells() const { return outside_; }
    [[nodiscard]] std::size_t entries() const { return items_.size(); }
    // Plain data for the lane path (collision_lanes.hpp).
    [[nodiscard]] const double* lo() const { return lo_; }
    [[nodiscard]] const double* inv() const { return inv_; }
    [[nodiscard]] const double* limits() const { return nd_; }
    [[nodiscard]] const std::uint32_t* counts() const { return n_; }
    [[nodiscard]] const std::uint32_t* starts() const { return start_.data(); }
    [[nodiscard]] const std::uint16_t* items() const { return items_.data(); }
    // The centre of cell (x, y, z) (its index is (z * counts()[1] + y) * counts()[0] + x).
    [[nodiscard]] Vec3 centre(std::uint32_t x, std::uint32_t y, std::uint32_t z) const {
        return {lo_[0] + (x + 0.5) * side_[0], lo_[1] + (y + 0.5) * side_[1], lo_[2] + (z + 0.5) * side_[2]};
    }
    [[nodiscard]] const double* far_lo() const { return far_lo_; }
    [[nodiscard]] const double* far_hi() const { return far_hi_; }

private:
    double lo_[3] = {0, 0, 0}, inv_[3] = {0, 0, 0}, nd_[3] = {0, 0, 0}, side_[3] = {0, 0, 0};
    std::uint32_t n_[3] = {0, 0, 0};
    double far_lo_[3] = {0, 0, 0}, far_hi_[3] = {0, 0, 0};  // beyond: farther than the radius from every box
    std::uint32_t outside_ = 0;
    std::vector<std::uint32_t> start_;  // cells + 3 offsets (then the two outside lists: none, all)
    std::vector<std::uint16_t> items_;
};

class AxisMasks {
public:
    static constexpr std::size_t kMaxItems = 256;
    static constexpr std::uint32_t kBins = 64;

    AxisMasks() = default;
    // `axes` 2: leave z out (a planar scene, where every box spans z = 0); the candidates are
    // then a larger superset, never a smaller one. At most kMaxItems boxes.
    AxisMasks(std::span<const Aabb> boxes, int axes);

    // Calls hit(item), in increasing item order, for a superset of the items whose box overlaps
    // `query` (every one whose box does), until hit returns true; returns whether it did. The
    // caller tests the box itself.
    template <class Hit>
    bool any(const Aabb& query, Hit&& hit) const {
        return axes_ == 2 ? any_impl<2>(query, hit) : any_impl<3>(query, hit);
    }

    [[nodiscard]] std::size_t size() const { return size_; }
    // Plain data for the lane path (collision_lanes.hpp), one word of items only.
    [[nodiscard]] int axes() const { return axes_; }
    [[nodiscard]] std::uint32_t words() const { return words_; }
    [[nodiscard]] const double* lo() const { return lo_; }
    [[nodiscard]] const double* inv() const { return inv_; }
    [[nodiscard]] const std::uint64_t* starts() const { return starts_.data(); }
    [[nodiscard]] const std::uint64_t* ends() const { return ends_.data(); }
    [[nodiscard]] std::uint64_t all() const { return all_.empty() ? 0 : all_[0]; }

private:
    // Monotone in v (the superset argument needs only that); std::max(0.0, NaN) is 0. The
    // clamps are branches (GCC emits no maxsd without -ffinite-math-only), rarely taken: bodies
    // mostly lie within the obstacles' extent.
    [[nodiscard]] std::uint32_t bin(double v, int axis) const {
        const double c = std::min(std::max(0.0, (v - lo_[axis]) * inv_[axis]), double{kBins - 1});
        return static_cast<std::uint32_t>(c);
    }

    template <int kAxes, class Hit>
    bool any_impl(const Aabb& query, Hit& hit) const {
        const double lo[3] = {query.lo.x, query.lo.y, query.lo.z}, hi[3] = {query.hi.x, query.hi.y, query.hi.z};
        const std::uint64_t* starts = starts_.data();
        const std::uint64_t* ends = ends_.data();
        if (words_ == 1) {
            std::uint64_t m = all_[0];
            for (int a = 0; a < kAxes; ++a) m &= starts[a * kBins + bin(hi[a], a)] & ends[a * kBins + bin(lo[a], a)];
            for (; m; m &= m - 1)
                if (hit(static_cast<std::uint32_t>(__builtin_ctzll(m)))) return true;
            return false;
        }
        std::uint64_t m[kMaxItems / 64];
        for (std::uint32_t w = 0; w < words_; ++w) m[w] = all_[w];
        for (int a = 0; a < kAxes; ++a) {
            const std::uint64_t* s = starts + (a * kBins + bin(hi[a], a)) * words_;
            const std::uint64_t* e = ends + (a * kBins + bin(lo[a], a)) * words_;
            for (std::uint32_t w = 0; w < words_; ++w) m[w] &= s[w] & e[w];
        }
        for (std::uint32_t w = 0; w < words_; ++w)
            for (std::uint64_t b = m[w]; b; b &= b - 1)
                if (hit(static_cast<std::uint32_t>(w * 64 + __builtin_ctzll(b)))) return true;
        return false;
    }

    int axes_ = 0;
    std::uint32_t words_ = 1;
    std::size_t size_ = 0;
    double lo_[3] = {0, 0, 0}, inv_[3] = {0, 0, 0};
    // [axis][bin][word]: items whose box starts in a bin <= this one / ends in a bin >= it.
    std::vector<std::uint64_t> starts_, ends_;
    std::vector<std::uint64_t> all_;  // every item (masks out the unused bits of the last word)
};

}  // namespace qs
