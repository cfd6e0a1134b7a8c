// The leaf kernels of qs::NearestIndex against brute force at their edges: the float filter of
// joint-only levels (every stride, near-ties below float resolution, large coordinates, the
// fallback beyond its range), wrapped joints at the +-pi seam and SE(3) near-antipodal
// quaternions for the double kernels, with erased nodes throughout. The float filter runs in the
// flat scan of small trees (with either key kernel, SSE2 and AVX2) and in the kd-tree's leaves.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <vector>

#include "engine/collision/collision.hpp"
#include "engine/nearest/nearest_keys.hpp"

#include "engine/nearest/nearest.hpp"
#include "engine/core/rng.hpp"
#include "engine/core/space.hpp"

namespace {

constexpr double kPi = std::numbers::pi;

qs::Metric joints(std::size_t n, double lo, double hi, qs::BaseMode base = qs::BaseMode::None) {
    qs::Level l;
    l.base = base;
    if (base == qs::BaseMode::SE3) {
        l.lower = {-5, -5, -5, -1, -1, -1, -1};
        l.upper = {5, 5, 5, 1, 1, 1, 1};
    } else if (base == qs::BaseMode::SE2) {
        l.lower = {-5, -5, -std::numbers::pi};
        l.upper = {5, 5, std::numbers::pi};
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
// isa: the key kernel's instruction set (the default one when Scalar).
std::size_t mismatches(const qs::Metric& m, const std::vector<double>& pts, const std::vector<double>& queries,
                       qs::SimdIsa isa = qs::SimdIsa::Scalar) {
    const std::size_t n = m.stride(), count = pts.size() / n;
    qs::NearestIndex index(m, &pts);
    if (isa != qs::SimdIsa::Scalar) REQUIRE(index.set_simd(isa));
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
    l.continuous = {0, 1, 1, 0};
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

TEST_CASE("SE(2) and SE(3) levels: near-ties below float resolution, the pose filter's edge") {
    // As the joint case above, for the pose filter (PoseFloat): nodes around a centre that differ
    // by 1e-12 to 1e-7 in every coordinate (quaternions renormalised, angles within the seam),
    // exact duplicates, and queries on and among them; positions at scale 1 and 1e3.
    qs::Rng rng(31);
    for (const qs::BaseMode base : {qs::BaseMode::SE2, qs::BaseMode::SE3})
        for (double scale : {1.0, 1e3}) {
            const qs::Metric m = joints(3, -3, 3, base);
            const std::size_t n = m.stride(), pos = base == qs::BaseMode::SE2 ? 2 : 3;
            std::vector<double> centre(n);
            for (std::size_t k = 0; k < n; ++k) centre[k] = rng.uniform(-2.5, 2.5) * (k < pos ? scale : 1.0);
            if (base == qs::BaseMode::SE3) {
                const qs::Quat r = rng.quaternion();
                centre[3] = r.x, centre[4] = r.y, centre[5] = r.z, centre[6] = r.w;
            }
            const auto near = [&](std::vector<double>& out) {
                const std::size_t at = out.size();
                for (std::size_t k = 0; k < n; ++k) {
                    const double eps = std::pow(10.0, -7.0 - static_cast<double>(rng.below(6)));
                    out.push_back(centre[k] + (k < pos ? scale : 1.0) * eps * static_cast<double>(static_cast<int>(rng.below(9)) - 4));
                }
                if (base == qs::BaseMode::SE3) {
                    double len = 0;
                    for (std::size_t k = 3; k < 7; ++k) len += out[at + k] * out[at + k];
                    for (std::size_t k = 3; k < 7; ++k) out[at + k] /= std::sqrt(len);
                }
            };
            std::vector<double> pts, queries;
            for (int i = 0; i < 400; ++i) near(pts);
            for (int i = 0; i < 40; ++i) pts.insert(pts.end(), pts.begin() + n * i, pts.begin() + n * i + n);
            for (int t = 0; t < 200; ++t) {
                if (t % 2 == 0) {
                    const std::size_t i = n * rng.below(400);
                    queries.insert(queries.end(), pts.begin() + static_cast<std::ptrdiff_t>(i),
                                   pts.begin() + static_cast<std::ptrdiff_t>(i + n));
                } else {
                    near(queries);
                }
            }
            CAPTURE(scale);
            CAPTURE(static_cast<int>(base));
            CHECK(mismatches(m, pts, queries) == 0);
        }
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

namespace {

// The key kernels this CPU can run.
std::vector<qs::SimdIsa> key_isas() {
    std::vector<qs::SimdIsa> isas = {qs::SimdIsa::Sse2};
    if (qs::simd_supported(qs::SimdIsa::Avx2)) isas.push_back(qs::SimdIsa::Avx2);
    return isas;
}

// The flat scan's reach for a stride (NearestIndex: 64 x stride^2 ids with AVX2, 16 x with SSE2,
// at most kFlatMax).
std::size_t flat_max(std::size_t n, qs::SimdIsa isa) {
    return std::min<std::size_t>(qs::NearestIndex::kFlatMax, (isa == qs::SimdIsa::Avx2 ? 64 : 16) * n * n);
}

}  // namespace

TEST_CASE("the key kernels compute the same bits") {
    if (!qs::simd_supported(qs::SimdIsa::Avx2)) return;
    qs::Rng rng(26);
    for (std::size_t n : {1, 3, 7, 8, 12, 13, 20})
        for (std::uint32_t count : {1u, 7u, 8u, 9u, 31u, 32u, 33u, 100u}) {
            const std::uint32_t chunks = (count + qs::nearest_keys::kChunk - 1) / qs::nearest_keys::kChunk;
            std::vector<float> coords(chunks * qs::nearest_keys::kChunk * n), q(n);
            for (float& c : coords) c = static_cast<float>(rng.uniform(-3, 3));
            for (float& c : q) c = static_cast<float>(rng.uniform(-3, 3));
            std::vector<float> a((count + 7) / 8 * 8), b(a.size());
            std::uint32_t arg_a = 0, arg_b = 0;
            const float ma = qs::nearest_keys::keys_sse2(coords.data(), count, n, q.data(), a.data(), &arg_a);
            const float mb = qs::nearest_keys::keys_avx2(coords.data(), count, n, q.data(), b.data(), &arg_b);
            CAPTURE(n);
            CAPTURE(count);
            CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
            CHECK(ma == mb);
            REQUIRE(arg_a < count);
            REQUIRE(arg_b < count);
            CHECK(a[arg_a] == ma);
            CHECK(b[arg_b] == mb);
            for (std::uint32_t i = count; i < a.size(); ++i) CHECK(a[i] == INFINITY);
            for (std::uint32_t i = 0; i < count; ++i) CHECK(a[i] >= ma);
        }
}

TEST_CASE("flat scan and kd-tree on both sides of the flat scan's reach, both key kernels") {
    // Clustered points (a tree near its start) and uniform queries, at the last size the flat
    // scan covers and the first the kd-tree does.
    qs::Rng rng(27);
    for (qs::SimdIsa isa : key_isas())
        for (std::size_t n : {2, 5, 8})
            for (std::size_t count : {flat_max(n, isa), flat_max(n, isa) + 1}) {
                const qs::Metric m = joints(n, -3, 3);
                std::vector<double> pts, queries;
                for (std::size_t i = 0; i < count; ++i)
                    for (std::size_t k = 0; k < n; ++k) pts.push_back(rng.uniform(-0.5, 0.5) + (k == 0 ? -2.0 : 0.0));
                for (int t = 0; t < 40; ++t)
                    for (std::size_t k = 0; k < n; ++k) queries.push_back(rng.uniform(-3, 3));
                CAPTURE(static_cast<int>(isa));
                CAPTURE(n);
                CAPTURE(count);
                CHECK(mismatches(m, pts, queries, isa) == 0);
            }
}

TEST_CASE("near-ties in the flat scan and in the kd-tree's leaves, both key kernels") {
    // As the near-ties case above, at sizes on either side of the flat scan's reach.
    qs::Rng rng(28);
    const std::size_t n = 5;
    for (qs::SimdIsa isa : key_isas())
        for (std::size_t count : {flat_max(n, isa) - 20, flat_max(n, isa) + 200})
            for (double scale : {1.0, 1e6}) {
                const qs::Metric m = joints(n, -3, scale * 4);
                REQUIRE(m.kind[0] == qs::CoordKind::Linear);
                std::vector<double> pts, queries, centre(n);
                for (double& c : centre) c = scale * rng.uniform(-3, 3);
                for (std::size_t i = 0; i < count; ++i)
                    for (std::size_t k = 0; k < n; ++k) {
                        const double eps = std::pow(10.0, -7.0 - static_cast<double>(rng.below(6)));
                        pts.push_back(centre[k] + scale * eps * static_cast<double>(static_cast<int>(rng.below(9)) - 4));
                    }
                for (std::size_t i = 0; i < 30; ++i)  // exact duplicates of earlier ids
                    pts.insert(pts.end(), pts.begin() + static_cast<std::ptrdiff_t>(n * i),
                               pts.begin() + static_cast<std::ptrdiff_t>(n * i + n));
                for (int t = 0; t < 100; ++t)
                    for (std::size_t k = 0; k < n; ++k)
                        queries.push_back(t % 2 == 0 ? pts[n * rng.below(count) + k] + scale * 1e-9 * rng.uniform(-1, 1)
                                                     : centre[k] + scale * rng.uniform(-1, 1));
                CAPTURE(static_cast<int>(isa));
                CAPTURE(count);
                CAPTURE(scale);
                CHECK(mismatches(m, pts, queries, isa) == 0);
            }
}

TEST_CASE("erasures interleaved with inserts, across the flat scan's reach") {
    // The planner's pattern: nodes erased while the tree grows, the nearest one among them, until
    // the tree outgrows the flat copy (which is then freed) and queries go to the kd-tree.
    const std::size_t n = 3;
    for (qs::SimdIsa isa : key_isas()) {
        const qs::Metric m = joints(n, -3, 3);
        qs::Rng rng(29);
        const std::size_t total = flat_max(n, isa) + 300;
        std::vector<double> pts;
        pts.reserve(total * n);
        std::vector<std::uint8_t> erased;
        qs::NearestIndex index(m, &pts);
        REQUIRE(index.set_simd(isa));
        std::size_t bad = 0;
        std::vector<double> q(n);
        for (std::size_t i = 0; i < total; ++i) {
            for (std::size_t k = 0; k < n; ++k) pts.push_back(rng.uniform(-1, 1));
            erased.push_back(0);
            index.insert(static_cast<std::uint32_t>(i));
            for (double& c : q) c = rng.uniform(-3, 3);
            const std::int64_t w = index.nearest(q.data());
            if (w != brute(m, pts, erased, q.data())) ++bad;
            if (w >= 0 && rng.below(3) == 0) {  // erase the winner: the next best must take over
                index.erase(static_cast<std::uint32_t>(w));
                erased[static_cast<std::size_t>(w)] = 1;
                if (index.nearest(q.data()) != brute(m, pts, erased, q.data())) ++bad;
            }
        }
        for (std::size_t i = 0; i + 1 < total; ++i)  // all but the last
            if (!erased[i]) {
                index.erase(static_cast<std::uint32_t>(i));
                erased[i] = 1;
            }
        for (double& c : q) c = rng.uniform(-3, 3);
        CHECK(index.nearest(q.data()) == static_cast<std::int64_t>(total - 1));
        CAPTURE(static_cast<int>(isa));
        CHECK(bad == 0);
    }
}

TEST_CASE("a small tree with its last live node erased, and erased nodes nearest to every query") {
    // In the flat scan an erased node's key is infinite; the live ones must still be found when
    // every node nearer to the query is erased, and none when all are.
    const qs::Metric m = joints(4, -3, 3);
    for (qs::SimdIsa isa : key_isas()) {
        std::vector<double> pts;
        for (int i = 0; i < 40; ++i)
            for (int k = 0; k < 4; ++k) pts.push_back(0.01 * i);  // along the diagonal
        qs::NearestIndex index(m, &pts);
        REQUIRE(index.set_simd(isa));
        for (std::uint32_t i = 0; i < 40; ++i) index.insert(i);
        const double q[4] = {-1, -1, -1, -1};  // nearest to id 0, then 1, ...
        for (std::uint32_t i = 0; i < 40; ++i) {
            CHECK(index.nearest(q) == static_cast<std::int64_t>(i));
            index.erase(i);
        }
        CHECK(index.nearest(q) == -1);
    }
}

TEST_CASE("switching the key kernel of a grown index") {
    // SSE2's flat scan reaches fewer ids than AVX2's: switching to it drops the flat copy, and
    // switching back does not revive the copy, which no longer holds every node.
    if (!qs::simd_supported(qs::SimdIsa::Avx2)) return;
    const std::size_t n = 3, count = flat_max(n, qs::SimdIsa::Sse2) + 50;
    REQUIRE(count <= flat_max(n, qs::SimdIsa::Avx2));
    const qs::Metric m = joints(n, -3, 3);
    qs::Rng rng(30);
    std::vector<double> pts;
    for (std::size_t i = 0; i < count + 100; ++i)
        for (std::size_t k = 0; k < n; ++k) pts.push_back(rng.uniform(-1, 1));
    std::vector<std::uint8_t> erased(count, 0);
    qs::NearestIndex index(m, &pts);
    REQUIRE(index.set_simd(qs::SimdIsa::Avx2));
    std::size_t bad = 0;
    const auto check = [&] {
        for (int t = 0; t < 50; ++t) {
            const double q[3] = {rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3)};
            if (index.nearest(q) != brute(m, pts, erased, q)) ++bad;
        }
    };
    for (std::uint32_t i = 0; i < count; ++i) index.insert(i);
    check();
    REQUIRE(index.set_simd(qs::SimdIsa::Sse2));
    check();
    REQUIRE(index.set_simd(qs::SimdIsa::Avx2));
    for (std::uint32_t i = static_cast<std::uint32_t>(count); i < count + 100; ++i) {
        index.insert(i);
        erased.push_back(0);
    }
    check();
    CHECK(bad == 0);
}

TEST_CASE("near-ties at a distance: nodes on a sphere round the query") {
    // Many nodes at distances from the query equal to within 1e-9 to 1e-6 (relative), where the
    // float keys' own rounding (a relative 4e-7 at stride 5) misorders them: the filter's
    // thresholds must keep every node that may be the nearest, in the flat scan (whose lone-
    // candidate test skips the exact distance) and in the kd-tree's leaves.
    const std::size_t n = 5;
    const qs::Metric m = joints(n, -3, 1000);
    REQUIRE(m.kind[0] == qs::CoordKind::Linear);
    for (qs::SimdIsa isa : key_isas())
        for (std::size_t per : {std::size_t{20}, flat_max(n, isa) / 10 + 30}) {
            qs::Rng rng(31);
            std::vector<double> pts, centres;
            for (int c = 0; c < 12; ++c) {
                std::vector<double> centre(n);
                for (double& x : centre) x = rng.uniform(-3, 3) + 20.0 * c;
                const double r = std::pow(10.0, rng.uniform(-2, 1));
                for (std::size_t i = 0; i < per; ++i) {
                    std::vector<double> v(n);
                    double len = 0;
                    for (double& x : v) {
                        x = rng.uniform(-1, 1);
                        len += x * x;
                    }
                    len = std::sqrt(len);
                    const double deltas[] = {0, 1e-9, -1e-9, 1e-8, -1e-8, 1e-7, -1e-7, 3e-7, -3e-7, 1e-6, -1e-6};
                    const double scale = r * (1 + deltas[rng.below(11)]) / len;
                    for (std::size_t k = 0; k < n; ++k) pts.push_back(centre[k] + scale * v[k]);
                }
                centres.insert(centres.end(), centre.begin(), centre.end());
            }
            CAPTURE(static_cast<int>(isa));
            CAPTURE(per);
            CHECK(mismatches(m, pts, centres, isa) == 0);
        }
}

TEST_CASE("the flat copy is freed once the tree outgrows it") {
    // Beyond both kernels' reach the two indexes hold the same kd-tree and nothing else: the
    // same bytes, whatever each flat copy had grown to before it was dropped.
    if (!qs::simd_supported(qs::SimdIsa::Avx2)) return;
    const std::size_t n = 2, count = flat_max(n, qs::SimdIsa::Avx2) + 10;
    const qs::Metric m = joints(n, -3, 3);
    qs::Rng rng(32);
    std::vector<double> pts;
    for (std::size_t i = 0; i < count * n; ++i) pts.push_back(rng.uniform(-3, 3));
    qs::NearestIndex a(m, &pts), b(m, &pts);
    REQUIRE(a.set_simd(qs::SimdIsa::Avx2));
    REQUIRE(b.set_simd(qs::SimdIsa::Sse2));
    for (std::uint32_t i = 0; i < count; ++i) {
        a.insert(i);
        b.insert(i);
        if (i + 1 == flat_max(n, qs::SimdIsa::Avx2))  // a still scans its flat copy, b no longer
            CHECK(a.memory_bytes() >= b.memory_bytes() + (i + 1) * n * sizeof(float));
    }
    CHECK(a.memory_bytes() == b.memory_bytes());
}
