// The broad phases (engine/collision/broadphase.hpp): the axis masks, near cells and grid
// against brute force, and the reference BVH (tests/support/bvh.hpp) likewise.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "engine/collision/broadphase.hpp"
#include "tests/support/bvh.hpp"

using namespace qs;

TEST_CASE("BVH query equals brute force over 5000 random obstacles") {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-10, 10), s(0.01, 0.5);
    std::vector<Aabb> boxes(5000);
    for (auto& b : boxes) {
        const Vec3 c{u(rng), u(rng), u(rng)};
        const Vec3 e{s(rng), s(rng), s(rng)};
        b = {c - e, c + e};
    }
    const Bvh bvh(boxes);
    std::vector<std::uint32_t> stack(bvh.stack_size());
    CHECK(bvh.stack_size() < 40);
    std::size_t total = 0;
    for (int k = 0; k < 2000; ++k) {
        const Vec3 c{u(rng), u(rng), u(rng)};
        const Vec3 e{2 * s(rng), 2 * s(rng), 2 * s(rng)};
        const Aabb q{c - e, c + e};
        std::vector<std::uint32_t> got, want;
        (void)bvh.any(q, stack.data(), [&](std::uint32_t i) {
            got.push_back(i);
            return false;
        });
        for (std::uint32_t i = 0; i < boxes.size(); ++i)
            if (overlaps(boxes[i], q)) want.push_back(i);
        std::sort(got.begin(), got.end());
        CHECK(got == want);
        total += want.size();
        // Early exit: the first hit stops the query.
        int calls = 0;
        const bool any = bvh.any(q, stack.data(), [&](std::uint32_t) { return ++calls, true; });
        CHECK(any == !want.empty());
        CHECK(calls == (want.empty() ? 0 : 1));
    }
    CHECK(total > 100);
}

TEST_CASE("axis masks: a superset of the overlapping boxes, in increasing order, 1 to 256 boxes") {
    for (const std::size_t n : {1u, 15u, 64u, 65u, 100u, 256u})
        for (const int axes : {2, 3}) {
            std::mt19937_64 rng(23 + n + static_cast<std::size_t>(axes));
            std::uniform_real_distribution<double> u(-5, 5), s(0.01, 1.5);
            std::vector<Aabb> boxes(n);
            for (auto& b : boxes) {
                const Vec3 c{u(rng), u(rng), axes == 2 ? 0.0 : u(rng)};
                const Vec3 e{s(rng), s(rng), axes == 2 ? 0.5 : s(rng)};
                b = {c - e, c + e};
            }
            const AxisMasks masks(boxes, axes);
            std::size_t overlapping = 0, candidates = 0;
            for (int k = 0; k < 3000; ++k) {
                // Queries inside, around and far outside the boxes' extent.
                const double spread = k % 3 == 0 ? 20.0 : 1.0;
                const Vec3 c{spread * u(rng), spread * u(rng), axes == 2 ? 0.0 : spread * u(rng)};
                const Vec3 e{s(rng), s(rng), s(rng)};
                const Aabb q{c - e, c + e};
                std::vector<std::uint32_t> got;
                (void)masks.any(q, [&](std::uint32_t i) {
                    got.push_back(i);
                    return false;
                });
                CHECK(std::is_sorted(got.begin(), got.end()));
                CHECK(std::adjacent_find(got.begin(), got.end()) == got.end());
                for (std::uint32_t i = 0; i < n; ++i)
                    if (overlaps(boxes[i], q)) {
                        ++overlapping;
                        CHECK(std::binary_search(got.begin(), got.end(), i));
                    }
                for (const std::uint32_t i : got) CHECK(i < n);
                candidates += got.size();
                // Early exit: the first candidate that the caller accepts ends the query.
                int calls = 0;
                const bool any = masks.any(q, [&](std::uint32_t) { return ++calls, true; });
                CHECK(any == !got.empty());
                CHECK(calls == (got.empty() ? 0 : 1));
            }
            CHECK(overlapping > 0);
            // A superset, but a useful one: at most a few times the true overlaps, plus a little.
            CHECK(candidates <= 4 * overlapping + 3000);
        }
    // NaN coordinates take no bin out of range.
    const std::vector<Aabb> one = {{{0, 0, 0}, {1, 1, 1}}};
    const AxisMasks masks(one, 3);
    const Aabb nan{{NAN, NAN, NAN}, {NAN, NAN, NAN}};
    (void)masks.any(nan, [](std::uint32_t i) { CHECK(i == 0); return false; });
}

TEST_CASE("near cells list every box within the radius of a point, in increasing order") {
    std::mt19937_64 rng(23);
    std::uniform_real_distribution<double> u(-5, 5), s(0.01, 0.4), big(0.5, 3);
    std::vector<Aabb> boxes(400);
    for (std::size_t i = 0; i < boxes.size(); ++i) {
        const Vec3 c{u(rng), u(rng), u(rng)};
        const double k = i % 50 == 0 ? big(rng) : 1.0;  // a few large boxes
        const Vec3 e{k * s(rng), k * s(rng), k * s(rng)};
        boxes[i] = {c - e, c + e};
    }
    Aabb all = boxes[0];
    for (const Aabb& b : boxes)
        all = {{std::min(all.lo.x, b.lo.x), std::min(all.lo.y, b.lo.y), std::min(all.lo.z, b.lo.z)},
               {std::max(all.hi.x, b.hi.x), std::max(all.hi.y, b.hi.y), std::max(all.hi.z, b.hi.z)}};
    const double radius = 0.3;
    // A region smaller than the grown union on x: points beyond it on x but near boxes must get
    // every box, points far from all boxes none.
    const Aabb region{{-4, all.lo.y - 0.5, all.lo.z - 0.5}, {4, all.hi.y + 0.5, all.hi.z + 0.5}};
    const NearCells near(boxes, all, region, radius, 0.15, std::size_t{1} << 20);
    REQUIRE(!near.empty());
    // Each cell's centre lies in that cell.
    const std::uint32_t* count = near.counts();
    for (std::uint32_t z = 0; z < count[2]; z += 3)
        for (std::uint32_t y = 0; y < count[1]; y += 2)
            for (std::uint32_t x = 0; x < count[0]; ++x)
                REQUIRE(near.cell_of(near.centre(x, y, z)) == (z * count[1] + y) * count[0] + x);
    const auto distance = [](const Aabb& b, Vec3 p) {
        const double dx = std::max({b.lo.x - p.x, p.x - b.hi.x, 0.0}), dy = std::max({b.lo.y - p.y, p.y - b.hi.y, 0.0});
        const double dz = std::max({b.lo.z - p.z, p.z - b.hi.z, 0.0});
        return std::sqrt(dx * dx + dy * dy + dz * dz);
    };
    std::size_t listed = 0, within = 0, within_cells = 0, outside_all = 0;
    for (int k = 0; k < 20000; ++k) {
        // Inside, at cell faces (a coordinate on the lattice) and beyond the region.
        Vec3 p{1.5 * u(rng), 1.5 * u(rng), 1.5 * u(rng)};
        if (k % 4 == 1) p.x = region.lo.x + 0.15 * static_cast<double>(static_cast<int>(u(rng) + 5) * 5 / 5);
        const std::uint32_t c = near.cell_of(p);
        std::vector<std::uint32_t> got(near.begin(c), near.end(c));
        CHECK(std::is_sorted(got.begin(), got.end()));
        const bool in_cells = c < near.cells();
        for (std::uint32_t i = 0; i < boxes.size(); ++i)
            if (distance(boxes[i], p) <= radius) {
                ++within;
                within_cells += in_cells;
                CHECK(std::binary_search(got.begin(), got.end(), i));
            }
        if (in_cells) listed += got.size();
        outside_all += !in_cells && got.size() == boxes.size();
    }
    CHECK(within > 1000);
    CHECK(outside_all > 100);
    // A useful superset: a cell lists boxes within the radius of any of its points.
    CHECK(listed < 10 * within_cells);
    const Vec3 far{all.hi.x + radius + 0.01, 0, 0};
    CHECK(near.begin(near.cell_of(far)) == near.end(near.cell_of(far)));
}

TEST_CASE("grid query equals brute force over 5000 random obstacles, planar and spatial") {
    for (const bool planar : {false, true}) {
        std::mt19937_64 rng(planar ? 17 : 19);
        std::uniform_real_distribution<double> u(-10, 10), s(0.01, 0.5), big(0.5, 6);
        std::vector<Aabb> boxes(5000);
        for (std::size_t i = 0; i < boxes.size(); ++i) {
            const Vec3 c{u(rng), u(rng), planar ? 0.0 : u(rng)};
            // A few large boxes, which span many cells.
            const double k = i % 100 == 0 ? big(rng) : s(rng);
            const Vec3 e{k * s(rng) * 2, k * s(rng) * 2, planar ? 0.5 : k * s(rng) * 2};
            boxes[i] = {c - e, c + e};
        }
        const Grid grid(boxes, planar);
        CHECK(grid.cells() > 1000);
        Grid::Scratch scratch = grid.make_scratch();
        std::size_t total = 0;
        for (int k = 0; k < 3000; ++k) {
            // Queries inside, straddling and outside the obstacles' bounds.
            const Vec3 c{1.3 * u(rng), 1.3 * u(rng), planar ? 0.0 : 1.3 * u(rng)};
            const Vec3 e{2 * s(rng), 2 * s(rng), planar ? 0.1 : 2 * s(rng)};
            const Aabb q{c - e, c + e};
            std::vector<std::uint32_t> got, want;
            (void)grid.any(q, scratch, [&](std::uint32_t i) {
                got.push_back(i);
                return false;
            });
            for (std::uint32_t i = 0; i < boxes.size(); ++i)
                if (overlaps(boxes[i], q)) want.push_back(i);
            std::sort(got.begin(), got.end());
            CHECK(got == want);  // each item once
            total += want.size();
            int calls = 0;
            CHECK(grid.any(q, scratch, [&](std::uint32_t) { return ++calls, true; }) == !want.empty());
            CHECK(calls == (want.empty() ? 0 : 1));
        }
        CHECK(total > 1000);
    }
}
