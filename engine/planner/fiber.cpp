#include "engine/planner/fiber.hpp"

#include <cassert>

#include "engine/core/kinematics.hpp"

namespace qs {

namespace {

// Whether the smaller base keeps everything of the larger base, or only its position.
bool base_projects(BaseMode small, BaseMode large) {
    if (small == large) return true;
    return (small == BaseMode::R2 && large == BaseMode::SE2) || (small == BaseMode::R3 && large == BaseMode::SE3);
}

double sample_coordinate(const Metric& m, std::size_t i, Rng& rng) {
    if (m.kind[i] == CoordKind::Wrapped) return wrap_angle(rng.uniform(-kPi, kPi));
    return rng.uniform(m.lower[i], m.upper[i]);
}

void sample_quaternion(Rng& rng, double* out) {
    const Quat q = rng.quaternion();
    out[0] = q.x;
    out[1] = q.y;
    out[2] = q.z;
    out[3] = q.w;
}

}  // namespace

bool is_quotient(const Level& small, const Level& large, bool strict) {
    if (!base_projects(small.base, large.base)) return false;
    if (small.links > large.links || small.joint_dofs > large.joint_dofs) return false;
    return !strict || small.dimension < large.dimension;
}

std::uint16_t fiber_dimension(const Level& small, const Level& large) {
    return static_cast<std::uint16_t>(large.dimension - small.dimension);
}

void project(const Level& large, const Level& small, const double* q, double* out) {
    assert(is_quotient(small, large, false));
    const std::size_t bs = joint_offset(small.base), bl = joint_offset(large.base);
    // R2 <- SE2 and R3 <- SE3 keep the leading position coordinates; equal bases copy all.
    for (std::size_t i = 0; i < bs; ++i) out[i] = q[i];
    for (std::size_t j = 0; j < small.joint_dofs; ++j) out[bs + j] = q[bl + j];
}

void sample_uniform(const Metric& m, Rng& rng, double* out) {
    const std::size_t n = m.stride();
    for (std::size_t i = 0; i < n;) {
        if (m.kind[i] == CoordKind::Quat) {
            sample_quaternion(rng, out + i);
            i += 4;
        } else {
            out[i] = sample_coordinate(m, i, rng);
            ++i;
        }
    }
}

void sample_fiber(const Level& small, const Level& large, const Metric& lm, const double* base_q, Rng& rng,
                  double* out) {
    assert(is_quotient(small, large, false));
    assert(lm.stride() == large.stride);
    const std::size_t bs = joint_offset(small.base), bl = joint_offset(large.base);
    for (std::size_t i = 0; i < bs; ++i) out[i] = base_q[i];
    // The base rotation the smaller level dropped.
    if (bs < bl) {
        if (large.base == BaseMode::SE2)
            out[2] = sample_coordinate(lm, 2, rng);
        else
            sample_quaternion(rng, out + 3);
    }
    for (std::size_t j = 0; j < small.joint_dofs; ++j) out[bl + j] = base_q[bs + j];
    for (std::size_t c = bl + small.joint_dofs; c < large.stride; ++c)
        out[c] = sample_coordinate(lm, c, rng);
}

}  // namespace qs
