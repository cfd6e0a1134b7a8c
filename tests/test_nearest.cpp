// The kd-tree index against brute force under every kind of level metric.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "engine/nearest/nearest.hpp"
#include "engine/core/rng.hpp"
#include "engine/core/space.hpp"

namespace {

constexpr double kPi = std::numbers::pi;

qs::Level make_level(qs::BaseMode base, std::vector<double> joint_lo, std::vector<double> joint_hi) {
    qs::Level l;
    l.base = base;
    switch (base) {
        case qs::BaseMode::None: break;
        case qs::BaseMode::R2: l.lower = {-5, -5}; l.upper = {5, 5}; break;
        case qs::BaseMode::R3: l.lower = {-5, -5, -5}; l.upper = {5, 5, 5}; break;
        case qs::BaseMode::SE2: l.lower = {-5, -5, -kPi}; l.upper = {5, 5, kPi}; break;
        case qs::BaseMode::SE3:
            l.lower = {-5, -5, -5, -1, -1, -1, -1};
            l.upper = {5, 5, 5, 1, 1, 1, 1};
            break;
    }
    l.joint_dofs = static_cast<std::uint16_t>(joint_lo.size());
    l.lower.insert(l.lower.end(), joint_lo.begin(), joint_lo.end());
    l.upper.insert(l.upper.end(), joint_hi.begin(), joint_hi.end());
    l.stride = static_cast<std::uint16_t>(l.lower.size());
    l.dimension = static_cast<std::uint16_t>(base == qs::BaseMode::SE3 ? l.stride - 1 : l.stride);
    return l;
}

qs::Metric r8() { return qs::metric_for(make_level(qs::BaseMode::None, std::vector<double>(8, -3), std::vector<double>(8, 3))); }
qs::Metric wrapped_joints() {
    // Two continuous joints (wrapped) between two revolute ones.
    qs::Level l = make_level(qs::BaseMode::None, {-2, -kPi, -kPi, -1}, {2, kPi, kPi, 1});
    l.continuous = {0, 1, 1, 0};
    return qs::metric_for(l);
}
qs::Metric se2_r4() { return qs::metric_for(make_level(qs::BaseMode::SE2, std::vector<double>(4, -2), std::vector<double>(4, 2))); }
qs::Metric se3_r4() { return qs::metric_for(make_level(qs::BaseMode::SE3, std::vector<double>(4, -2), std::vector<double>(4, 2))); }
qs::Metric se3_only() { return qs::metric_for(make_level(qs::BaseMode::SE3, {}, {})); }

// A uniform sample; `angle_span` scales wrapped coordinates to test values outside [-pi, pi).
void sample(const qs::Metric& m, qs::Rng& rng, double* out, double angle_span = 1) {
    for (std::size_t k = 0; k < m.stride();) {
        switch (m.kind[k]) {
            case qs::CoordKind::Linear: out[k] = rng.uniform(m.lower[k], m.upper[k]); ++k; break;
            case qs::CoordKind::Wrapped: out[k] = angle_span * rng.uniform(-kPi, kPi); ++k; break;
            case qs::CoordKind::Quat: {
                const qs::Quat q = rng.quaternion();
                out[k] = q.x; out[k + 1] = q.y; out[k + 2] = q.z; out[k + 3] = q.w;
                k += 4;
                break;
            }
        }
    }
}

// Brute force over the live ids (ties: the lowest id).
std::int64_t brute_live(const qs::Metric& m, const std::vector<double>& pts, std::size_t count,
                        const std::vector<std::uint8_t>& erased, const double* q) {
    std::int64_t best_id = -1;
    double best = INFINITY;
    for (std::size_t i = 0; i < count; ++i) {
        if (erased[i]) continue;
        const double d = qs::distance(m, q, pts.data() + i * m.stride());
        if (d < best) {
            best = d;
            best_id = static_cast<std::int64_t>(i);
        }
    }
    return best_id;
}

// Inserts `count` random points one by one, checking random queries against brute force at
// several sizes (queries are uniform, or a small perturbation of a stored point).
void check_random(const qs::Metric& m, std::uint64_t seed, std::size_t count, double angle_span = 1) {
    qs::Rng rng(seed);
    const std::size_t n = m.stride();
    std::vector<double> pts;
    qs::NearestIndex index(m, &pts);
    std::vector<std::uint8_t> erased(count, 0);
    std::vector<double> q(n);
    std::size_t mismatches = 0, checked = 0;
    for (std::size_t i = 0; i < count; ++i) {
        pts.resize(pts.size() + n);  // grows and reallocates under the index
        sample(m, rng, pts.data() + i * n, angle_span);
        index.insert(static_cast<std::uint32_t>(i));
        if ((i & (i + 1)) == 0 || i + 1 == count || i % 97 == 0) {
            for (int t = 0; t < 20; ++t) {
                sample(m, rng, q.data(), angle_span);
                if (t % 2 == 1) {
                    const std::size_t j = rng.below(i + 1);
                    const double eps = t % 4 == 1 ? 1e-3 : 1e-9;
                    for (std::size_t k = 0; k < n; ++k) q[k] = pts[j * n + k] + eps * rng.uniform(-1, 1);
                }
                ++checked;
                if (index.nearest(q.data()) != brute_live(m, pts, i + 1, erased, q.data())) ++mismatches;
            }
        }
    }
    CHECK(checked > 0);
    CHECK(mismatches == 0);
    CHECK(index.size() == count);
    CHECK(nearest_brute_force(m, pts, count, q.data()) == brute_live(m, pts, count, erased, q.data()));

    // Lazily erase a third of the nodes, then check again.
    for (std::size_t i = 0; i < count; ++i)
        if (rng.below(3) == 0) {
            erased[i] = 1;
            index.erase(static_cast<std::uint32_t>(i));
        }
    std::size_t live = 0;
    for (auto e : erased) live += e ? 0 : 1;
    CHECK(index.size() == live);
    mismatches = 0;
    for (int t = 0; t < 300; ++t) {
        sample(m, rng, q.data(), angle_span);
        if (index.nearest(q.data()) != brute_live(m, pts, count, erased, q.data())) ++mismatches;
    }
    CHECK(mismatches == 0);
}

}  // namespace

TEST_CASE("empty index and a single point") {
    const qs::Metric m = se2_r4();
    std::vector<double> pts;
    qs::NearestIndex index(m, &pts);
    const std::vector<double> q = {0, 0, 0, 0, 0, 0, 0};
    CHECK(index.nearest(q.data()) == -1);
    CHECK(index.size() == 0);
    pts = {1, 2, 3, 0.1, 0.2, 0.3, 0.4};
    index.insert(0);
    CHECK(index.size() == 1);
    CHECK(index.nearest(q.data()) == 0);
    CHECK(index.nearest(pts.data()) == 0);
    index.erase(0);
    index.erase(0);  // twice is harmless
    CHECK(index.size() == 0);
    CHECK(index.nearest(q.data()) == -1);
    index.clear();
    CHECK(index.nearest(q.data()) == -1);
    index.insert(0);  // ids restart at 0 after clear
    CHECK(index.nearest(q.data()) == 0);
}

TEST_CASE("R^8 matches brute force") { check_random(r8(), 1, 3000); }
TEST_CASE("wrapped joints match brute force") { check_random(wrapped_joints(), 2, 3000); }
TEST_CASE("wrapped coordinates stored outside [-pi, pi)") { check_random(wrapped_joints(), 3, 1500, 3.0); }
TEST_CASE("SE(2) x R^4 matches brute force") { check_random(se2_r4(), 4, 3000); }
TEST_CASE("SE(3) x R^4 matches brute force") { check_random(se3_r4(), 5, 3000); }
TEST_CASE("SE(3) alone matches brute force") { check_random(se3_only(), 6, 3000); }

TEST_CASE("angles across the seam are near") {
    // SE(2): a node just below +pi is nearer to a query just above -pi than a node at 0 is.
    const qs::Metric m = se2_r4();
    std::vector<double> pts = {0, 0, 0, 0, 0, 0, 0, 0, 0, 3.1, 0, 0, 0, 0};
    for (int i = 0; i < 40; ++i)  // enough filler to split buckets
        for (double v : {4.0, 4.0, 0.0, 1.0, 1.0, 1.0, 1.0}) pts.push_back(v + 0.01 * i);
    qs::NearestIndex index(m, &pts);
    for (std::uint32_t i = 0; i < pts.size() / 7; ++i) index.insert(i);
    const std::vector<double> q = {0, 0, -3.1, 0, 0, 0, 0};
    CHECK(index.nearest(q.data()) == 1);
    CHECK(nearest_brute_force(m, pts, pts.size() / 7, q.data()) == 1);
}

TEST_CASE("rotations alone match brute force") {
    // All positions equal, so only the quaternion bound prunes.
    const qs::Metric m = se3_only();
    qs::Rng rng(10);
    const std::size_t count = 5000;
    std::vector<double> pts;
    for (std::size_t i = 0; i < count; ++i) {
        const qs::Quat r = rng.quaternion();
        for (double v : {1.0, 1.0, 1.0, r.x, r.y, r.z, r.w}) pts.push_back(v);
    }
    qs::NearestIndex index(m, &pts);
    for (std::uint32_t i = 0; i < count; ++i) index.insert(i);
    std::vector<std::uint8_t> erased(count, 0);
    std::size_t mismatches = 0;
    for (int t = 0; t < 2000; ++t) {
        const qs::Quat r = rng.quaternion();
        const double q[7] = {1, 1, 1, r.x, r.y, r.z, r.w};
        if (index.nearest(q) != brute_live(m, pts, count, erased, q)) ++mismatches;
    }
    CHECK(mismatches == 0);
}

TEST_CASE("quaternion sign does not matter") {
    const qs::Metric m = se3_only();
    qs::Rng rng(7);
    std::vector<double> pts;
    for (int i = 0; i < 200; ++i) {
        const qs::Quat r = rng.quaternion();
        for (double v : {1.0, 1.0, 1.0, r.x, r.y, r.z, r.w}) pts.push_back(v);
    }
    qs::NearestIndex index(m, &pts);
    for (std::uint32_t i = 0; i < 200; ++i) index.insert(i);
    for (std::size_t i = 0; i < 200; ++i) {
        std::vector<double> q(pts.begin() + static_cast<std::ptrdiff_t>(i * 7), pts.begin() + static_cast<std::ptrdiff_t>(i * 7 + 7));
        for (int k = 3; k < 7; ++k) q[k] = -q[k];  // the same rotation
        CHECK(index.nearest(q.data()) == static_cast<std::int64_t>(i));
    }
}

TEST_CASE("ties go to the lowest id") {
    // Points on a small integer grid with duplicates: many exact ties.
    const qs::Metric m = qs::metric_for(make_level(qs::BaseMode::None, {-3, -3, -3}, {3, 3, 3}));
    qs::Rng rng(8);
    std::vector<double> pts;
    const std::size_t count = 2000;
    for (std::size_t i = 0; i < count * 3; ++i) pts.push_back(static_cast<double>(rng.below(5)) - 2);
    qs::NearestIndex index(m, &pts);
    for (std::uint32_t i = 0; i < count; ++i) index.insert(i);
    std::vector<std::uint8_t> erased(count, 0);
    std::size_t mismatches = 0;
    for (int t = 0; t < 500; ++t) {
        double q[3];
        for (double& v : q) v = static_cast<double>(rng.below(9)) * 0.5 - 2;  // grid points and midpoints
        if (index.nearest(q) != brute_live(m, pts, count, erased, q)) ++mismatches;
        if (t % 5 == 0) {  // erase the current winner: the next duplicate must take over
            const std::int64_t w = index.nearest(q);
            index.erase(static_cast<std::uint32_t>(w));
            erased[static_cast<std::size_t>(w)] = 1;
            if (index.nearest(q) != brute_live(m, pts, count, erased, q)) ++mismatches;
        }
    }
    CHECK(mismatches == 0);
}

TEST_CASE("all points identical") {
    const qs::Metric m = r8();
    std::vector<double> pts;
    for (int i = 0; i < 500; ++i)
        for (int k = 0; k < 8; ++k) pts.push_back(0.5);
    qs::NearestIndex index(m, &pts);
    for (std::uint32_t i = 0; i < 500; ++i) index.insert(i);
    CHECK(index.depth() < 20);
    const std::vector<double> q(8, 0.0);
    CHECK(index.nearest(q.data()) == 0);
    for (std::uint32_t i = 0; i < 300; ++i) index.erase(i);
    CHECK(index.nearest(q.data()) == 300);
}

TEST_CASE("sorted insertion stays balanced") {
    // A tree advancing along a corridor inserts in sorted order; rebuilds keep the depth
    // logarithmic (a plain incremental kd-tree would reach about count / 8 here).
    const qs::Metric m = se2_r4();
    qs::Rng rng(9);
    const std::size_t count = 20000;
    std::vector<double> pts;
    qs::NearestIndex index(m, &pts);
    std::vector<std::uint8_t> erased(count, 0);
    for (std::size_t i = 0; i < count; ++i) {
        // Lateral spread so small that every bucket splits along the corridor.
        pts.push_back(-5 + 10.0 * static_cast<double>(i) / count);
        for (int k = 0; k < 6; ++k) pts.push_back(rng.uniform(-1e-3, 1e-3));
        index.insert(static_cast<std::uint32_t>(i));
    }
    CHECK(index.depth() <= 40);
    std::size_t mismatches = 0;
    std::vector<double> q(7);
    for (int t = 0; t < 300; ++t) {
        sample(m, rng, q.data());
        for (std::size_t k = 1; k < 7; ++k) q[k] *= 1e-3;
        if (index.nearest(q.data()) != brute_live(m, pts, count, erased, q.data())) ++mismatches;
    }
    CHECK(mismatches == 0);
    CHECK(index.memory_bytes() > 0);
    // Without degenerate splits: under 64 bytes a node for the kd nodes, boxes and ids, plus the
    // leaves' float copy (4 x stride bytes a slot, buckets at least half full).
    CHECK(index.memory_bytes() < count * (64 + 2 * 4 * m.stride()));
}

namespace {

qs::Metric se2_r1() { return qs::metric_for(make_level(qs::BaseMode::SE2, {-3}, {3})); }

// Queries uniform over the whole space against brute force (and the same after erasing a third).
std::size_t far_mismatches(const qs::Metric& m, const std::vector<double>& pts, qs::NearestIndex& index,
                           qs::Rng& rng, int queries) {
    const std::size_t n = m.stride(), count = pts.size() / n;
    std::vector<std::uint8_t> erased(count, 0);
    std::vector<double> q(n);
    std::size_t mismatches = 0;
    for (int t = 0; t < queries; ++t) {
        sample(m, rng, q.data());
        if (index.nearest(q.data()) != brute_live(m, pts, count, erased, q.data())) ++mismatches;
    }
    for (std::size_t i = 0; i < count; i += 3) {
        erased[i] = 1;
        index.erase(static_cast<std::uint32_t>(i));
    }
    for (int t = 0; t < queries; ++t) {
        sample(m, rng, q.data());
        if (index.nearest(q.data()) != brute_live(m, pts, count, erased, q.data())) ++mismatches;
    }
    return mismatches;
}

// Grows an RRT in the half of the space with a negative first coordinate (samples there, the
// nearest node stepped towards them), using the index under test to find the nearest.
std::vector<double> grow_rrt(const qs::Metric& m, qs::Rng& rng, qs::NearestIndex& index, std::vector<double>& pts,
                             std::size_t count, std::size_t& step_mismatches) {
    const std::size_t n = m.stride();
    std::vector<double> x(n), y(n);
    std::vector<std::uint8_t> erased(count, 0);
    pts.resize(n);
    sample(m, rng, pts.data());
    pts[0] = -4;
    index.insert(0);
    while (index.size() < count) {
        sample(m, rng, x.data());
        x[0] = -std::fabs(x[0]);
        const std::int64_t near = index.nearest(x.data());
        if (near != brute_live(m, pts, index.size(), erased, x.data())) ++step_mismatches;
        const double* qn = pts.data() + static_cast<std::size_t>(near) * n;
        const double d = qs::distance(m, qn, x.data());
        if (!(d > 0)) continue;
        qs::interpolate(m, qn, x.data(), std::min(1.0, 0.05 * m.extent / d), y.data());
        pts.insert(pts.end(), y.begin(), y.end());
        index.insert(static_cast<std::uint32_t>(index.size()));
    }
    return pts;
}

}  // namespace

TEST_CASE("far queries against a small cluster") {
    // Every query is far from the points, so the search lives on box bounds.
    for (const qs::Metric& m : {r8(), wrapped_joints(), se2_r4(), se3_r4(), se3_only(), se2_r1()}) {
        qs::Rng rng(11);
        const std::size_t n = m.stride(), count = 3000;
        std::vector<double> pts(count * n);
        for (std::size_t i = 0; i < count; ++i) {
            sample(m, rng, pts.data() + i * n);
            pts[i * n] = m.lower[0] + 0.05 * (pts[i * n] - m.lower[0]);  // the first coordinate in its lowest 5%
        }
        qs::NearestIndex index(m, &pts);
        for (std::uint32_t i = 0; i < count; ++i) index.insert(i);
        CHECK(far_mismatches(m, pts, index, rng, 300) == 0);
    }
}

TEST_CASE("RRT-like growth in half the space, queried everywhere") {
    for (const qs::Metric& m : {r8(), wrapped_joints(), se2_r4(), se3_r4(), se2_r1()}) {
        qs::Rng rng(12);
        std::vector<double> pts;
        qs::NearestIndex index(m, &pts);
        std::size_t step_mismatches = 0;
        grow_rrt(m, rng, index, pts, 2500, step_mismatches);
        CHECK(step_mismatches == 0);
        CHECK(index.size() == 2500);
        CHECK(far_mismatches(m, pts, index, rng, 300) == 0);
    }
}

TEST_CASE("boxes spanning the angle seam") {
    // Angles only within 0.3 of +-pi, so boxes whose points straddle the seam are short arcs
    // across it (an interval box would cover almost the whole circle). Inserted one by one, so
    // arcs grow at insertion as well as being rebuilt.
    for (const qs::Metric& m : {se2_r1(), wrapped_joints()}) {
        qs::Rng rng(13);
        const std::size_t n = m.stride(), count = 4000;
        std::vector<double> pts;
        qs::NearestIndex index(m, &pts);
        for (std::size_t i = 0; i < count; ++i) {
            pts.resize(pts.size() + n);
            double* p = pts.data() + i * n;
            sample(m, rng, p);
            for (std::size_t k = 0; k < n; ++k)
                if (m.kind[k] == qs::CoordKind::Wrapped) {
                    const double a = kPi - 0.3 * rng.uniform01();
                    p[k] = rng.below(2) ? a : -a;
                    if (i % 7 == 0) p[k] += 2 * kPi * (rng.below(2) ? 1 : -1);  // stored outside [-pi, pi)
                }
            index.insert(static_cast<std::uint32_t>(i));
        }
        std::vector<std::uint8_t> erased(count, 0);
        std::size_t mismatches = 0;
        std::vector<double> q(n);
        for (int t = 0; t < 600; ++t) {
            sample(m, rng, q.data());
            if (t % 2 == 0)  // half the queries near the seam, on either side
                for (std::size_t k = 0; k < n; ++k)
                    if (m.kind[k] == qs::CoordKind::Wrapped) q[k] = (t % 4 == 0 ? 1 : -1) * (kPi - 0.4 * rng.uniform01());
            if (index.nearest(q.data()) != brute_live(m, pts, count, erased, q.data())) ++mismatches;
        }
        CHECK(mismatches == 0);
        CHECK(far_mismatches(m, pts, index, rng, 200) == 0);
    }
}

TEST_CASE("a metric of no standard layout uses the generic bounds") {
    // A quaternion block before a position block and a wrapped joint, as metric_for never builds.
    qs::Metric m;
    m.kind = {qs::CoordKind::Quat, qs::CoordKind::Quat, qs::CoordKind::Quat, qs::CoordKind::Quat,
              qs::CoordKind::Linear, qs::CoordKind::Linear, qs::CoordKind::Wrapped};
    m.block = {0, 0, 0, 0, 1, 1, 2};
    m.block_weight = {0.7, 1, 0.5};
    m.block_is_quat = {1, 0, 0};
    m.lower = {-1, -1, -1, -1, -5, -5, -kPi};
    m.upper = {1, 1, 1, 1, 5, 5, kPi};
    m.extent = 0.7 * kPi / 2 + std::sqrt(200.0) + 0.5 * kPi;
    check_random(m, 14, 2000);
    qs::Rng rng(15);
    std::vector<double> pts(2000 * 7);
    for (std::size_t i = 0; i < 2000; ++i) {
        sample(m, rng, pts.data() + i * 7);
        pts[i * 7 + 4] = -5 + 0.05 * (pts[i * 7 + 4] + 5);
    }
    qs::NearestIndex index(m, &pts);
    for (std::uint32_t i = 0; i < 2000; ++i) index.insert(i);
    CHECK(far_mismatches(m, pts, index, rng, 300) == 0);

    // Rotations alone, so that only the sign-aware quaternion bound prunes.
    std::vector<double> rot;
    for (int i = 0; i < 3000; ++i) {
        const qs::Quat r = rng.quaternion();
        for (double v : {r.x, r.y, r.z, r.w, 1.0, 1.0, 0.5}) rot.push_back(v);
    }
    qs::NearestIndex rot_index(m, &rot);
    for (std::uint32_t i = 0; i < 3000; ++i) rot_index.insert(i);
    std::vector<std::uint8_t> erased(3000, 0);
    std::size_t mismatches = 0;
    for (int t = 0; t < 1000; ++t) {
        const qs::Quat r = rng.quaternion();
        const double q[7] = {r.x, r.y, r.z, r.w, 1, 1, 0.5};
        if (rot_index.nearest(q) != brute_live(m, rot, 3000, erased, q)) ++mismatches;
    }
    CHECK(mismatches == 0);
}
