#include "engine/collision/self_pairs.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "engine/core/kinematics.hpp"
#include "engine/collision/narrowphase.hpp"

namespace qs {

namespace {

// A body's core: the segment (a point for spheres and boxes) and the radius about it that holds
// the body (a box's circumscribed sphere), in its link frame.
struct Core {
    Vec3 a, b;
    double radius;
};

Core core(const Bodies& bodies, std::uint32_t i) {
    const np::Shape s = np::make_shape(bodies.kind[i], bodies.local[i], bodies.half[i], bodies.radius[i]);
    if (bodies.kind[i] == ShapeKind::Box) return {bodies.local[i].pos, bodies.local[i].pos, norm(bodies.half[i])};
    return {s.a, s.b, s.radius};
}

struct Joint {
    std::int16_t coordinate;
    double lo, hi;  // the angle's range
    double lever;   // bound on the distance from the joint's origin to the moving body
};

}  // namespace

ApartProof prove_apart(const Model& m, std::span<const LinkStep> steps, std::uint32_t a, std::uint32_t b,
                       double tolerance, std::size_t node_budget) {
    const Bodies& bodies = m.bodies;
    if (bodies.frame[a] > bodies.frame[b]) std::swap(a, b);
    const std::size_t fa = bodies.frame[a], fb = bodies.frame[b];
    const Core ca = core(bodies, a), cb = core(bodies, b);
    const Chain& chain = m.chain;
    std::vector<Joint> joints;
    std::size_t coordinates = 0;
    // Joint t turns about frame t + 1's origin; b lies within the later offsets plus its reach.
    double lever = std::max(norm(cb.a), norm(cb.b));
    for (std::size_t t = fb; t-- > fa;) {
        if (steps[t].coordinate >= 0) {
            joints.push_back({steps[t].coordinate, chain.joint_lower[t], chain.joint_upper[t], lever});
            coordinates = std::max(coordinates, static_cast<std::size_t>(steps[t].coordinate) + 1);
        }
        lever += norm(steps[t].next.pos);
    }
    std::vector<double> q(coordinates, 0.0);
    // The clearance with the joints at q: body b placed from frame fa, which is the identity.
    const auto clearance = [&] {
        Pose f, next;
        for (std::size_t t = fa; t < fb; ++t) {
            next_frame(steps[t], f, q.data(), next);
            f = next;
        }
        const double d2 = np::segment_segment_sq(ca.a, ca.b, f * cb.a, f * cb.b);
        return std::sqrt(d2) - ca.radius - cb.radius;
    };
    ApartProof proof;
    if (joints.empty()) {  // a fixed relative pose
        proof.nodes = 1;
        proof.apart = clearance() > tolerance;
        return proof;
    }
    // A few random angles first: a pair that can touch usually shows it at once.
    std::mt19937_64 rng(1);
    for (int k = 0; k < 64; ++k) {
        for (const Joint& j : joints) q[static_cast<std::size_t>(j.coordinate)] = std::uniform_real_distribution<double>(j.lo, j.hi)(rng);
        ++proof.nodes;
        if (clearance() <= tolerance) return proof;
    }
    // Depth first over boxes of joint angles, each as (lo, hi) per joint.
    const std::size_t n = joints.size();
    std::vector<double> stack;
    for (const Joint& j : joints) stack.push_back(j.lo), stack.push_back(j.hi);
    std::vector<double> box(2 * n);
    while (!stack.empty()) {
        if (++proof.nodes > node_budget) return proof;
        std::copy(stack.end() - static_cast<std::ptrdiff_t>(2 * n), stack.end(), box.begin());
        stack.resize(stack.size() - 2 * n);
        double slack = 0, widest = -1;
        std::size_t split = 0;
        for (std::size_t i = 0; i < n; ++i) {
            const double lo = box[2 * i], hi = box[2 * i + 1];
            q[static_cast<std::size_t>(joints[i].coordinate)] = 0.5 * (lo + hi);
            const double spread = joints[i].lever * 0.5 * (hi - lo);
            slack += spread;
            if (spread > widest) widest = spread, split = i;
        }
        const double c = clearance();
        if (c <= tolerance) return proof;  // the pair may touch
        if (c - slack > tolerance) continue;  // apart over the whole box
        const double hi = box[2 * split + 1], mid = 0.5 * (box[2 * split] + hi);
        box[2 * split + 1] = mid;
        stack.insert(stack.end(), box.begin(), box.end());
        box[2 * split] = mid, box[2 * split + 1] = hi;
        stack.insert(stack.end(), box.begin(), box.end());
    }
    proof.apart = true;
    return proof;
}

}  // namespace qs
