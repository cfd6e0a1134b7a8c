#include "engine/collision/broadphase.hpp"

#include <algorithm>
#include <cmath>

namespace qs {

namespace {

Aabb merge(const Aabb& a, const Aabb& b) {
    return {{std::min(a.lo.x, b.lo.x), std::min(a.lo.y, b.lo.y), std::min(a.lo.z, b.lo.z)},
            {std::max(a.hi.x, b.hi.x), std::max(a.hi.y, b.hi.y), std::max(a.hi.z, b.hi.z)}};
}

}  // namespace

Grid::Grid(std::span<const Aabb> boxes, bool planar, double cells_per_item)
    : boxes_(boxes.begin(), boxes.end()) {
    if (boxes_.empty()) return;
    Aabb all = boxes_[0];
    std::vector<double> sizes;
    sizes.reserve(boxes_.size());
    for (const Aabb& b : boxes_) {
        all = merge(all, b);
        const Vec3 e = b.hi - b.lo;
        sizes.push_back(planar ? std::max(e.x, e.y) : std::max({e.x, e.y, e.z}));
    }
    lo_ = all.lo;
    hi_ = all.hi;
    std::nth_element(sizes.begin(), sizes.begin() + static_cast<std::ptrdiff_t>(sizes.size() / 2), sizes.end());
    const double median = sizes[sizes.size() / 2];
    const Vec3 ext = hi_ - lo_;
    const int dims = planar ? 2 : 3;
    const double volume = planar ? ext.x * ext.y : ext.x * ext.y * ext.z;
    const double target = cells_per_item * static_cast<double>(boxes_.size());
    double size = volume > 0 ? std::pow(volume / target, 1.0 / dims) : median;
    size = std::max(size, median);
    if (!(size > 0)) size = 1;
    const auto count = [&](double e) {
        const double n = std::ceil(e / size);
        return static_cast<std::uint32_t>(std::clamp(n, 1.0, 1024.0));
    };
    n_[0] = count(ext.x);
    n_[1] = count(ext.y);
    n_[2] = planar ? 1 : count(ext.z);
    // A cell count per axis over the whole extent; inv maps a coordinate to its cell.
    inv_ = {ext.x > 0 ? n_[0] / ext.x : 0, ext.y > 0 ? n_[1] / ext.y : 0, ext.z > 0 ? n_[2] / ext.z : 0};
    const std::size_t cells = std::size_t{n_[0]} * n_[1] * n_[2];
    std::vector<std::uint32_t> counts(cells + 1, 0);
    const auto range = [&](const Aabb& b, std::uint32_t r[6]) {
        r[0] = cell(b.lo.x, lo_.x, inv_.x, n_[0]);
        r[1] = cell(b.hi.x, lo_.x, inv_.x, n_[0]);
        r[2] = cell(b.lo.y, lo_.y, inv_.y, n_[1]);
        r[3] = cell(b.hi.y, lo_.y, inv_.y, n_[1]);
        r[4] = cell(b.lo.z, lo_.z, inv_.z, n_[2]);
        r[5] = cell(b.hi.z, lo_.z, inv_.z, n_[2]);
    };
    std::uint32_t r[6];
    for (const Aabb& b : boxes_) {
        range(b, r);
        for (std::uint32_t z = r[4]; z <= r[5]; ++z)
            for (std::uint32_t y = r[2]; y <= r[3]; ++y)
                for (std::uint32_t x = r[0]; x <= r[1]; ++x) ++counts[(z * n_[1] + y) * n_[0] + x + 1];
    }
    for (std::size_t c = 0; c < cells; ++c) counts[c + 1] += counts[c];
    start_ = counts;
    items_.resize(start_.back());
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::uint32_t i = 0; i < boxes_.size(); ++i) {
        range(boxes_[i], r);
        for (std::uint32_t z = r[4]; z <= r[5]; ++z)
            for (std::uint32_t y = r[2]; y <= r[3]; ++y)
                for (std::uint32_t x = r[0]; x <= r[1]; ++x) items_[fill[(z * n_[1] + y) * n_[0] + x]++] = i;
    }
}

NearCells::NearCells(std::span<const Aabb> boxes, const Aabb& all, const Aabb& region, double radius, double cell,
                     std::size_t max_cells) {
    if (boxes.empty() || boxes.size() > 65535 || !(cell > 0) || !(radius >= 0)) return;
    // The grown union with a margin: a point beyond it is farther than the radius from every box.
    const double g = radius * (1 + 1e-9) + 1e-9;
    far_lo_[0] = all.lo.x - g, far_lo_[1] = all.lo.y - g, far_lo_[2] = all.lo.z - g;
    far_hi_[0] = all.hi.x + g, far_hi_[1] = all.hi.y + g, far_hi_[2] = all.hi.z + g;
    const double rlo[3] = {region.lo.x, region.lo.y, region.lo.z}, rhi[3] = {region.hi.x, region.hi.y, region.hi.z};
    double total = 1;
    for (int a = 0; a < 3; ++a) {
        const double ext = rhi[a] - rlo[a];
        if (!(ext > 0) || !std::isfinite(ext)) return;
        n_[a] = static_cast<std::uint32_t>(std::clamp(std::ceil(ext / cell), 1.0, 4096.0));
        total *= n_[a];
        lo_[a] = rlo[a];
        inv_[a] = n_[a] / ext;
        side_[a] = 1 / inv_[a];
        nd_[a] = n_[a];
    }
    if (total > static_cast<double>(max_cells)) return;
    outside_ = n_[0] * n_[1] * n_[2];
    // A computed cell index may be off by one at a cell face (rounding in (p - lo) * inv): each
    // cell's list is built for the cell grown by a margin far above that rounding.
    const double h[3] = {(rhi[0] - rlo[0]) / n_[0], (rhi[1] - rlo[1]) / n_[1], (rhi[2] - rlo[2]) / n_[2]};
    std::vector<std::vector<std::uint16_t>> lists(outside_);
    for (std::size_t i = 0; i < boxes.size(); ++i) {
        const Aabb& b = boxes[i];
        const double blo[3] = {b.lo.x, b.lo.y, b.lo.z}, bhi[3] = {b.hi.x, b.hi.y, b.hi.z};
        std::uint32_t first[3], last[3];
        bool none = false;
        for (int a = 0; a < 3; ++a) {
            const double f = std::floor((blo[a] - radius - lo_[a]) / h[a]) - 1;
            const double l = std::floor((bhi[a] + radius - lo_[a]) / h[a]) + 1;
            if (l < 0 || f > n_[a] - 1.0) none = true;
            first[a] = static_cast<std::uint32_t>(std::clamp(f, 0.0, n_[a] - 1.0));
            last[a] = static_cast<std::uint32_t>(std::clamp(l, 0.0, n_[a] - 1.0));
        }
        if (none) continue;
        for (std::uint32_t z = first[2]; z <= last[2]; ++z)
            for (std::uint32_t y = first[1]; y <= last[1]; ++y)
                for (std::uint32_t x = first[0]; x <= last[0]; ++x) {
                    const std::uint32_t c[3] = {x, y, z};
                    double d2 = 0;
                    for (int a = 0; a < 3; ++a) {
                        const double margin = 1e-6 * h[a];
                        const double clo = lo_[a] + c[a] * h[a] - margin, chi = lo_[a] + (c[a] + 1) * h[a] + margin;
                        const double gap = std::max({blo[a] - chi, clo - bhi[a], 0.0});
                        d2 += gap * gap;
                    }
                    if (d2 <= radius * radius) lists[(z * n_[1] + y) * n_[0] + x].push_back(static_cast<std::uint16_t>(i));
                }
    }
    start_.assign(std::size_t{outside_} + 3, 0);
    for (std::uint32_t c = 0; c < outside_; ++c) start_[c + 1] = start_[c] + static_cast<std::uint32_t>(lists[c].size());
    start_[outside_ + 1] = start_[outside_];
    start_[outside_ + 2] = start_[outside_ + 1] + static_cast<std::uint32_t>(boxes.size());
    items_.reserve(start_.back());
    for (const auto& l : lists) items_.insert(items_.end(), l.begin(), l.end());
    for (std::size_t i = 0; i < boxes.size(); ++i) items_.push_back(static_cast<std::uint16_t>(i));
}

AxisMasks::AxisMasks(std::span<const Aabb> boxes, int axes)
    : axes_(axes), words_(static_cast<std::uint32_t>(std::max<std::size_t>(1, (boxes.size() + 63) / 64))),
      size_(boxes.size()) {
    starts_.assign(std::size_t{3} * kBins * words_, 0);
    ends_.assign(std::size_t{3} * kBins * words_, 0);
    all_.assign(words_, 0);
    if (boxes.empty()) return;
    Aabb all = boxes[0];
    for (const Aabb& b : boxes) all = merge(all, b);
    const double alo[3] = {all.lo.x, all.lo.y, all.lo.z}, ahi[3] = {all.hi.x, all.hi.y, all.hi.z};
    for (int a = 0; a < 3; ++a) {
        lo_[a] = alo[a];
        const double ext = ahi[a] - alo[a];
        inv_[a] = ext > 0 && std::isfinite(ext) ? kBins / ext : 0;
    }
    for (std::size_t i = 0; i < boxes.size(); ++i) {
        const std::size_t w = i / 64;
        const std::uint64_t bit = std::uint64_t{1} << (i % 64);
        all_[w] |= bit;
        const double blo[3] = {boxes[i].lo.x, boxes[i].lo.y, boxes[i].lo.z};
        const double bhi[3] = {boxes[i].hi.x, boxes[i].hi.y, boxes[i].hi.z};
        for (int a = 0; a < 3; ++a) {
            const std::uint32_t first = bin(blo[a], a), last = bin(bhi[a], a);
            for (std::uint32_t b = first; b < kBins; ++b) starts_[(a * kBins + b) * words_ + w] |= bit;
            for (std::uint32_t b = 0; b <= last; ++b) ends_[(a * kBins + b) * words_ + w] |= bit;
        }
    }
}

}  // namespace qs
