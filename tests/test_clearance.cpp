// The native distance bounds (engine/collision/shape_distance.hpp, clearance.hpp) against FCL's
// distance queries and against an independent upper bound, on random placements of every pair
// of shape kinds, and the clearance query against a brute-force minimum on every bundled robot.
//
// Stated allowance: FCL's distance (GST_LIBCCD with a tolerance of 1e-9, as engine/collision/
// fcl_checker.cpp uses it; FCL's own GST_INDEP solver stops up to 1e-3 above the distance of
// some box pairs, where libccd and ours agree to 1e-15) and ours may differ by at most 1e-6 (1 + d): ours is never
// above FCL's by more than that (the lower-bound direction), and never below it by more than
// that either (so the bound is within a factor 1 + 2e-6 of the distance where d >= 1e-3 m, and not
// trivially conservative). The independent bound: the smallest distance between points sampled
// on the two shapes is at least the true distance, so ours may never exceed it (beyond 1e-12).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "dsl/frontend.hpp"
#include "engine/collision/clearance.hpp"
#include "engine/collision/fcl_checker.hpp"
#include "engine/collision/shape_distance.hpp"
#include "engine/core/kinematics.hpp"
#include "engine/core/space.hpp"
#include "engine/core/rng.hpp"
#include "engine/planner/fiber.hpp"

using namespace qs;

namespace {

Mat3 random_rotation(std::mt19937_64& g) {
    std::normal_distribution<double> n;
    double q[4] = {n(g), n(g), n(g), n(g)};
    const double s = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (double& v : q) v /= s;
    const double x = q[0], y = q[1], z = q[2], w = q[3];
    Mat3 r;
    const double m[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - z * w),     2 * (x * z + y * w),
                         2 * (x * y + z * w),     1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
                         2 * (x * z - y * w),     2 * (y * z + x * w),     1 - 2 * (x * x + y * y)};
    std::copy(m, m + 9, r.m);
    return r;
}

np::Shape random_shape(std::mt19937_64& g, ShapeKind kind) {
    std::uniform_real_distribution<double> pos(-1.0, 1.0), size(0.02, 0.6);
    const Pose p{random_rotation(g), {pos(g), pos(g), pos(g)}};
    switch (kind) {
        case ShapeKind::Box: return np::make_shape(kind, p, {size(g), size(g), size(g)}, 0);
        case ShapeKind::Sphere: return np::make_shape(kind, p, {}, size(g));
        case ShapeKind::Capsule: return np::make_shape(kind, p, {size(g), 0, 0}, size(g) / 2);
    }
    return {};
}

std::shared_ptr<fcl::CollisionGeometryd> fcl_geometry(const np::Shape& s) {
    switch (s.kind) {
        case ShapeKind::Box: return std::make_shared<fcl::Boxd>(2 * s.half.x, 2 * s.half.y, 2 * s.half.z);
        case ShapeKind::Sphere: return std::make_shared<fcl::Sphered>(s.radius);
        case ShapeKind::Capsule: return std::make_shared<fcl::Capsuled>(s.radius, 2 * s.half.x);
    }
    return nullptr;
}

// FCL's capsules run along local z, ours along local x: turn z onto x.
fcl::Transform3d fcl_pose(const np::Shape& s) {
    fcl::Matrix3d r;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) r(i, j) = s.pose.rot.m[3 * i + j];
    if (s.kind == ShapeKind::Capsule) {
        fcl::Matrix3d z_to_x;
        z_to_x << 0, 0, 1, 0, 1, 0, -1, 0, 0;
        r = r * z_to_x;
    }
    fcl::Transform3d t = fcl::Transform3d::Identity();
    t.linear() = r;
    t.translation() = fcl::Vector3d(s.pose.pos.x, s.pose.pos.y, s.pose.pos.z);
    return t;
}

double fcl_distance(const np::Shape& a, const np::Shape& b, fcl::GJKSolverType solver = fcl::GST_LIBCCD) {
    fcl::DistanceRequestd req;
    req.gjk_solver_type = solver;
    req.distance_tolerance = 1e-9;
    fcl::DistanceResultd res;
    fcl::distance(fcl_geometry(a).get(), fcl_pose(a), fcl_geometry(b).get(), fcl_pose(b), req, res);
    return std::max(0.0, res.min_distance);
}

// A point of the shape: uniform in its parameters (surface of the core grown by the radius).
Vec3 sample_point(std::mt19937_64& g, const np::Shape& s) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::normal_distribution<double> n;
    if (s.kind == ShapeKind::Box) {
        Vec3 l{u(g) * s.half.x, u(g) * s.half.y, u(g) * s.half.z};
        const int face = static_cast<int>(g() % 6);  // push onto a face: the surface holds the nearest points
        const double sign = face % 2 ? 1.0 : -1.0;
        if (face / 2 == 0) l.x = sign * s.half.x;
        if (face / 2 == 1) l.y = sign * s.half.y;
        if (face / 2 == 2) l.z = sign * s.half.z;
        return s.pose * l;
    }
    Vec3 d{n(g), n(g), n(g)};
    d = (s.radius / norm(d)) * d;
    const double t = (u(g) + 1) / 2;
    return s.a + t * (s.b - s.a) + d;
}

// Every bundled robot, compiled, with its file name.
std::vector<std::pair<std::string, Model>> bundled_robots() {
    std::vector<std::pair<std::string, Model>> out;
    for (const auto& e : std::filesystem::directory_iterator(std::string(QS_SOURCE_DIR) + "/robots")) {
        if (e.path().extension() != ".qs") continue;
        auto compiled = compile_file(e.path().string());
        REQUIRE(compiled.has_value());
        out.emplace_back(e.path().filename().string(), std::move(*compiled));
    }
    return out;
}

}  // namespace

TEST_CASE("shape distances: never above FCL's, nor below it, nor above sampled point pairs") {
    std::mt19937_64 g(17);
    const ShapeKind kinds[] = {ShapeKind::Box, ShapeKind::Sphere, ShapeKind::Capsule};
    for (const ShapeKind ka : kinds)
        for (const ShapeKind kb : kinds) {
            if (kb < ka) continue;
            std::size_t apart = 0, overlapping = 0;
            double worst_above = 0, worst_below = 0;
            for (int trial = 0; trial < 600; ++trial) {
                const np::Shape a = random_shape(g, ka), b = random_shape(g, kb);
                const double ours = np::shape_distance(a, b);
                const double ref = fcl_distance(a, b);
                const bool touch = np::overlap(a, b);
                CHECK((ours == 0) == touch);  // zero exactly where the boolean test says contact
                if (touch) {
                    ++overlapping;
                    continue;
                }
                ++apart;
                worst_above = std::max(worst_above, ours - ref);
                worst_below = std::max(worst_below, ref - ours);
                CHECK(ours <= ref + 1e-6 * (1 + ref));
                CHECK(ours >= ref - 1e-6 * (1 + ref));
                double sampled = INFINITY;
                for (int k = 0; k < 300; ++k) sampled = std::min(sampled, norm(sample_point(g, a) - sample_point(g, b)));
                CHECK(ours <= sampled + 1e-12);
            }
            MESSAGE("kinds " << int(ka) << "-" << int(kb) << ": " << apart << " apart, " << overlapping
                             << " overlapping; worst above FCL " << worst_above << ", below " << worst_below);
            CHECK(apart > 100);       // both verdicts well represented
            CHECK(overlapping > 30);
        }
}

TEST_CASE("box-box distance is exact where the nearest points are two edges' interiors") {
    // Two unit cubes, the second turned 45 degrees about x and z and lifted so that an edge of it
    // crosses above an edge of the first: the nearest points lie inside both edges.
    const np::Shape a = np::make_shape(ShapeKind::Box, Pose{Mat3{}, {0, 0, 0}}, {0.5, 0.5, 0.5}, 0);
    const double c = std::sqrt(0.5);
    Mat3 r;  // rotation by 45 degrees about y: an edge of b along y, pointing down at a's top face diagonal
    const double m[9] = {c, 0, c, 0, 1, 0, -c, 0, c};
    std::copy(m, m + 9, r.m);
    const np::Shape b = np::make_shape(ShapeKind::Box, Pose{r, {0, 0, 0.5 + c + 0.25}}, {0.5, 0.5, 0.5}, 0);
    CHECK(np::shape_distance(a, b) == doctest::Approx(0.25).epsilon(1e-12));
    CHECK(fcl_distance(a, b) == doctest::Approx(0.25).epsilon(1e-6));
}

TEST_CASE("the clearance query equals the brute-force minimum on every bundled robot") {
    for (const auto& [name, m] : bundled_robots()) {
        INFO(name);
        NativeClearance query(m);
        Rng rng(5);
        for (std::size_t level = 0; level < m.levels.size(); ++level) {
            const Level& l = m.levels[level];
            const Metric metric = metric_for(l);
            const std::size_t n = l.body_end - l.body_begin, pairs = l.pair_end - l.pair_begin;
            std::vector<double> q(l.stride), inf_body(n, INFINITY), inf_pair(pairs, INFINITY), out(n), pout(pairs);
            std::vector<double> cap(n), pcap(pairs), cout_(n), cpout(pairs);
            std::vector<Pose> frames(l.links + 1), poses(n);
            for (int trial = 0; trial < 40; ++trial) {
                sample_uniform(metric, rng, q.data());
                query.bound(level, q.data(), inf_body, out, inf_pair, pout);
                body_poses(m, l, q.data(), frames.data(), poses.data());
                std::vector<np::Shape> bodies;
                for (std::uint32_t i = l.body_begin; i < l.body_end; ++i)
                    bodies.push_back(np::make_shape(m.bodies.kind[i], poses[i - l.body_begin], m.bodies.half[i], m.bodies.radius[i]));
                for (std::size_t k = 0; k < n; ++k) {
                    double best = INFINITY;
                    const Obstacles& o = m.obstacles;
                    for (std::size_t b = 0; b < o.box_pose.size(); ++b)
                        best = std::min(best, np::shape_distance(bodies[k], np::make_shape(ShapeKind::Box, o.box_pose[b], o.box_half[b], 0)));
                    for (std::size_t b = 0; b < o.sphere_center.size(); ++b)
                        best = std::min(best, np::shape_distance(bodies[k], np::make_shape(ShapeKind::Sphere, Pose{Mat3{}, o.sphere_center[b]}, {}, o.sphere_radius[b])));
                    for (std::size_t b = 0; b < o.capsule_pose.size(); ++b)
                        best = std::min(best, np::shape_distance(bodies[k], np::make_shape(ShapeKind::Capsule, o.capsule_pose[b], {o.capsule_half_length[b], 0, 0}, o.capsule_radius[b])));
                    CHECK(out[k] <= best);
                    CHECK(out[k] >= best - 1e-6 - 1e-6 * best);
                    cap[k] = best * 0.5 + 0.01;  // caps: the answer is min(cap, distance)
                }
                for (std::size_t p = 0; p < pairs; ++p) {
                    const double d = np::shape_distance(bodies[m.self_pairs.a[l.pair_begin + p] - l.body_begin],
                                                        bodies[m.self_pairs.b[l.pair_begin + p] - l.body_begin]);
                    CHECK(pout[p] <= d);
                    CHECK(pout[p] >= d - 1e-6 - 1e-6 * d);
                    pcap[p] = d * 0.5 + 0.01;
                }
                query.bound(level, q.data(), cap, cout_, pcap, cpout);
                for (std::size_t k = 0; k < n; ++k) {
                    CHECK(cout_[k] <= std::min(cap[k], out[k] + 1e-12));
                    CHECK(cout_[k] >= std::min(cap[k], out[k]) - 1e-9);
                }
                for (std::size_t p = 0; p < pairs; ++p) CHECK(cpout[p] == doctest::Approx(std::min(pcap[p], pout[p])).epsilon(1e-9));
            }
        }
    }
}

TEST_CASE("the nearest pair's distance matches FCL's distance query on every bundled robot") {
    for (const auto& [name, m] : bundled_robots()) {
        NativeClearance query(m);
        FclChecker fcl(m);
        Rng rng(9);
        const std::size_t level = m.levels.size() - 1;
        const Metric metric = metric_for(m.full_level());
        std::vector<double> q(metric.stride()), x(metric.stride());
        std::size_t apart = 0;
        for (int trial = 0; trial < 200; ++trial) {
            // Half uniform, half near the start (free: random states of the folded arms never are).
            sample_uniform(metric, rng, x.data());
            if (trial % 2) interpolate(metric, m.problem.start.data(), x.data(), 0.1 * rng.uniform01(), q.data());
            else q = x;
            const double ours = query.nearest(level, q.data()).distance;
            const double ref = fcl.distance(level, q.data());
            INFO(name << " trial " << trial);
            if (ref <= 0) {  // contact: the native bound is 0 too (distances are never negative)
                CHECK(ours <= 1e-9);
                continue;
            }
            ++apart;
            CHECK(ours <= ref + 1e-6 * (1 + ref));
            CHECK(ours >= ref - 1e-6 * (1 + ref));
        }
        MESSAGE(name << ": " << apart << " of 200 random states apart");
        CHECK(apart >= 40);  // enough states apart to compare distances (seeded: the count is fixed)
    }
}
