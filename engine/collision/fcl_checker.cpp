#include "engine/collision/fcl_checker.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <fcl/narrowphase/collision_object.h>

#include <cassert>
#include <vector>

#include "engine/core/kinematics.hpp"

namespace qs {

// GST_LIBCCD, with the GJK tolerance lowered from FCL's 1e-6 to 1e-9. The differential test
// (tests/test_differential.cpp, "capsule-box pairs") compares 180,000 random capsule-box pairs at
// scales 0.01, 1 and 50 with the exact native test. At the default tolerance (first run, centres
// within 2x the scale) GST_INDEP missed 65 shallow penetrations, some 10% of the shape size deep
// at centimetre scale, and GST_LIBCCD 2 (depth below 1e-6 m). At 1e-9 GST_LIBCCD agrees on every
// pair and GST_INDEP still misses a few (7 in the current test). Capsule-box is the pair FCL
// sends through GJK (issues #589, #568, #31), so it decides; on the robot scenes both agree.
const FclSolver FclChecker::default_solver = FclSolver::Libccd;

namespace {

// FCL capsules lie along their local z axis, ours along local x: append a rotation taking z to x.
Pose fcl_frame(ShapeKind kind, const Pose& p) {
    if (kind != ShapeKind::Capsule) return p;
    const double* m = p.rot.m;
    // Columns of the new frame: -z_ours, y_ours, x_ours.
    Pose q = p;
    q.rot = {{-m[2], m[1], m[0], -m[5], m[4], m[3], -m[8], m[7], m[6]}};
    return q;
}

fcl::Transform3d to_fcl(const Pose& p) {
    fcl::Transform3d t = fcl::Transform3d::Identity();
    fcl::Matrix3d r;
    r << p.rot.m[0], p.rot.m[1], p.rot.m[2], p.rot.m[3], p.rot.m[4], p.rot.m[5], p.rot.m[6], p.rot.m[7],
        p.rot.m[8];
    t.linear() = r;
    t.translation() = fcl::Vector3d(p.pos.x, p.pos.y, p.pos.z);
    return t;
}

std::shared_ptr<fcl::CollisionGeometryd> geometry(ShapeKind kind, Vec3 half, double radius) {
    switch (kind) {
        case ShapeKind::Box: return std::make_shared<fcl::Boxd>(2 * half.x, 2 * half.y, 2 * half.z);
        case ShapeKind::Sphere: return std::make_shared<fcl::Sphered>(radius);
        // Radius 0 (a bare segment) needs no special case: FCL's capsule routines and GJK support
        // handle it, and the differential test's segments agree with the native checker.
        case ShapeKind::Capsule: return std::make_shared<fcl::Capsuled>(radius, 2 * half.x);
    }
    return nullptr;
}

}  // namespace

struct FclChecker::Impl {
    std::vector<std::unique_ptr<fcl::CollisionObjectd>> obstacles;  // Contact numbering
    fcl::DynamicAABBTreeCollisionManagerd manager;
    std::vector<std::unique_ptr<fcl::CollisionObjectd>> bodies;     // by body number
    std::vector<Pose> frames;
    std::vector<LinkStep> steps;
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    fcl::DistanceRequestd distance_request;
    double nearest = INFINITY;  // distance(): the smallest distance so far

    // Broad-phase callback state.
    const fcl::CollisionObjectd* body = nullptr;
    const fcl::CollisionObjectd* hit = nullptr;

    Impl(const Model& m, FclSolver solver) {
        request.num_max_contacts = 1;
        request.enable_contact = false;
        request.gjk_tolerance = 1e-9;  // see default_solver
        request.gjk_solver_type = solver == FclSolver::Libccd ? fcl::GST_LIBCCD : fcl::GST_INDEP;
        distance_request.gjk_solver_type = request.gjk_solver_type;
        distance_request.distance_tolerance = 1e-9;
        const Obstacles& o = m.obstacles;
        const auto add = [&](ShapeKind kind, const Pose& p, Vec3 half, double radius) {
            auto obj = std::make_unique<fcl::CollisionObjectd>(geometry(kind, half, radius), to_fcl(fcl_frame(kind, p)));
            obj->computeAABB();
            obstacles.push_back(std::move(obj));
        };
        for (std::size_t i = 0; i < o.box_pose.size(); ++i) add(ShapeKind::Box, o.box_pose[i], o.box_half[i], 0);
        for (std::size_t i = 0; i < o.sphere_center.size(); ++i) {
            Pose p;
            p.pos = o.sphere_center[i];
            add(ShapeKind::Sphere, p, {}, o.sphere_radius[i]);
        }
        for (std::size_t i = 0; i < o.capsule_pose.size(); ++i)
            add(ShapeKind::Capsule, o.capsule_pose[i], {o.capsule_half_length[i], 0, 0}, o.capsule_radius[i]);
        std::vector<fcl::CollisionObjectd*> raw;
        for (auto& p : obstacles) raw.push_back(p.get());
        manager.registerObjects(raw);
        manager.setup();
        const Bodies& b = m.bodies;
        for (std::size_t i = 0; i < b.size(); ++i)
            bodies.push_back(std::make_unique<fcl::CollisionObjectd>(geometry(b.kind[i], b.half[i], b.radius[i])));
        frames.resize(m.chain.links() + 1);
        steps = link_steps(m.chain);
    }

    static bool callback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data) {
        auto* self = static_cast<Impl*>(data);
        self->result.clear();
        fcl::collide(o1, o2, self->request, self->result);
        if (!self->result.isCollision()) return false;
        self->hit = o1 == self->body ? o2 : o1;
        return true;
    }

    static bool distance_callback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data, double& best) {
        auto* self = static_cast<Impl*>(data);
        fcl::DistanceResultd res;
        fcl::distance(o1, o2, self->distance_request, res);
        if (res.min_distance < best) best = res.min_distance;
        self->nearest = std::min(self->nearest, std::max(0.0, res.min_distance));
        return best <= 0;  // contact: nothing is nearer
    }

    double distance(const Model& m, const Level& level, const double* q) {
        place(m, level, q);
        nearest = INFINITY;
        for (std::uint32_t i = level.body_begin; i < level.body_end && nearest > 0; ++i)
            manager.distance(bodies[i].get(), this, &Impl::distance_callback);
        const SelfPairs& p = m.self_pairs;
        for (std::uint32_t k = level.pair_begin; k < level.pair_end && nearest > 0; ++k) {
            fcl::DistanceResultd res;
            fcl::distance(bodies[p.a[k]].get(), bodies[p.b[k]].get(), distance_request, res);
            nearest = std::min(nearest, std::max(0.0, res.min_distance));
        }
        return nearest;
    }

    void place(const Model& m, const Level& level, const double* q) {
        frames[0] = base_frame(m.chain, level, q);
        const double* joints = q + joint_offset(level.base);
        for (std::size_t j = 1; j <= level.links; ++j) next_frame(steps[j - 1], frames[j - 1], joints, frames[j]);
        const Bodies& b = m.bodies;
        for (std::uint32_t i = level.body_begin; i < level.body_end; ++i) {
            fcl::CollisionObjectd& obj = *bodies[i];
            obj.setTransform(to_fcl(fcl_frame(b.kind[i], frames[b.frame[i]] * b.local[i])));
            obj.computeAABB();
        }
    }

    bool collide(const Model& m, const Level& level, const double* q, Contact* contact) {
        place(m, level, q);
        for (std::uint32_t i = level.body_begin; i < level.body_end; ++i) {
            body = bodies[i].get();
            hit = nullptr;
            manager.collide(bodies[i].get(), this, &Impl::callback);
            if (hit) {
                if (contact) {
                    std::uint32_t k = 0;
                    while (obstacles[k].get() != hit) ++k;
                    *contact = {false, i, k};
                }
                return true;
            }
        }
        const SelfPairs& p = m.self_pairs;
        for (std::uint32_t k = level.pair_begin; k < level.pair_end; ++k) {
            result.clear();
            fcl::collide(bodies[p.a[k]].get(), bodies[p.b[k]].get(), request, result);
            if (result.isCollision()) {
                if (contact) *contact = {true, p.a[k], p.b[k]};
                return true;
            }
        }
        return false;
    }
};

FclChecker::FclChecker(const Model& model, FclSolver solver)
    : model_(&model), impl_(std::make_unique<Impl>(model, solver)) {}
FclChecker::~FclChecker() = default;
FclChecker::FclChecker(FclChecker&&) noexcept = default;
FclChecker& FclChecker::operator=(FclChecker&&) noexcept = default;

std::int64_t FclChecker::first_collision(std::size_t level, std::span<const double> configs) {
    const Level& l = model_->levels[level];
    const std::size_t stride = l.stride;
    const std::size_t count = stride ? configs.size() / stride : 1;
    for (std::size_t c = 0; c < count; ++c) {
        ++checks_;
        if (impl_->collide(*model_, l, configs.data() + c * stride, nullptr)) return static_cast<std::int64_t>(c);
    }
    return -1;
}

std::size_t FclChecker::collisions(std::size_t level, std::span<const double> configs,
                                  std::span<std::uint8_t> in_collision) {
    const Level& l = model_->levels[level];
    const std::size_t stride = l.stride;
    const std::size_t count = stride ? configs.size() / stride : 1;
    assert(in_collision.size() >= count);
    std::size_t hits = 0;
    for (std::size_t c = 0; c < count; ++c) {
        ++checks_;
        const bool hit = impl_->collide(*model_, l, configs.data() + c * stride, nullptr);
        in_collision[c] = hit ? 1 : 0;
        hits += hit ? 1 : 0;
    }
    return hits;
}

double FclChecker::distance(std::size_t level, const double* q) {
    ++checks_;
    return impl_->distance(*model_, model_->levels[level], q);
}

std::optional<Contact> FclChecker::find_contact(std::size_t level, const double* q) {
    ++checks_;
    Contact c;
    if (impl_->collide(*model_, model_->levels[level], q, &c)) return c;
    return std::nullopt;
}

}  // namespace qs
