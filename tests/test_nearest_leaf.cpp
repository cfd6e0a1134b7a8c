// The leaf kernels of qs::NearestIndex against brute force at their edges: the float filter of
// joint-only levels (every stride, near-ties below float resolution, large coordinates, the
// fallback beyond its range), wrapped joints at the +-pi seam and SE(3) near-antipodal
// quaternions for the double kernels, with erased nodes throughout.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "engine/nearest.hpp"
#include "engine/rng.hpp"
#include "engine/space.hpp"

namespace {

constexpr double kPi = std::numbers::pi;

qs::Metric joints(std::size_t n, double lo, double hi, qs::BaseMode base = qs::BaseMode::None) {
    qs::Level l;
    l.base = base;
    if (base == qs::BaseMode::SE3) {
        l.lower = {-5, -5, -5, -1, -1, -1, -1};
        l.upper = {5, 5, 5, 1, 1, 1, 1};
    }
    l.joint_dofs = static_cast<std::uint16_t>(n);
    for (std::size_t j = 0; j < n; ++j) {
        l.lower.push_back(lo);
        l.upper.push_back(hi);
    }
    l.stride = static_cast<std::uint16_t>(l.lower.size());
    return qs::metric_for(l);
}

// Brute force over the live ids (ties: the lowest id): qs::nearest_brute_force over the live
// nodes, in id order, mapped back to their ids.
std::int64_t brute(const qs::Metric& m, const std::vector<double>& pts, const std::vector<std::uint8_t>& erased,
                   const double* q) {
    const std::size_t n = m.stride();
    std::vector<double> live;
    std::vector<std::int64_t> ids;
    for (std::size_t i = 0; i < erased.size(); ++i)
        if (!erased[i]) {
            live.insert(live.end(), pts.begin() + static_cast<std::ptrdiff_t>(i * n),
                        pts.begin() + static_cast<std::ptrdiff_t>(i * n + n));
            ids.push_back(static_cast<std::int64_t>(i));
        }
    const std::int64_t j = qs::nearest_brute_force(m, live, ids.size(), q);
    return j < 0 ? -1 : ids[static_cast<std::size_t>(j)];
}

// Indexes `pts` in id order, then checks `queries` (each stride doubles) against brute force,
// before and after erasing every third node and then the winners of some queries.
std::size_t mismatches(const qs::Metric& m, const std::vector<double>& pts, const std::vector<double>& queries) {
    const std::size_t n = m.stride(), count = pts.size() / n;
    qs::NearestIndex index(m, &pts);
    for (std::uint32_t i = 0; i < count; ++i) index.insert(i);
    std::vector<std::uint8_t> erased(count, 0);
    std::size_t bad = 0;
    const auto check_all = [&] {
        for (std::size_t t = 0; t * n < queries.size(); ++t)
            if (index.nearest(queries.data() + t * n) != brute(m, pts, erased, queries.data() + t * n)) ++bad;
    };
    check_all();
    for (std::size_t i = 0; i < count; i += 3) {
        index.erase(static_cast<std::uint32_t>(i));
        erased[i] = 1;
    }
    check_all();
    for (std::size_t t = 0; t * n < queries.size(); t += 7) {
        const std::int64_t w = index.nearest(queries.data() + t * n);
        if (w < 0) continue;
        index.erase(static_cast<std::uint32_t>(w));
        erased[static_cast<std::size_t>(w)] = 1;
        if (index.nearest(queries.data() + t * n) != brute(m, pts, erased, queries.data() + t * n)) ++bad;
    }
    check_all();
    return bad;
}

}  // namespace

TEST_CASE("joint levels of every stride, clustered and uniform") {
    // Strides 1 to 12 have their own kernels, larger ones the generic stride; sizes from one
    // partial leaf to several levels of the tree.
    qs::Rng rng(21);
    for (std::size_t n = 1; n <= 17; ++n)
        for (std::size_t count : {1, 5, 31, 33, 100, 700}) {
            const qs::Metric m = joints(n, -3, 3);
            std::vector<double> pts, queries;
            for (std::size_t i = 0; i < count; ++i)
                for (std::size_t k = 0; k < n; ++k) pts.push_back(rng.uniform(-0.5, 0.5) + (k == 0 ? -2.0 : 0.0));
            for (int t = 0; t < 60; ++t)
                for (std::size_t k = 0; k < n; ++k) queries.push_back(rng.uniform(-3, 3));
            CAPTURE(n);
            CAPTURE(count);
            CHECK(mismatches(m, pts, queries) == 0);
        }
}

TEST_CASE("near-ties below float resolution are decided by the exact distance") {
    // Points that differ from each other by 1e-12 to 1e-7, far below a float's resolution at
    // their magnitude, so that many float keys are equal; and queries among them.
    qs::Rng rng(22);
    for (double scale : {1.0, 1e3, 1e6}) {
        const qs::Metric m = joints(7, -3, scale * 4);  // linear joints (see below), so the float filter
        REQUIRE(m.kind[0] == qs::CoordKind::Linear);
        std::vector<double> pts, queries;
        std::vector<double> centre(7);
        for (double& c : centre) c = scale * rng.uniform(-3, 3);
        for (int i = 0; i < 400; ++i)
            for (std::size_t k = 0; k < 7; ++k) {
                const double eps = std::pow(10.0, -7.0 - static_cast<double>(rng.below(6)));
                pts.push_back(centre[k] + scale * eps * static_cast<double>(static_cast<int>(rng.below(9)) - 4));
            }
        for (int i = 0; i < 40; ++i) pts.insert(pts.end(), pts.begin() + 7 * i, pts.begin() + 7 * i + 7);  // exact duplicates
        for (int t = 0; t < 200; ++t)
            for (std::size_t k = 0; k < 7; ++k)
                queries.push_back(t % 2 == 0 ? pts[7 * rng.below(400) + k] + scale * 1e-9 * rng.uniform(-1, 1)
                                             : centre[k] + scale * rng.uniform(-1, 1));
        CAPTURE(scale);
        CHECK(mismatches(m, pts, queries) == 0);
    }
}

TEST_CASE("coordinates beyond the float filter's range") {
    // A node at 1e31 (beyond the filter's range: queries take the double kernel from then on),
    // and queries beyond it too.
    // (A lower limit above -pi keeps the joints linear: limits spanning the circle from -pi wrap.)
    const qs::Metric m = joints(4, -3, 1e32);
    REQUIRE(m.kind[0] == qs::CoordKind::Linear);
    qs::Rng rng(23);
    std::vector<double> pts, queries;
    for (int i = 0; i < 200; ++i)
        for (int k = 0; k < 4; ++k) pts.push_back(rng.uniform(-1, 1));
    std::vector<double> q;
    for (int t = 0; t < 50; ++t)
        for (int k = 0; k < 4; ++k) q.push_back(rng.uniform(-1, 1));
    CHECK(mismatches(m, pts, q) == 0);
    for (int k = 0; k < 4; ++k) pts.push_back(k == 2 ? 1e31 : 0.0);
    for (int t = 0; t < 10; ++t)
        for (int k = 0; k < 4; ++k) q.push_back(k == 2 ? 2e31 : rng.uniform(-1, 1));
    CHECK(mismatches(m, pts, q) == 0);
    pts.resize(200 * 4);
    std::vector<double> far = {1e35, 0, 0, 0, -1e38, 1, 1, 1, 0.5, 0.5, 0.5, 1e300};
    CHECK(mismatches(m, pts, far) == 0);
}

TEST_CASE("wrapped joints at the seam") {
    // Two continuous joints among revolute ones: nodes just below +pi (some stored a turn or two
    // away), queries just above -pi, where the wrapped difference is small.
    qs::Level l;
    l.joint_dofs = 4;
    l.lower = {-2, -kPi, -kPi, -1};
    l.upper = {2, kPi, kPi, 1};
    l.stride = 4;
    const qs::Metric m = qs::metric_for(l);
    qs::Rng rng(24);
    std::vector<double> pts, queries;
    for (int i = 0; i < 600; ++i) {
        const double turns = 2 * kPi * static_cast<double>(i % 5 == 0 ? static_cast<int>(rng.below(5)) - 2 : 0);
        pts.insert(pts.end(), {rng.uniform(-2, 2), kPi - rng.uniform(0, 0.2) + turns, rng.uniform(-kPi, kPi),
                               rng.uniform(-1, 1)});
    }
    for (int t = 0; t < 200; ++t)
        queries.insert(queries.end(), {rng.uniform(-2, 2), -kPi + rng.uniform(0, 0.2), rng.uniform(-kPi, kPi),
                                       rng.uniform(-1, 1)});
    CHECK(mismatches(m, pts, queries) == 0);
}

TEST_CASE("SE(3) near-antipodal quaternions") {
    // Nodes at q or -q plus small noise, queries at -q: the same rotation up to sign.
    const qs::Metric m = joints(2, -2, 2, qs::BaseMode::SE3);
    qs::Rng rng(25);
    std::vector<double> pts, queries;
    std::vector<qs::Quat> rots;
    for (int i = 0; i < 30; ++i) rots.push_back(rng.quaternion());
    const auto noisy = [&](const qs::Quat& r, double sign, double eps, std::vector<double>& out) {
        double v[4] = {sign * r.x + eps * rng.uniform(-1, 1), sign * r.y + eps * rng.uniform(-1, 1),
                       sign * r.z + eps * rng.uniform(-1, 1), sign * r.w + eps * rng.uniform(-1, 1)};
        const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
        out.insert(out.end(), {0.1 * rng.uniform(-1, 1), 0.1 * rng.uniform(-1, 1), 0.1 * rng.uniform(-1, 1)});
        for (double c : v) out.push_back(c / len);
        out.insert(out.end(), {0.1 * rng.uniform(-1, 1), 0.1 * rng.uniform(-1, 1)});
    };
    for (int i = 0; i < 900; ++i) noisy(rots[rng.below(30)], i % 2 == 0 ? 1.0 : -1.0, i % 3 == 0 ? 1e-9 : 1e-3, pts);
    for (int t = 0; t < 300; ++t) noisy(rots[rng.below(30)], -1.0, t % 2 == 0 ? 0.0 : 1e-6, queries);
    CHECK(mismatches(m, pts, queries) == 0);
}
