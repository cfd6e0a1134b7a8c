// Self pairs proven apart (engine/collision/self_pairs.hpp): exactly where a fine search over the
// joint limits finds them apart, and never touching at random angles within the limits.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "engine/collision/narrowphase.hpp"
#include "engine/collision/self_pairs.hpp"
#include "engine/core/kinematics.hpp"
#include "tools/scenes/toy_models.hpp"

using namespace qs;

TEST_CASE("self pairs proven apart: exactly where a fine search over the joint limits finds them apart") {
    // A 3-link planar arm (links of length 1, radius 0.1): l1 and l3 meet only when joints 2 and
    // 3 fold far enough. A 401 x 401 grid over the joint box, its edges included, gives the
    // least clearance; the proof must hold where that is clearly positive and fail wherever
    // the grid finds contact.
    std::size_t proven = 0, refused = 0;
    for (const double limit_deg : {60.0, 100.0, 105.0, 110.0, 112.0, 113.0, 114.0, 115.0, 135.0, 170.0}) {
        const double limit = limit_deg * kPi / 180;
        const Model m = toy::planar_arm(3, 1.0, 0.1, limit, {});
        double least = INFINITY;
        for (int i = 0; i <= 400; ++i)
            for (int j = 0; j <= 400; ++j) {
                const double q2 = -limit + 2 * limit * i / 400, q3 = -limit + 2 * limit * j / 400;
                const Vec3 p2{1 + std::cos(q2), std::sin(q2), 0};
                const Vec3 p3 = p2 + Vec3{std::cos(q2 + q3), std::sin(q2 + q3), 0};
                least = std::min(least, std::sqrt(np::segment_segment_sq({0, 0, 0}, {1, 0, 0}, p2, p3)) - 0.2);
            }
        const ApartProof p = prove_apart(m, link_steps(m.chain), 0, 2, 1e-6, std::size_t{1} << 20);
        CAPTURE(limit_deg);
        CAPTURE(least);
        if (least > 0.05) CHECK(p.apart);
        if (least <= 0) CHECK(!p.apart);
        proven += p.apart, refused += !p.apart;
    }
    CHECK(proven >= 4);  // up to 110 degrees l3 keeps well clear of l1
    CHECK(refused >= 3);
    // With no movable joint between them, one fixed clearance: l1 and l3 of the arm with joints
    // 2 and 3 fixed, straight (0.8 apart), then with link 2 turned back onto link 1 (touching).
    Model fixed = toy::planar_arm(3, 1.0, 0.1, 1.0, {});
    for (const std::size_t j : {1, 2}) fixed.chain.joint_kind[j] = JointKind::Fixed, fixed.chain.joint_coordinate[j] = -1;
    CHECK(prove_apart(fixed, link_steps(fixed.chain), 0, 2, 1e-6, 100).apart);
    fixed.chain.next[0].rot = to_matrix(Quat{0, 0, 1, 0});  // half a turn about z
    CHECK(!prove_apart(fixed, link_steps(fixed.chain), 0, 2, 1e-6, 100).apart);
}

TEST_CASE("self pairs proven apart never touch at random angles within the limits") {
    std::mt19937_64 rng(31);
    std::size_t proven = 0, tried = 0;
    for (Model m : {toy::spatial_snake(4, 0.3, {}), toy::spatial_arm7({}), toy::planar_snake(5, 0.25, {})}) {
        const std::vector<LinkStep> steps = link_steps(m.chain);
        const Level& l = m.levels.back();
        std::vector<double> q(m.chain.links(), 0.0);
        for (std::uint32_t k = l.pair_begin; k < l.pair_end; ++k) {
            const std::uint32_t a = m.self_pairs.a[k], b = m.self_pairs.b[k];
            ++tried;
            if (!prove_apart(m, steps, a, b, 1e-6, 8192).apart) continue;
            ++proven;
            for (int s = 0; s < 20000; ++s) {
                for (std::size_t j = 0; j < m.chain.links(); ++j)
                    if (m.chain.joint_coordinate[j] >= 0)
                        q[static_cast<std::size_t>(m.chain.joint_coordinate[j])] =
                            std::uniform_real_distribution<double>(m.chain.joint_lower[j], m.chain.joint_upper[j])(rng);
                std::vector<Pose> frames(m.chain.links() + 1);
                for (std::size_t j = 0; j < m.chain.links(); ++j) next_frame(steps[j], frames[j], q.data(), frames[j + 1]);
                const auto shape = [&](std::uint32_t i) {
                    return np::make_shape(m.bodies.kind[i], frames[m.bodies.frame[i]] * m.bodies.local[i], m.bodies.half[i],
                                          m.bodies.radius[i]);
                };
                REQUIRE(!np::overlap(shape(a), shape(b)));
            }
        }
    }
    CHECK(proven >= 3);
    CHECK(proven < tried);
}
