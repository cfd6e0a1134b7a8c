// model_equal.hpp: every field of the flat model that planning reads, compared bitwise.
#include "tests/support/model_equal.hpp"

#include <cstring>
#include <vector>

namespace qs::gen {

namespace {

bool eq(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool eq(const Vec3& a, const Vec3& b) { return eq(a.x, b.x) && eq(a.y, b.y) && eq(a.z, b.z); }
bool eq(const Mat3& a, const Mat3& b) { return std::memcmp(a.m, b.m, sizeof a.m) == 0; }
bool eq(const Pose& a, const Pose& b) { return eq(a.rot, b.rot) && eq(a.pos, b.pos); }
template <class T>
bool eq(const T& a, const T& b) { return a == b; }
template <class T>
bool eq(const std::vector<T>& a, const std::vector<T>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (!eq(a[i], b[i])) return false;
    return true;
}

}  // namespace

std::string model_difference(const Model& a, const Model& b) {
#define QS_SAME(field) \
    if (!eq(a.field, b.field)) return #field;
    QS_SAME(world) QS_SAME(world_lower) QS_SAME(world_upper)
    QS_SAME(obstacles.box_pose) QS_SAME(obstacles.box_half) QS_SAME(obstacles.box_name)
    QS_SAME(obstacles.sphere_center) QS_SAME(obstacles.sphere_radius) QS_SAME(obstacles.sphere_name)
    QS_SAME(obstacles.capsule_pose) QS_SAME(obstacles.capsule_half_length) QS_SAME(obstacles.capsule_radius)
    QS_SAME(obstacles.capsule_name)
    QS_SAME(robot_name) QS_SAME(chain.base) QS_SAME(chain.base_pose) QS_SAME(chain.base_next)
    QS_SAME(chain.position_lower) QS_SAME(chain.position_upper) QS_SAME(chain.joint_kind) QS_SAME(chain.joint_axis)
    QS_SAME(chain.joint_lower) QS_SAME(chain.joint_upper) QS_SAME(chain.joint_coordinate) QS_SAME(chain.next)
    QS_SAME(chain.link_name) QS_SAME(chain.self_collision)
    QS_SAME(bodies.frame) QS_SAME(bodies.kind) QS_SAME(bodies.local) QS_SAME(bodies.half) QS_SAME(bodies.radius)
    QS_SAME(bodies.name) QS_SAME(self_pairs.a) QS_SAME(self_pairs.b)
    QS_SAME(problem.start) QS_SAME(problem.goal)
    QS_SAME(problem.settings.range) QS_SAME(problem.settings.goal_bias) QS_SAME(problem.settings.resolution)
    QS_SAME(problem.settings.time_limit) QS_SAME(problem.settings.iteration_limit) QS_SAME(problem.settings.seed)
    QS_SAME(problem.settings.simplify) QS_SAME(problem.settings.fiber_base) QS_SAME(problem.settings.extend)
#undef QS_SAME
    if (a.levels.size() != b.levels.size()) return "levels";
    for (std::size_t i = 0; i < a.levels.size(); ++i) {
        const Level &x = a.levels[i], &y = b.levels[i];
        if (x.name != y.name || x.base != y.base || x.links != y.links || x.joint_dofs != y.joint_dofs ||
            x.dimension != y.dimension || x.stride != y.stride || x.body_begin != y.body_begin || x.body_end != y.body_end ||
            x.pair_begin != y.pair_begin || x.pair_end != y.pair_end || !eq(x.lower, y.lower) || !eq(x.upper, y.upper) ||
            x.full != y.full)
            return "levels[" + std::to_string(i) + "]";
    }
    if (a.problem.sequences.size() != b.problem.sequences.size()) return "problem.sequences";
    for (std::size_t i = 0; i < a.problem.sequences.size(); ++i)
        if (a.problem.sequences[i].name != b.problem.sequences[i].name || a.problem.sequences[i].levels != b.problem.sequences[i].levels)
            return "problem.sequences[" + std::to_string(i) + "]";
    return {};
}

}  // namespace qs::gen
