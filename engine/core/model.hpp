#pragma once
// The compiled model: what dsl/compile produces and every engine stage reads. Plain data only,
// no pointers into the syntax tree; every cross reference is an index. Names are kept in cold
// arrays beside the hot ones for diagnostics, summaries and pictures.
//
// Configuration layout of a level (its "storage" coordinates, `Level::stride` doubles):
//   base part, by BaseMode:  None: nothing      R2: x y        SE2: x y theta
//                            R3: x y z          SE3: x y z qx qy qz qw (unit quaternion)
//   then one coordinate per movable joint of the kept links, in chain order.
// A level's manifold dimension differs from its stride only for SE3 (6 dims, 7 numbers).
// Every level keeps a prefix of the chain (links 1..links), so projecting a configuration of a
// larger level onto a smaller one keeps a prefix of the joint coordinates and drops the base's
// rotation when the smaller level's base is R2/R3.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/math.hpp"

namespace qs {

enum class WorldKind : std::uint8_t { Plane, Space };
// In the plane a sphere is a disk, a box a rectangle and a capsule a stadium; all planar
// geometry lives at z = 0 and planar rotations are about z.
enum class ShapeKind : std::uint8_t { Box, Sphere, Capsule };
enum class JointKind : std::uint8_t { Revolute, Continuous, Fixed };
enum class BaseKind : std::uint8_t { Fixed, Planar, Spatial };
enum class BaseMode : std::uint8_t { None, R2, SE2, R3, SE3 };

// Obstacles, one array per shape kind. Box and capsule frames: the shape is centred at `pose.pos`
// with its axes along the columns of `pose.rot`; a capsule's segment runs along local x.
struct Obstacles {
    std::vector<Pose> box_pose;
    std::vector<Vec3> box_half;  // half extents; planar boxes get z half extent 0.5
    std::vector<std::string> box_name;

    std::vector<Vec3> sphere_center;
    std::vector<double> sphere_radius;
    std::vector<std::string> sphere_name;

    std::vector<Pose> capsule_pose;
    std::vector<double> capsule_half_length;
    std::vector<double> capsule_radius;  // 0: a plain segment
    std::vector<std::string> capsule_name;

    [[nodiscard]] std::size_t size() const {
        return box_pose.size() + sphere_center.size() + capsule_pose.size();
    }
};

// Robot bodies in structure-of-arrays form, sorted by frame so that a prefix of the chain owns a
// prefix of the bodies. Frame 0 is the base, frame j (1-based) is link j.
struct Bodies {
    std::vector<std::uint16_t> frame;
    std::vector<ShapeKind> kind;
    std::vector<Pose> local;           // shape frame in its link frame (capsule axis along local x)
    std::vector<Vec3> half;            // box half extents; capsule: (half length, 0, 0)
    std::vector<double> radius;        // sphere and capsule radius
    std::vector<std::string> name;     // e.g. "l3", "base", "R2.disk"

    [[nodiscard]] std::size_t size() const { return frame.size(); }
};

// The kinematic chain of the problem's robot. Link j's frame is
//   T_j = T_{j-1} * next_{j-1} * R(axis_j, q_j)   with T_0 the base frame and next_0 = base_next.
struct Chain {
    BaseKind base = BaseKind::Fixed;
    Pose base_pose;   // world pose of a fixed base
    Pose base_next;   // base frame -> joint of link 1
    Vec3 position_lower, position_upper;  // free base position bounds (planar: z ignored)

    // One entry per link, in chain order.
    std::vector<JointKind> joint_kind;
    std::vector<Vec3> joint_axis;    // unit axis in the joint frame (planar chains: z)
    std::vector<double> joint_lower; // radians; continuous joints: -pi
    std::vector<double> joint_upper; // radians; continuous joints: +pi
    std::vector<std::int16_t> joint_coordinate;  // index among joint coordinates, -1 if fixed
    std::vector<Pose> next;          // link frame -> joint frame of the next link
    std::vector<std::string> link_name;

    bool self_collision = true;

    [[nodiscard]] std::size_t links() const { return joint_kind.size(); }
};

// A quotient space: the robot with its end links removed, or only its base position.
struct Level {
    std::string name;
    BaseMode base = BaseMode::None;
    std::uint16_t links = 0;        // links kept: 1..links
    std::uint16_t joint_dofs = 0;   // movable joints among the kept links
    std::uint16_t dimension = 0;    // manifold dimension
    std::uint16_t stride = 0;       // doubles per stored configuration
    std::uint32_t body_begin = 0, body_end = 0;  // this level's bodies in Model::bodies
    std::uint32_t pair_begin = 0, pair_end = 0;  // its self-collision pairs in Model::self_pairs
    std::vector<double> lower, upper;  // per storage coordinate (quaternion parts: -1, 1)
    // Per joint coordinate (joint_dofs entries, or none for a level without continuous joints):
    // 1 for a continuous joint, whose angle wraps around the circle; 0 for a revolute joint,
    // which never wraps, even when its limits span a whole turn or more (its stops are real).
    std::vector<std::uint8_t> continuous;
    bool full = false;                 // the whole robot
};

struct SelfPairs {
    std::vector<std::uint32_t> a, b;  // body indices
};

// Where GrowQRRT takes the base of a fiber sample on the level below (engine/planner/fiber_base.hpp):
// a random vertex of its tree (the paper's text and OMPL 1.5.2's QRRT) or a uniform point on a
// random tree edge (OMPL 1.5.2's QuotientSpaceGraph::sampleQuotient, which its QRRT overrides).
enum class FiberBase : std::uint8_t { Vertex, Edge };

// What Connect keeps of a step towards a sample (engine/planner/motion.hpp): the whole step only when all
// of it is free (the paper, OMPL's RRT and QRRT), or else the free part up to the first colliding
// state (an "extend until collision" variant the paper does not use; opt-in).
enum class Extend : std::uint8_t { Whole, Partial };

// How an edge is validated (engine/planner/motion.hpp, certify.hpp): proven free with a clearance
// along its whole length (conservative advancement), or checked at states a resolution apart,
// as OMPL does (kept for side-by-side comparisons).
enum class Motion : std::uint8_t { Certified, Resolution };
// What a level's range or resolution fraction is a fraction of (engine/planner/qrrt.cpp,
// setup_levels): its own extent (OMPL's per-space default) or the full space's extent, the same
// absolute value on every level. The two agree on the full level, so `qsplan verify` is unaffected.
enum class Scope : std::uint8_t { Level, Full };

// Restarts (engine/planner/restart.hpp): Unset lets the caller choose (none for one sequence,
// Luby for `sequence auto`); None never restarts; Luby restarts after luby(i) x unit iterations.
enum class RestartKind : std::uint8_t { Unset, None, Luby };

// Planner settings; every default is documented in docs/qs-language.md.
struct Settings {
    double range = 0;            // max step of Connect; 0: range_fraction x the extent range_scope names
    double goal_bias = 0.05;     // probability of sampling the goal
    double resolution = 0.01;    // edge checking step, as a fraction of the extent resolution_scope names
    double range_fraction = 0.2; // OMPL's SelfConfig: 0.2 x the extent
    Scope range_scope = Scope::Level;
    Scope resolution_scope = Scope::Level;
    RestartKind restart = RestartKind::Unset;
    std::uint64_t restart_unit = 0;     // iterations; Luby only
    double time_limit = 60;      // seconds
    std::uint64_t iteration_limit = 0;  // 0: unlimited
    std::uint64_t seed = 1;
    bool simplify = true;        // shortcut the final path
    FiberBase fiber_base = FiberBase::Vertex;
    Extend extend = Extend::Whole;
    Motion motion = Motion::Certified;
    double clearance = 0;        // Motion::Certified: the least distance kept from obstacles and bodies
};

struct Sequence {
    std::string name;
    std::vector<std::uint16_t> levels;  // indices into Model::levels, smallest first, full last
};

// Where a statement is written, for diagnostics raised after compilation (a start or goal in
// collision): 1-based line and column (bytes), the span's width on that line, the line's text.
// line 0: unknown (a model built by hand).
struct SourceLocation {
    std::string file, line_text;
    int line = 0, column = 0, length = 0;
};

struct Problem {
    std::vector<double> start, goal;  // full-space storage coordinates
    SourceLocation start_at, goal_at; // the `start` and `goal` statements
    std::vector<Sequence> sequences;  // at least one; the first is the default
    // `sequence auto`: plan with the portfolio (engine/planner/portfolio.hpp) by default.
    bool auto_sequence = false;
    // The file names no sequence: `sequences` holds only the trivial one the checker added.
    bool default_sequence = false;
    Settings settings;
};

struct Constant {
    std::string name;
    double value = 0;
};

struct Model {
    std::string source_path;
    WorldKind world = WorldKind::Plane;
    Vec3 world_lower, world_upper;
    Obstacles obstacles;
    std::string robot_name;
    Chain chain;
    Bodies bodies;
    SelfPairs self_pairs;
    std::vector<Level> levels;  // projections sorted by dimension, then the full robot last
    Problem problem;
    std::vector<Constant> constants;  // the file's `let` values, for summaries and sweeps

    [[nodiscard]] const Level& full_level() const { return levels.back(); }
};

}  // namespace qs
