#pragma once
// Random planning problems for property tests (issue 15): from a seed, a robot, a world, start
// and goal, quotient spaces and sequences, kept as a plain description (GenProblem) and written
// as `.qs` text (to_qs), so that the whole pipeline is under test and a failing problem is a file.
//
// GenProblem holds the documented meaning of what the text says (docs/qs-language.md), computed
// here and never by the compiler: tests/support/problem_check.hpp re-checks paths from it alone.
// Angles are radians; vectors are 3D (z = 0 in the plane).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace qs::gen {

using V3 = std::array<double, 3>;

enum class Shape : std::uint8_t { Box, Sphere, Capsule };

struct GenShape {
    Shape kind = Shape::Sphere;
    // Box: centre `at`, full size `size`, rotation `rpy` (plane: rpy[2] is `rot`).
    // Sphere / disk: centre `at`, `radius`.
    // Capsule: segment `from` -> `to`, `radius`; `by_length` writes `capsule L radius R`
    // (from the origin along x to (L, 0, 0)).
    V3 at{}, size{}, rpy{}, from{}, to{};
    double radius = 0;
    bool by_length = false, has_at = false, has_rot = false;
};

enum class Joint : std::uint8_t { Revolute, Continuous, Fixed };

struct GenJoint {
    Joint kind = Joint::Revolute;
    V3 axis{0, 0, 1};        // as written (not normalised)
    char axis_name = 0;      // 'x', 'y', 'z', 'v' (a vector) or 0 (omitted: z)
    double lower = 0, upper = 0;
    std::string limits_text; // how the limits are written, e.g. "(-pi, pi)"
};

// `next`: a translation, optionally a rotation of the next joint's frame.
struct GenOffset {
    bool given = false;      // false: no `next` (identity)
    bool scalar = false;     // written `next L`: (L, 0, 0)
    bool has_rot = false;
    V3 t{}, rpy{};           // plane: rpy[2] is `rot`
};

struct GenLink {
    std::string name;
    GenJoint joint;
    std::vector<GenShape> bodies;
    GenOffset next;
    int repeat_group = -1;   // >= 0: written with the group's other links as one `repeat`
};

enum class Base : std::uint8_t { Fixed, Planar, Spatial };

struct GenBase {
    Base kind = Base::Fixed;
    V3 at{}, rpy{};          // fixed base pose (plane: rpy[2] is `rot`)
    bool has_at = false, has_rot = false;
    std::vector<GenShape> bodies;
    GenOffset next;
    bool has_bounds = false;
    V3 lower{}, upper{};     // free base position bounds (the world's unless has_bounds)
};

struct GenQuotient {
    std::string name;
    bool position = false;   // `position disk|sphere radius`, else `keep keep links`
    double radius = 0;
    int keep = 0;
    bool by_names = false;   // `keep l1 l2` rather than `keep 2 links`
    int dimension = 0;
};

struct GenProblem {
    std::uint64_t seed = 0;
    std::string mode;        // the generator mode that made it (problem_gen.cpp)
    bool space = false;
    V3 world_lower{}, world_upper{};
    std::vector<GenShape> obstacles;
    GenBase base;
    std::vector<GenLink> links;
    bool self_collision = true;
    bool write_self_collision = false;
    std::vector<GenQuotient> quotients;
    // Start and goal as the file writes them: base position, then theta (plane) or roll pitch
    // yaw (space) for a free base, then one value per movable joint.
    std::vector<double> start, goal;
    std::vector<std::vector<std::string>> sequences;  // level names, smallest first, full last
    std::vector<std::string> sequence_names;          // "" : unnamed
    std::uint64_t plan_seed = 1, iterations = 2000;
    double time_s = 30;
    bool simplify = true;
    std::string fiber_base, extend;                   // "" : the default

    [[nodiscard]] int movable() const;
    [[nodiscard]] int full_dimension() const;
    [[nodiscard]] std::string robot_name() const { return "r"; }
};

// What to generate. Every kind of robot is possible under every mode.
struct GenOptions {
    bool obstacles = true;       // false: an empty world (and self-collision off): always solvable
    bool ompl_compatible = false;  // only bounded joints whose range is under a full turn
    int max_links = 12;
    int max_obstacles = 8;
};

// splitmix64: small, and the same sequence on every platform.
struct GenRng {
    std::uint64_t s;
    std::uint64_t next();
    double uniform(double lo, double hi);
    std::size_t below(std::size_t n);
    bool chance(double p) { return uniform(0, 1) < p; }
};

// A problem whose start and goal are free of collision by problem_check's own checker (with a
// clearance of at least kEndClearance), within limits and bounds. Deterministic in seed and options.
inline constexpr double kEndClearance = 1e-3;
[[nodiscard]] GenProblem generate(std::uint64_t seed, const GenOptions& options);

// The problem as a `.qs` file; a first comment line names its mode and seed.
[[nodiscard]] std::string to_qs(const GenProblem& p);

// Counts of what the problem holds, for campaign records: keys such as "base.spatial",
// "joint.continuous", "limits.full_circle", "shape.capsule_from_to".
void count_features(const GenProblem& p, std::vector<std::pair<std::string, long>>& counts);

}  // namespace qs::gen
