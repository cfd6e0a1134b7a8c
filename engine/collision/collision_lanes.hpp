#pragma once
// The native checker's lane path: W configurations of one first_collision batch in the W lanes
// of a SIMD register, in double precision, with the scalar path's operations in the scalar path's
// order (no FMA: -ffp-contract=off), so that each lane computes the scalar path's bits and hence
// its verdicts. What the lanes do not decide (the exact tests past their cheap accept and reject
// shortcuts) goes back to the scalar narrow phase, one lane at a time, through the callbacks.
//
// One body of code (collision_lanes_impl.hpp and its parts in lanes/) is compiled three times:
// SSE2 (2 lanes, the default build's instruction set), AVX2 (4) and AVX-512 (8) in their own
// translation units, which are entered only after a run-time CPU check (collision.cpp). The
// structures here are plain data with raw pointers so that those translation units instantiate
// no shared inline or template code (a copy of which, built with AVX, the linker could pick for
// the whole program).
#include <cstddef>
#include <cstdint>

#include "engine/core/simd.hpp"

namespace qs::lanes {

// Up to this many obstacles the checker scans them all (ObstacleMode::Scan), and the lane path
// broadcasts their boxes once per call (the scene's kLinearObstacles).
constexpr std::uint32_t kLinearObstacles = 8;

// ShapeKind and BaseMode (engine/core/model.hpp) as the lanes read them from plain bytes;
// lane_model.cpp asserts that they agree, and that the limits below are the scene's.
constexpr std::uint8_t kBox = 0, kSphere = 1, kCapsule = 2;  // ShapeKind
constexpr std::uint8_t kNone = 0, kR2 = 1, kSE2 = 2, kR3 = 3, kSE3 = 4;  // BaseMode

// How a body's obstacles are found (Model::obstacle_mode). Scan: every obstacle is tested in the
// lanes (few of them). Masks: the candidates of the lanes' union box (AxisMasks), tested in the
// lanes. Cells: per lane, the obstacles listed in the cell of the body's ball centre (`near`).
enum class ObstacleMode : std::uint8_t { Scan = 0, Masks = 1, Cells = 2 };

// Query::fixed_clear: for a fixed base, whether its frame-0 reach ball is clear of every obstacle.
enum class FixedClear : int { NotFixed = -1, No = 0, Yes = 1 };

inline constexpr std::size_t kMaxLanes = 8;
inline constexpr std::size_t kBoxFields = 6;

struct Step {  // LinkStep in plain form
    double next_rot[9], next_pos[3];
    bool next_rotates;
    std::int8_t next_sparsity, axis;  // axis: 0..2 or -1 (general axes take the scalar path)
    double sign;
    std::int16_t coordinate;
};

struct Body {
    std::uint16_t frame;
    std::uint8_t kind;  // ShapeKind
    std::int8_t sparse_a, sparse_b;
    std::uint8_t near_class;  // Near::lists
    double local_rot[9], local_pos[3];  // boxes
    double half[3], radius;
    double a[3], b[3];  // capsule ends / sphere centre in the link frame
};

struct Obstacle {
    std::uint8_t kind;  // ShapeKind
    bool aligned;       // a box whose rotation is the identity
    double rot[9], pos[3], half[3];
    double outer, inner;  // np::box_outer_radius, box_inner_radius (boxes)
    double radius;        // spheres and capsules
};

// A body of one lane, handed back to the scalar narrow phase.
struct Shape {
    std::uint8_t kind;
    double rot[9], pos[3];  // boxes
    double half[3], radius;
    double a[3], b[3];
};

// NearCells (broadphase.hpp) in plain form: ObstacleMode::Cells. One grid, and per class of body
// radius (Body::near_class) the lists of the obstacles near each cell for that radius.
inline constexpr std::size_t kNearClasses = 4;
struct Near {
    double lo[3], inv[3], limit[3];   // cell of p: (p - lo) * inv, in range when below limit
    std::uint32_t n[3], outside;      // cells per axis; `outside` lists none, `outside` + 1 all
    struct Lists {
        double far_lo[3], far_hi[3];  // outside the cells and beyond these: no obstacle is near
        const std::uint32_t* start;   // outside + 3 offsets into items
        const std::uint16_t* items;
    } lists[kNearClasses];
    // The obstacle boxes again, 8 doubles each, 32-byte aligned: lo x, y, z, 0, hi x, y, z, 0
    // (one vector compare a bound, the zeros always in order: a box test is two compares and
    // one branch, not six, on a result the predictor could not guess).
    const double* box4;
};

// AxisMasks (broadphase.hpp) of one word in plain form: ObstacleMode::Masks.
struct Masks {
    int axes;  // 2: a plane scene, z left out
    double lo[3], inv[3];
    const std::uint64_t *starts, *ends;  // [axis][bin]
    std::uint64_t all;
};
inline constexpr std::uint32_t kMaskBins = 64;  // AxisMasks::kBins

struct Model {
    const Step* steps;
    const Body* bodies;
    const Obstacle* obstacles;
    std::uint32_t obstacle_count;
    const double *olx, *oly, *olz, *ohx, *ohy, *ohz;  // obstacle boxes, SoA
    // With ObstacleMode::Scan, the same boxes broadcast: field f (lo x, hi x, lo y, hi y, lo z,
    // hi z) of obstacle k is kMaxLanes copies at boxes + (k * kBoxFields + f) * kMaxLanes,
    // 64-byte aligned. AVX2 compares take a full vector from memory but no broadcast operand,
    // so the boxes are broadcast once per call instead of once per use. Else null: the masks'
    // candidates are scattered, and a broadcast per use serves them better than the table.
    const double* boxes;
    // With ObstacleMode::Scan the obstacles are tested in groups of up to two neighbours in x: the
    // group's union box first (box number obstacle_count + g in `boxes`), then its members
    // group_member[group_begin[g] .. group_begin[g + 1]). A body box that meets no member's box
    // misses the union box too (the same comparisons), so only the work changes: on
    // planar_snake.qs most bodies meet neither wall nor the posts between them. No groups
    // (group_count 0): every obstacle in turn (two or fewer, where a group would only add a test).
    std::uint32_t group_count;
    std::uint8_t group_begin[kLinearObstacles + 1], group_member[kLinearObstacles];
    const std::uint32_t *pair_a, *pair_b;
    double base_rot[9], base_pos[3];  // a fixed base's pose (read per call: callers may move it)
    bool world_planar;   // CollisionScene::planar
    bool ball;           // few enough obstacles for the reach-ball test
    // How a body's obstacles are found. Plane scenes beyond the masks (the grid) take the scalar
    // path: the union box of distant lanes holds too many candidates, and a grid query per lane
    // cost more than the lanes saved.
    ObstacleMode obstacle_mode;
    Masks masks;
    Near near;
    void* context;  // the CollisionScene (read only), for the callbacks
    // The scalar exact tests (lane_model.cpp), the same functions the scalar path calls. noexcept:
    // the lane units are built without exceptions (engine/CMakeLists.txt).
    bool (*obstacle_exact)(void* context, const Shape& s, std::uint32_t k) noexcept;
    bool (*pair_exact)(void* context, const Shape& a, const Shape& b) noexcept;
    // np::local_segment_box_within(la, lb, h, limit): the last step of segment_box_within_radii.
    bool (*segment_box_rest)(const double la[3], const double lb[3], const double h[3], double limit) noexcept;
};

struct Query {
    std::uint8_t base;  // BaseMode
    bool planar;        // the planar path (planar_path, scene.hpp)
    std::uint32_t body_begin, body_end, pair_begin, pair_end;
    // Per self pair of the level, in order: the scratch offsets (in lane vectors) of its bodies.
    const std::uint32_t* pair_scratch;
    std::uint32_t joint_offset;
    const double* reach;  // per frame of the level
    FixedClear fixed_clear;
    const double* configs;
    std::size_t count, stride;
    double* scratch;            // kScratchDoubles(bodies) doubles, 64-byte aligned
    // For the every-verdict entry's sieve (all_*): room for kSieveChunk configuration indices.
    std::uint32_t* pending_index;
};

inline constexpr std::size_t kSieveChunk = 512;  // configurations sieved before the chain runs

inline constexpr std::size_t kPerBody = 24;  // lane vectors per body in the scratch
[[nodiscard]] constexpr std::size_t scratch_doubles(std::size_t bodies) { return bodies * kPerBody * kMaxLanes; }

// Index of the first colliding configuration, or -1 (NativeChecker::first_collision).
std::int64_t first_sse2(const Model& m, const Query& q);
std::int64_t first_avx2(const Model& m, const Query& q);
std::int64_t first_avx512(const Model& m, const Query& q);
// Every configuration's verdict, in_collision[i] for configuration i (q.count of them); returns
// how many collide (NativeChecker::collisions).
std::size_t all_sse2(const Model& m, const Query& q, std::uint8_t* in_collision);
std::size_t all_avx2(const Model& m, const Query& q, std::uint8_t* in_collision);
std::size_t all_avx512(const Model& m, const Query& q, std::uint8_t* in_collision);

}  // namespace qs::lanes
