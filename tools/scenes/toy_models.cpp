#include "tools/scenes/toy_models.hpp"

#include <cmath>
#include <random>
#include <numbers>
#include <string>

namespace qs::toy {

namespace {

constexpr double kPi = std::numbers::pi;

// "l3", "box12": appended rather than `"l" + std::to_string(n)`, which trips a GCC 12
// -Wrestrict false positive inside char_traits.
std::string numbered(const char* prefix, std::size_t n) {
    std::string s(prefix);
    s += std::to_string(n);
    return s;
}

Pose capsule_pose(Vec3 a, Vec3 b) {
    const Vec3 d = b - a;
    const double len = norm(d);
    Pose p;
    p.pos = 0.5 * (a + b);
    if (len > 0) {
        const Vec3 x = (1.0 / len) * d;
        // Any frame whose first column is x.
        const Vec3 helper = std::fabs(x.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
        Vec3 y = cross(x, helper);
        y = (1.0 / norm(y)) * y;
        const Vec3 z = cross(x, y);
        p.rot = {{x.x, y.x, z.x, x.y, y.y, z.y, x.z, y.z, z.z}};
    }
    return p;
}

void add_body(Model& m, std::uint16_t frame, ShapeKind kind, Pose local, Vec3 half, double radius,
              std::string name) {
    m.bodies.frame.push_back(frame);
    m.bodies.kind.push_back(kind);
    m.bodies.local.push_back(local);
    m.bodies.half.push_back(half);
    m.bodies.radius.push_back(radius);
    m.bodies.name.push_back(std::move(name));
}

void add_link(Model& m, JointKind kind, Vec3 axis, double lo, double hi, Vec3 next, double length,
              double radius) {
    Chain& c = m.chain;
    const auto index = static_cast<std::uint16_t>(c.links() + 1);
    std::int16_t coordinate = -1;
    if (kind != JointKind::Fixed) {
        std::int16_t used = 0;
        for (auto k : c.joint_kind) used = static_cast<std::int16_t>(used + (k != JointKind::Fixed));
        coordinate = used;
    }
    c.joint_kind.push_back(kind);
    c.joint_axis.push_back(axis);
    c.joint_lower.push_back(kind == JointKind::Continuous ? -kPi : lo);
    c.joint_upper.push_back(kind == JointKind::Continuous ? kPi : hi);
    c.joint_coordinate.push_back(coordinate);
    Pose n;
    n.pos = next;
    c.next.push_back(n);
    const std::string name = numbered("l", index);
    c.link_name.push_back(name);
    const Vec3 tip = length * (1.0 / norm(next)) * next;
    add_body(m, index, ShapeKind::Capsule, capsule_pose({0, 0, 0}, tip), {length / 2, 0, 0}, radius, name);
}

std::uint16_t movable_joints(const Chain& c, std::uint16_t links) {
    std::uint16_t n = 0;
    for (std::uint16_t j = 0; j < links; ++j) n = static_cast<std::uint16_t>(n + (c.joint_kind[j] != JointKind::Fixed));
    return n;
}

void fill_level(Model& m, Level& l) {
    const Chain& c = m.chain;
    l.joint_dofs = movable_joints(c, l.links);
    std::uint16_t base_stride = 0, base_dim = 0;
    switch (l.base) {
        case BaseMode::None: break;
        case BaseMode::R2: base_stride = base_dim = 2; break;
        case BaseMode::SE2: base_stride = base_dim = 3; break;
        case BaseMode::R3: base_stride = base_dim = 3; break;
        case BaseMode::SE3: base_stride = 7; base_dim = 6; break;
    }
    l.stride = static_cast<std::uint16_t>(base_stride + l.joint_dofs);
    l.dimension = static_cast<std::uint16_t>(base_dim + l.joint_dofs);
    l.lower.clear();
    l.upper.clear();
    const auto push = [&](double lo, double hi) { l.lower.push_back(lo); l.upper.push_back(hi); };
    if (l.base == BaseMode::R2 || l.base == BaseMode::SE2) {
        push(c.position_lower.x, c.position_upper.x);
        push(c.position_lower.y, c.position_upper.y);
        if (l.base == BaseMode::SE2) push(-kPi, kPi);
    } else if (l.base == BaseMode::R3 || l.base == BaseMode::SE3) {
        push(c.position_lower.x, c.position_upper.x);
        push(c.position_lower.y, c.position_upper.y);
        push(c.position_lower.z, c.position_upper.z);
        if (l.base == BaseMode::SE3)
            for (int i = 0; i < 4; ++i) push(-1, 1);
    }
    l.continuous.clear();
    for (std::uint16_t j = 0; j < l.links; ++j)
        if (c.joint_kind[j] != JointKind::Fixed) {
            push(c.joint_lower[j], c.joint_upper[j]);
            l.continuous.push_back(c.joint_kind[j] == JointKind::Continuous ? 1 : 0);
        }
}

BaseMode full_base(const Model& m) {
    switch (m.chain.base) {
        case BaseKind::Fixed: return BaseMode::None;
        case BaseKind::Planar: return BaseMode::SE2;
        case BaseKind::Spatial: return BaseMode::SE3;
    }
    return BaseMode::None;
}

// Bodies of the full robot are those with frame <= links and not a position level's own.
std::uint32_t robot_body_count(const Model& m) {
    std::uint32_t n = 0;
    for (std::size_t i = 0; i < m.bodies.size(); ++i)
        if (m.bodies.name[i].find('.') == std::string::npos) n = static_cast<std::uint32_t>(i + 1);
    return n;
}

}  // namespace

void add_keep_level(Model& m, const char* name, std::uint16_t links) {
    Level l;
    l.name = name;
    l.base = full_base(m);
    l.links = links;
    fill_level(m, l);
    l.body_begin = 0;
    const std::uint32_t robot = robot_body_count(m);
    l.body_end = 0;
    while (l.body_end < robot && m.bodies.frame[l.body_end] <= links) ++l.body_end;
    l.pair_begin = static_cast<std::uint32_t>(m.self_pairs.a.size());
    // Adjacency counts only frames that carry bodies: two links joined through bodiless links
    // (stacked joints, as in a spherical wrist) touch at their common joint by construction.
    std::vector<int> rank(m.chain.links() + 1, -1);
    int bodied = 0;
    for (std::uint32_t i = l.body_begin; i < l.body_end; ++i)
        if (rank[m.bodies.frame[i]] < 0) rank[m.bodies.frame[i]] = bodied++;
    if (m.chain.self_collision)
        for (std::uint32_t a = l.body_begin; a < l.body_end; ++a)
            for (std::uint32_t b = a + 1; b < l.body_end; ++b)
                if (std::abs(rank[m.bodies.frame[a]] - rank[m.bodies.frame[b]]) > 1) {
                    m.self_pairs.a.push_back(a);
                    m.self_pairs.b.push_back(b);
                }
    l.pair_end = static_cast<std::uint32_t>(m.self_pairs.a.size());
    m.levels.push_back(std::move(l));
}

void add_position_level(Model& m, const char* name, double radius) {
    Level l;
    l.name = name;
    l.base = m.chain.base == BaseKind::Planar ? BaseMode::R2 : BaseMode::R3;
    l.links = 0;
    fill_level(m, l);
    l.body_begin = static_cast<std::uint32_t>(m.bodies.size());
    add_body(m, 0, ShapeKind::Sphere, Pose{}, {}, radius,
             std::string(name) + (m.world == WorldKind::Plane ? ".disk" : ".sphere"));
    l.body_end = l.body_begin + 1;
    l.pair_begin = l.pair_end = static_cast<std::uint32_t>(m.self_pairs.a.size());
    m.levels.push_back(std::move(l));
}

void add_full_level(Model& m) {
    add_keep_level(m, m.robot_name.c_str(), static_cast<std::uint16_t>(m.chain.links()));
    m.levels.back().full = true;
    if (m.problem.sequences.empty()) {
        Sequence s;
        s.name = "QRRT_(" + std::to_string(m.levels.back().dimension) + ")";
        s.levels = {static_cast<std::uint16_t>(m.levels.size() - 1)};
        m.problem.sequences.push_back(s);
    }
}

void add_box(Model& m, Vec3 center, Vec3 size, double yaw) {
    Pose p;
    p.pos = center;
    p.rot = rot_z(yaw);
    m.obstacles.box_pose.push_back(p);
    m.obstacles.box_half.push_back(0.5 * size);
    m.obstacles.box_name.push_back(numbered("box", m.obstacles.box_pose.size()));
}

void add_sphere(Model& m, Vec3 center, double radius) {
    m.obstacles.sphere_center.push_back(center);
    m.obstacles.sphere_radius.push_back(radius);
    m.obstacles.sphere_name.push_back(numbered("sphere", m.obstacles.sphere_center.size()));
}

void add_capsule(Model& m, Vec3 a, Vec3 b, double radius) {
    m.obstacles.capsule_pose.push_back(capsule_pose(a, b));
    m.obstacles.capsule_half_length.push_back(0.5 * norm(b - a));
    m.obstacles.capsule_radius.push_back(radius);
    m.obstacles.capsule_name.push_back(numbered("capsule", m.obstacles.capsule_pose.size()));
}

Model planar_arm(int links, double length, double radius, double limit, const std::vector<int>& keep) {
    Model m;
    m.world = WorldKind::Plane;
    const double reach = links * length + 1;
    m.world_lower = {-reach, -reach, 0};
    m.world_upper = {reach, reach, 0};
    m.robot_name = "arm";
    m.chain.base = BaseKind::Fixed;
    for (int i = 0; i < links; ++i)
        add_link(m, JointKind::Revolute, {0, 0, 1}, -limit, limit, {length, 0, 0}, length, radius);
    for (int k : keep) add_keep_level(m, numbered("R", static_cast<std::size_t>(k)).c_str(), static_cast<std::uint16_t>(k));
    add_full_level(m);
    m.problem.start.assign(static_cast<std::size_t>(links), 0.0);
    m.problem.goal.assign(static_cast<std::size_t>(links), 0.0);
    return m;
}

Model planar_snake(int links, double length, const std::vector<int>& keep) {
    Model m;
    m.world = WorldKind::Plane;
    m.world_lower = {-4, -4, 0};
    m.world_upper = {4, 4, 0};
    m.robot_name = "snake";
    m.chain.base = BaseKind::Planar;
    m.chain.position_lower = m.world_lower;
    m.chain.position_upper = m.world_upper;
    add_body(m, 0, ShapeKind::Sphere, Pose{}, {}, 0.1, "base");
    m.chain.base_next.pos = {0.1, 0, 0};
    for (int i = 0; i < links; ++i)
        add_link(m, JointKind::Revolute, {0, 0, 1}, -kPi / 2, kPi / 2, {length, 0, 0}, length, 0.04);
    add_position_level(m, "R2", 0.1);
    add_keep_level(m, "SE2", 0);
    for (int k : keep) add_keep_level(m, numbered("SE2R", static_cast<std::size_t>(k)).c_str(), static_cast<std::uint16_t>(k));
    add_full_level(m);
    m.problem.start.assign(static_cast<std::size_t>(3 + links), 0.0);
    m.problem.goal.assign(static_cast<std::size_t>(3 + links), 0.0);
    return m;
}

Model spatial_snake(int links, double length, const std::vector<int>& keep) {
    Model m;
    m.world = WorldKind::Space;
    m.world_lower = {-3, -3, -3};
    m.world_upper = {3, 3, 3};
    m.robot_name = "snake3";
    m.chain.base = BaseKind::Spatial;
    m.chain.position_lower = m.world_lower;
    m.chain.position_upper = m.world_upper;
    add_body(m, 0, ShapeKind::Sphere, Pose{}, {}, 0.12, "base");
    m.chain.base_next.pos = {0.12, 0, 0};
    for (int i = 0; i < links; ++i)
        add_link(m, JointKind::Revolute, i % 2 ? Vec3{0, 1, 0} : Vec3{0, 0, 1}, -kPi / 2, kPi / 2,
                 {length, 0, 0}, length, 0.05);
    add_position_level(m, "R3", 0.12);
    add_keep_level(m, "SE3", 0);
    for (int k : keep) add_keep_level(m, numbered("SE3R", static_cast<std::size_t>(k)).c_str(), static_cast<std::uint16_t>(k));
    add_full_level(m);
    m.problem.start = {0, 0, 0, 0, 0, 0, 1};
    m.problem.start.resize(static_cast<std::size_t>(7 + links), 0.0);
    m.problem.goal = m.problem.start;
    return m;
}

Model spatial_arm7(const std::vector<int>& keep) {
    Model m;
    m.world = WorldKind::Space;
    m.world_lower = {-1.5, -1.5, -0.5};
    m.world_upper = {1.5, 1.5, 2};
    m.robot_name = "iiwa";
    m.chain.base = BaseKind::Fixed;
    add_body(m, 0, ShapeKind::Sphere, Pose{}, {}, 0.1, "base");
    m.chain.base_next.pos = {0, 0, 0.36};
    const double deg = kPi / 180;
    const double limits[7] = {170, 120, 170, 120, 170, 120, 175};
    const double lengths[7] = {0.0, 0.42, 0.0, 0.40, 0.0, 0.0, 0.126};
    const Vec3 axes[7] = {{0, 0, 1}, {0, 1, 0}, {0, 0, 1}, {0, 1, 0}, {0, 0, 1}, {0, 1, 0}, {0, 0, 1}};
    for (int i = 0; i < 7; ++i) {
        // Zero-length offsets stack joints at one point; give the link body a short stub.
        const double len = lengths[i] > 0 ? lengths[i] : 0.0;
        const Vec3 next{0, 0, len};
        Chain& c = m.chain;
        const auto index = static_cast<std::uint16_t>(c.links() + 1);
        c.joint_kind.push_back(JointKind::Revolute);
        c.joint_axis.push_back(axes[i]);
        c.joint_lower.push_back(-limits[i] * deg);
        c.joint_upper.push_back(limits[i] * deg);
        c.joint_coordinate.push_back(static_cast<std::int16_t>(i));
        Pose n;
        n.pos = next;
        c.next.push_back(n);
        c.link_name.push_back(numbered("a", index));
        if (len > 0)
            add_body(m, index, ShapeKind::Capsule, capsule_pose({0, 0, 0}, next), {len / 2, 0, 0}, 0.06,
                     c.link_name.back());
    }
    for (int k : keep) add_keep_level(m, numbered("R", static_cast<std::size_t>(k)).c_str(), static_cast<std::uint16_t>(k));
    add_full_level(m);
    m.problem.start.assign(7, 0.0);
    m.problem.goal.assign(7, 0.0);
    return m;
}

// Collision-test helpers (col).

// Uniform random rotation (a normalised Gaussian quaternion).
Mat3 random_rotation(std::mt19937_64& rng) {
    std::normal_distribution<double> n;
    const Quat q{n(rng), n(rng), n(rng), n(rng)};
    const double l = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
    return to_matrix({q.x / l, q.y / l, q.z / l, q.w / l});
}

void random_config(const Level& l, std::mt19937_64& rng, double* q) {
    for (std::size_t i = 0; i < l.stride; ++i)
        q[i] = std::uniform_real_distribution<double>(l.lower[i], l.upper[i])(rng);
    if (l.base == BaseMode::SE3) {
        std::normal_distribution<double> n;
        double s = 0;
        for (int i = 3; i < 7; ++i) {
            q[i] = n(rng);
            s += q[i] * q[i];
        }
        for (int i = 3; i < 7; ++i) q[i] /= std::sqrt(s);
    }
}

void scatter_obstacles(Model& m, int count, double size, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    const bool plane = m.world == WorldKind::Plane;
    std::uniform_real_distribution<double> x(m.world_lower.x, m.world_upper.x), y(m.world_lower.y, m.world_upper.y),
        z(m.world_lower.z, m.world_upper.z), s(0.3 * size, size), yaw(-std::numbers::pi, std::numbers::pi);
    const auto point = [&] { return Vec3{x(rng), y(rng), plane ? 0.0 : z(rng)}; };
    for (int k = 0; k < count; ++k) {
        const Vec3 c = point();
        if (plane) {
            add_box(m, c, {2 * s(rng), 2 * s(rng), 1}, yaw(rng));
        } else {
            add_box(m, c, {2 * s(rng), 2 * s(rng), 2 * s(rng)});
            m.obstacles.box_pose.back().rot = random_rotation(rng);
        }
        add_sphere(m, point(), s(rng));
        const Vec3 a = point();
        const Mat3 r = plane ? rot_z(yaw(rng)) : random_rotation(rng);
        const Vec3 d = (2 * s(rng)) * column(r, 0);
        // Every eighth capsule is a bare segment.
        add_capsule(m, a - d, a + d, k % 8 == 0 ? 0.0 : 0.5 * s(rng));
    }
}

void boxify_links(Model& m) {
    for (std::size_t i = 0; i < m.bodies.size(); ++i)
        if (m.bodies.kind[i] == ShapeKind::Capsule && i % 2 == 0) {
            m.bodies.kind[i] = ShapeKind::Box;
            const double r = m.bodies.radius[i];
            m.bodies.half[i] = {m.bodies.half[i].x + r, r, m.world == WorldKind::Plane ? 0.5 : r};
            m.bodies.radius[i] = 0;
            if (m.world == WorldKind::Plane) {
                // Keep the box's local z on the world z axis (the toy capsule frames need not).
                const Vec3 x = column(m.bodies.local[i].rot, 0);
                m.bodies.local[i].rot = rot_z(std::atan2(x.y, x.x));
            }
        }
}


std::vector<NamedModel> collision_scenes() {
    constexpr double kPi = std::numbers::pi;
    std::vector<NamedModel> r;
    r.push_back({"planar_arm8", planar_arm(8, 0.25, 0.03, kPi * 0.5, {2, 4})});
    scatter_obstacles(r.back().model, 45, 0.025, 1);
    r.push_back({"planar_snake", planar_snake(6, 0.3, {3})});
    scatter_obstacles(r.back().model, 80, 0.05, 2);
    r.push_back({"planar_box_snake", planar_snake(6, 0.3, {3})});
    boxify_links(r.back().model);
    scatter_obstacles(r.back().model, 80, 0.05, 3);
    r.push_back({"spatial_snake", spatial_snake(6, 0.3, {2})});
    scatter_obstacles(r.back().model, 100, 0.25, 4);
    r.push_back({"spatial_box_snake", spatial_snake(6, 0.3, {2})});
    boxify_links(r.back().model);
    scatter_obstacles(r.back().model, 100, 0.25, 5);
    r.push_back({"spatial_arm7", spatial_arm7({4})});
    scatter_obstacles(r.back().model, 60, 0.15, 6);
    return r;
}

Model arm_with_wall() {
    Model m = planar_arm(4, 0.5, 0.03, 2.6, {1, 2});
    add_box(m, {1.2, 0.9, 0}, {0.5, 0.5, 1});
    m.problem.start = {0, 0, 0, 0};
    m.problem.goal = {1.4, 0, 0, 0};
    m.problem.settings.time_limit = 30;
    return m;
}

}  // namespace qs::toy
