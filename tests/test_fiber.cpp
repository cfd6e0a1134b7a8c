// Projections between levels, uniform and fiber sampling, and the random generator.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "engine/fiber.hpp"
#include "engine/kinematics.hpp"
#include "engine/rng.hpp"
#include "engine/space.hpp"
#include "tests/support/toy_models.hpp"

namespace {

constexpr double kPi = std::numbers::pi;

bool within_bounds(const qs::Metric& m, const double* q) {
    for (std::size_t i = 0; i < m.stride(); ++i) {
        if (m.kind[i] == qs::CoordKind::Wrapped) {
            if (!(q[i] >= -kPi && q[i] < kPi)) return false;
        } else if (!(q[i] >= m.lower[i] && q[i] <= m.upper[i])) {
            return false;
        }
    }
    return true;
}

double quat_norm(const double* q) { return std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]); }

// Composing a vertex of `small` with a fiber sample and projecting back gives the vertex, and
// the fiber coordinates cover their whole range.
void check_roundtrip(const qs::Model& m, std::size_t small_i, std::size_t large_i) {
    const qs::Level& small = m.levels[small_i];
    const qs::Level& large = m.levels[large_i];
    REQUIRE(qs::is_quotient(small, large));
    const qs::Metric ms = qs::metric_for(small), ml = qs::metric_for(large);
    qs::Rng rng(7);
    std::vector<double> base(small.stride), x(large.stride), back(small.stride);
    std::vector<double> lo(large.stride, 1e9), hi(large.stride, -1e9);
    for (int n = 0; n < 2000; ++n) {
        qs::sample_uniform(ms, rng, base.data());
        qs::sample_fiber(small, large, ml, base.data(), rng, x.data());
        CHECK(within_bounds(ml, x.data()));
        qs::project(large, small, x.data(), back.data());
        CHECK(back == base);
        for (std::size_t i = 0; i < large.stride; ++i) {
            lo[i] = std::min(lo[i], x[i]);
            hi[i] = std::max(hi[i], x[i]);
        }
        if (large.base == qs::BaseMode::SE3) CHECK(quat_norm(x.data() + 3) == doctest::Approx(1).epsilon(1e-12));
    }
    // Every fiber coordinate spreads over at least 90% of its range.
    const std::size_t bs = qs::joint_offset(small.base), bl = qs::joint_offset(large.base);
    for (std::size_t i = bl + small.joint_dofs; i < large.stride; ++i)
        CHECK(hi[i] - lo[i] > 0.9 * (ml.upper[i] - ml.lower[i]));
    if (bs < bl && large.base == qs::BaseMode::SE2) CHECK(hi[2] - lo[2] > 0.9 * 2 * kPi);
}

}  // namespace

TEST_CASE("rng: same seed same stream, ranges respected") {
    qs::Rng a(42), b(42), c(43);
    bool differs = false;
    for (int i = 0; i < 1000; ++i) {
        const auto x = a.next();
        CHECK(x == b.next());
        differs |= x != c.next();
    }
    CHECK(differs);
    qs::Rng r(1);
    std::vector<int> hist(7, 0);
    for (int i = 0; i < 70000; ++i) {
        const double u = r.uniform01();
        CHECK((u >= 0 && u < 1));
        const auto k = r.below(7);
        REQUIRE(k < 7);
        ++hist[k];
    }
    for (int h : hist) CHECK(std::abs(h - 10000) < 500);
}

TEST_CASE("rng: quaternions are unit and uniform (each component's mean square is 1/4)") {
    qs::Rng r(3);
    double sq[4] = {0, 0, 0, 0};
    const int n = 40000;
    for (int i = 0; i < n; ++i) {
        const qs::Quat q = r.quaternion();
        const double c[4] = {q.x, q.y, q.z, q.w};
        CHECK(quat_norm(c) == doctest::Approx(1).epsilon(1e-12));
        for (int k = 0; k < 4; ++k) sq[k] += c[k] * c[k];
    }
    for (double s : sq) CHECK(s / n == doctest::Approx(0.25).epsilon(0.04));
}

TEST_CASE("project keeps a prefix of the joints and drops the base rotation") {
    qs::Model snake = qs::toy::planar_snake(4, 0.3, {1, 2});  // levels R2, SE2, SE2R1, SE2R2, full
    REQUIRE(snake.levels.size() == 5);
    const qs::Level& full = snake.full_level();
    const std::vector<double> q = {1.5, -2, 0.7, 0.1, 0.2, 0.3, 0.4};
    std::vector<double> out;
    out.resize(2);
    qs::project(full, snake.levels[0], q.data(), out.data());
    CHECK(out == std::vector<double>{1.5, -2});
    out.resize(3);
    qs::project(full, snake.levels[1], q.data(), out.data());
    CHECK(out == std::vector<double>{1.5, -2, 0.7});
    out.resize(5);
    qs::project(full, snake.levels[3], q.data(), out.data());
    CHECK(out == std::vector<double>{1.5, -2, 0.7, 0.1, 0.2});

    qs::Model s3 = qs::toy::spatial_snake(3, 0.3, {1});  // R3, SE3, SE3R1, full
    const std::vector<double> q3 = {1, 2, 3, 0, 0, std::sqrt(0.5), std::sqrt(0.5), 0.1, 0.2, 0.3};
    out.resize(3);
    qs::project(s3.full_level(), s3.levels[0], q3.data(), out.data());
    CHECK(out == std::vector<double>{1, 2, 3});
    out.resize(8);
    qs::project(s3.full_level(), s3.levels[2], q3.data(), out.data());
    CHECK(out == std::vector<double>(q3.begin(), q3.begin() + 8));
}

TEST_CASE("is_quotient accepts simplifications only") {
    qs::Model snake = qs::toy::planar_snake(4, 0.3, {2});  // R2, SE2, SE2R2, full
    const auto& L = snake.levels;
    CHECK(qs::is_quotient(L[0], L[1]));
    CHECK(qs::is_quotient(L[0], L[3]));
    CHECK(qs::is_quotient(L[1], L[2]));
    CHECK(qs::is_quotient(L[2], L[3]));
    CHECK_FALSE(qs::is_quotient(L[1], L[0]));
    CHECK_FALSE(qs::is_quotient(L[3], L[2]));
    CHECK_FALSE(qs::is_quotient(L[2], L[2]));
    CHECK(qs::is_quotient(L[2], L[2], false));
    qs::Model s3 = qs::toy::spatial_snake(2, 0.3, {});
    CHECK_FALSE(qs::is_quotient(L[0], s3.levels[1]));  // R2 under SE3: different worlds
    CHECK(qs::fiber_dimension(L[0], L[3]) == 5);
}

TEST_CASE("fiber samples project back onto their base vertex and cover the fiber") {
    SUBCASE("arm: R2 under R5") {
        qs::Model arm = qs::toy::planar_arm(5, 0.4, 0.05, 2.5, {2});
        check_roundtrip(arm, 0, 1);
    }
    SUBCASE("planar snake: R2 -> SE2 -> SE2R2 -> full, and R2 -> full") {
        qs::Model snake = qs::toy::planar_snake(4, 0.3, {2});
        check_roundtrip(snake, 0, 1);
        check_roundtrip(snake, 1, 2);
        check_roundtrip(snake, 2, 3);
        check_roundtrip(snake, 0, 3);
    }
    SUBCASE("spatial snake: R3 -> SE3 -> SE3R1 -> full") {
        qs::Model s3 = qs::toy::spatial_snake(3, 0.3, {1});
        check_roundtrip(s3, 0, 1);
        check_roundtrip(s3, 1, 2);
        check_roundtrip(s3, 2, 3);
        check_roundtrip(s3, 0, 3);
    }
}

TEST_CASE("uniform samples stay in bounds, wrapped angles in [-pi, pi)") {
    qs::Model snake = qs::toy::planar_snake(3, 0.3, {});
    const qs::Metric m = qs::metric_for(snake.full_level());
    qs::Rng rng(11);
    std::vector<double> x(m.stride());
    double lo = 10, hi = -10;
    for (int i = 0; i < 5000; ++i) {
        qs::sample_uniform(m, rng, x.data());
        CHECK(within_bounds(m, x.data()));
        lo = std::min(lo, x[2]);
        hi = std::max(hi, x[2]);
    }
    CHECK(lo < -3.0);
    CHECK(hi > 3.0);
}
