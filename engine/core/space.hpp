#pragma once
// The metric of a level's configuration space, as OMPL defines it for the same spaces so that
// ranges, resolutions and distances mean the same in qsplan and in the OMPL comparison:
// a level is a product of blocks, its distance the weighted sum of the blocks' distances.
//   linear block (R^n, with wrapped angle coordinates): Euclidean, angle differences wrapped
//   quaternion block (SO(3)): acos |q . q'|, at most pi/2
// Weights: SE(2)'s angle 0.5 (OMPL's SE2StateSpace), everything else 1.
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "engine/core/model.hpp"

namespace qs {

enum class CoordKind : std::uint8_t { Linear, Wrapped, Quat };

// The blocks of a metric as metric_for lays them out, for code that specialises on them (the
// nearest-neighbour index's kernels): [position block] [rotation block] [joint block].
//   Joints: one weight-1 block (a joint-only level, or an R^2 or R^3 base without joints);
//   R2, R3: a weight-1 position block of 2 or 3 coordinates, then a weight-1 joint block;
//   SE2, SE3: a position block, the rotation block (SE(2)'s wrapped angle, SE(3)'s quaternion),
//     then a weight-1 joint block if the level has joints;
//   Generic: anything else (hand-built metrics; a level without coordinates).
enum class MetricLayout : std::uint8_t { Generic, Joints, R2, R3, SE2, SE3 };

struct Metric {
    std::vector<CoordKind> kind;         // per storage coordinate
    std::vector<std::uint8_t> block;     // per storage coordinate
    std::vector<double> block_weight;    // per block
    std::vector<std::uint8_t> block_is_quat;
    std::vector<double> lower, upper;    // per storage coordinate (sampling bounds)
    double extent = 0;                   // OMPL's getMaximumExtent: sum of weighted block extents
    // One linear block of weight 1 and no wrapped coordinate (R^n: the arms, the KUKA, R2 and
    // R3 levels), for which distance and interpolate take a straight loop with the general
    // path's operations in its order, so the same bits. Hand-built metrics may leave it false.
    bool euclidean = false;
    // The layout metric_for built (hand-built metrics may leave it Generic), and where its joint
    // block starts: [joints_begin, stride) (stride when there is none; 0 for Joints).
    MetricLayout layout = MetricLayout::Generic;
    std::uint32_t joints_begin = 0;
    bool joints_wrap = false;  // a wrapped coordinate in the joint block

    [[nodiscard]] std::size_t stride() const { return kind.size(); }
};

[[nodiscard]] Metric metric_for(const Level& level);

// The level's space as the paper writes it: "R^8", "SE(2) x R^4", "SE(3)", "R^2".
[[nodiscard]] std::string space_name(const Level& level);

// Angle wrapped into [-pi, pi).
[[nodiscard]] double wrap_angle(double a);

[[nodiscard]] double distance(const Metric& m, const double* a, const double* b);

// The quaternion block's distance: the angle acos |a . b| between the unit 4-vectors a and +-b
// (half the rotation from a to b, at most pi/2). acos loses half the digits near 0: a unit
// quaternion normalised in doubles often has a . a one ulp below 1, and acos(1 - 1.1e-16) is
// 1.5e-8, so a goal test `distance < 1e-9` failed for the goal itself. For unit u, v at angle phi,
// |u - v| = 2 sin(phi/2) and |u + v| = 2 cos(phi/2), so phi = 2 atan2(|u - v|, |u + v|): well
// conditioned at every angle, exactly 0 for a == +-b, the same value as acos |a . b| otherwise (to
// rounding). Inline so that the nearest-neighbour kernels compute it with the same operations.
[[nodiscard]] inline double quat_angle(const double* a, const double* b) {
    const double dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
    const double s = dot < 0 ? -1.0 : 1.0;  // the nearer of b and -b, which are the same rotation
    double minus = 0, plus = 0;
    for (int k = 0; k < 4; ++k) {
        const double m = a[k] - s * b[k], p = a[k] + s * b[k];
        minus += m * m;
        plus += p * p;
    }
    return 2 * std::atan2(std::sqrt(minus), std::sqrt(plus));
}

// out = a + t (b - a) along the geodesic: lerp, shortest-way angles, slerp for quaternions.
void interpolate(const Metric& m, const double* a, const double* b, double t, double* out);

}  // namespace qs
