// The independent re-check (problem_check.hpp): Eigen kinematics and FCL primitives built from a
// GenProblem, nothing from the compiled model.
#include "tests/support/problem_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

namespace qs::gen {

namespace {

constexpr double kPi = 3.14159265358979323846;
using Tf = Eigen::Isometry3d;
using Geom = std::shared_ptr<fcl::CollisionGeometryd>;

double wrap(double a) {
    a = std::fmod(a + kPi, 2 * kPi);
    if (a < 0) a += 2 * kPi;
    return a - kPi;
}

Eigen::Vector3d ev(const V3& v) { return {v[0], v[1], v[2]}; }

// Roll about x, pitch about y, yaw about z, in fixed axes (the docs).
Eigen::Matrix3d rpy(const V3& a) {
    return (Eigen::AngleAxisd(a[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(a[1], Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(a[0], Eigen::Vector3d::UnitX()))
        .toRotationMatrix();
}

Tf offset(const GenOffset& o) {
    Tf t = Tf::Identity();
    if (!o.given) return t;
    t.translation() = ev(o.t);
    if (o.has_rot) t.linear() = rpy(o.rpy);
    return t;
}

// A shape as FCL geometry in its frame, its local placement and a bounding sphere (local centre, radius).
struct Body {
    Geom geom;
    Tf local = Tf::Identity();
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    double radius = 0;
    int frame = 0, rank = -1;
    Tf world = Tf::Identity();
    Eigen::Vector3d world_centre = Eigen::Vector3d::Zero();
};

Body make_body(const GenShape& s, bool space) {
    Body b;
    switch (s.kind) {
        case Shape::Box: {
            const double sz = space ? s.size[2] : 1.0;  // planar boxes: z half extent 0.5
            b.geom = std::make_shared<fcl::Boxd>(s.size[0], s.size[1], sz);
            b.local.translation() = ev(s.at);
            if (s.has_rot) b.local.linear() = rpy(s.rpy);
            b.centre = ev(s.at);
            b.radius = 0.5 * std::sqrt(s.size[0] * s.size[0] + s.size[1] * s.size[1] + sz * sz);
            break;
        }
        case Shape::Sphere:
            b.geom = std::make_shared<fcl::Sphered>(s.radius);
            b.local.translation() = ev(s.at);
            b.centre = ev(s.at);
            b.radius = s.radius;
            break;
        case Shape::Capsule: {
            const Eigen::Vector3d a = ev(s.from), c = ev(s.to), d = c - a;
            const double len = d.norm();
            b.centre = 0.5 * (a + c);
            b.radius = 0.5 * len + s.radius;
            b.local.translation() = b.centre;
            if (len < 1e-12) {
                b.geom = std::make_shared<fcl::Sphered>(s.radius);
            } else {
                // FCL's capsule lies along its local z.
                b.geom = std::make_shared<fcl::Capsuled>(s.radius, len);
                b.local.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d / len).toRotationMatrix();
            }
            break;
        }
    }
    return b;
}

}  // namespace

struct ProblemChecker::Impl {
    const GenProblem* p = nullptr;
    std::vector<Body> bodies, obstacles;
    std::vector<std::pair<int, int>> self_pairs;
    std::vector<Tf> next;          // next_0 (the base's) .. next_n
    std::vector<Eigen::Vector3d> axis;
    std::vector<double> lever;     // lever[i]: how far a point of frames >= i lies from frame i's origin
    std::vector<Tf> frames;
    std::size_t base_stride = 0, stride = 0;
    double diagonal = 1;
    bool wrap_full = false;

    // Whether joint j moves the short way round: continuous, or (diagnosis) a full-turn revolute.
    bool wraps(const GenJoint& j) const {
        if (j.kind == Joint::Continuous) return true;
        return wrap_full && j.kind == Joint::Revolute && j.upper - j.lower >= 2 * kPi - 1e-12 && j.lower <= -kPi + 1e-12;
    }

    explicit Impl(const GenProblem& problem) : p(&problem) {
        const bool sp = problem.space;
        const std::size_t n = problem.links.size();
        for (const GenShape& s : problem.base.bodies) bodies.push_back(make_body(s, sp)), bodies.back().frame = 0;
        next.push_back(offset(problem.base.next));
        axis.push_back(Eigen::Vector3d::UnitZ());
        for (std::size_t j = 0; j < n; ++j) {
            const GenLink& l = problem.links[j];
            for (const GenShape& s : l.bodies) bodies.push_back(make_body(s, sp)), bodies.back().frame = static_cast<int>(j + 1);
            next.push_back(offset(l.next));
            axis.push_back(ev(l.joint.axis).normalized());
        }
        for (const GenShape& s : problem.obstacles) {
            Body o = make_body(s, sp);
            o.world = o.local;
            o.world_centre = o.centre;
            obstacles.push_back(o);
        }
        // Adjacency counts only frames that carry bodies (the docs): ranks of those frames.
        std::vector<int> rank(n + 1, -1);
        int r = 0;
        for (const Body& b : bodies)
            if (rank[static_cast<std::size_t>(b.frame)] < 0) rank[static_cast<std::size_t>(b.frame)] = r++;
        for (Body& b : bodies) b.rank = rank[static_cast<std::size_t>(b.frame)];
        if (problem.self_collision)
            for (std::size_t a = 0; a < bodies.size(); ++a)
                for (std::size_t c = a + 1; c < bodies.size(); ++c)
                    if (std::abs(bodies[a].rank - bodies[c].rank) >= 2) self_pairs.emplace_back(static_cast<int>(a), static_cast<int>(c));
        // Levers: reach of each frame's bodies, then along the chain's offsets.
        std::vector<double> reach(n + 1, 0.0);
        for (const Body& b : bodies) reach[static_cast<std::size_t>(b.frame)] = std::max(reach[static_cast<std::size_t>(b.frame)], b.centre.norm() + b.radius);
        lever.assign(n + 1, 0.0);
        for (std::size_t i = 0; i <= n; ++i) {
            double along = 0;
            for (std::size_t j = i; j <= n; ++j) {
                lever[i] = std::max(lever[i], along + reach[j]);
                along += next[j].translation().norm();
            }
        }
        base_stride = problem.base.kind == Base::Fixed ? 0 : problem.base.kind == Base::Planar ? 3 : 7;
        stride = base_stride + static_cast<std::size_t>(problem.movable());
        diagonal = (ev(problem.world_upper) - ev(problem.world_lower)).norm();
        frames.resize(n + 1);
    }

    void fk(const double* q) {
        const GenBase& b = p->base;
        Tf t = Tf::Identity();
        if (b.kind == Base::Fixed) {
            t.translation() = ev(b.at);
            if (b.has_rot) t.linear() = rpy(b.rpy);
        } else if (b.kind == Base::Planar) {
            t.translation() = Eigen::Vector3d(q[0], q[1], 0);
            t.linear() = Eigen::AngleAxisd(q[2], Eigen::Vector3d::UnitZ()).toRotationMatrix();
        } else {
            t.translation() = Eigen::Vector3d(q[0], q[1], q[2]);
            t.linear() = Eigen::Quaterniond(q[6], q[3], q[4], q[5]).normalized().toRotationMatrix();
        }
        frames[0] = t;
        std::size_t c = base_stride;
        for (std::size_t j = 0; j < p->links.size(); ++j) {
            const GenJoint& jt = p->links[j].joint;
            const double angle = jt.kind == Joint::Fixed ? 0.0 : q[c++];
            Tf r = Tf::Identity();
            r.linear() = Eigen::AngleAxisd(angle, axis[j + 1]).toRotationMatrix();
            frames[j + 1] = frames[j] * next[j] * r;
        }
        for (Body& body : bodies) {
            body.world = frames[static_cast<std::size_t>(body.frame)] * body.local;
            body.world_centre = frames[static_cast<std::size_t>(body.frame)] * body.centre;
        }
    }

    // Lower bound on the pair's clearance; negative when FCL finds them in contact.
    static double pair_bound(const Body& a, const Body& b, bool exact) {
        const double gap = (a.world_centre - b.world_centre).norm() - a.radius - b.radius;
        if (gap > 0 && !exact) return gap;
        fcl::CollisionRequestd creq;
        fcl::CollisionResultd cres;
        fcl::collide(a.geom.get(), fcl::Transform3d(a.world.matrix()), b.geom.get(), fcl::Transform3d(b.world.matrix()), creq, cres);
        if (cres.isCollision()) return -1;
        fcl::DistanceRequestd dreq;
        fcl::DistanceResultd dres;
        fcl::distance(a.geom.get(), fcl::Transform3d(a.world.matrix()), b.geom.get(), fcl::Transform3d(b.world.matrix()), dreq, dres);
        // FCL's GJK distance is a step hint only: halved, and never above the sphere bound's
        // complement's own guarantee is needed, since every visited state is tested exactly.
        return std::max(0.0, exact ? dres.min_distance : 0.5 * dres.min_distance);
    }

    // The smallest bound over every checked pair; `what` names the first colliding pair.
    double bound(std::string* what, bool exact) {
        double lb = 1e300;
        for (const Body& b : bodies)
            for (std::size_t o = 0; o < obstacles.size(); ++o) {
                const double d = pair_bound(b, obstacles[o], exact);
                if (d < 0) {
                    if (what) *what = "body on frame " + std::to_string(b.frame) + " hits obstacle o" + std::to_string(o);
                    return d;
                }
                lb = std::min(lb, d);
            }
        for (const auto& [i, j] : self_pairs) {
            const double d = pair_bound(bodies[static_cast<std::size_t>(i)], bodies[static_cast<std::size_t>(j)], exact);
            if (d < 0) {
                if (what)
                    *what = "self collision between bodies on frames " + std::to_string(bodies[static_cast<std::size_t>(i)].frame) + " and " +
                            std::to_string(bodies[static_cast<std::size_t>(j)].frame);
                return d;
            }
            lb = std::min(lb, d);
        }
        return lb;
    }

    std::string limits(const double* q) const {
        const GenBase& b = p->base;
        char buf[160];
        if (b.kind != Base::Fixed) {
            for (int a = 0; a < (p->space ? 3 : 2); ++a) {
                const auto i = static_cast<std::size_t>(a);
                if (!(q[i] >= b.lower[i] - 1e-9 && q[i] <= b.upper[i] + 1e-9)) {
                    std::snprintf(buf, sizeof buf, "base coordinate %d = %.17g outside [%.17g, %.17g]", a, q[i], b.lower[i], b.upper[i]);
                    return buf;
                }
            }
            if (p->space) {
                const double nq = std::sqrt(q[3] * q[3] + q[4] * q[4] + q[5] * q[5] + q[6] * q[6]);
                if (!(std::abs(nq - 1) < 1e-6)) return "quaternion of norm " + std::to_string(nq);
            }
        }
        std::size_t c = base_stride;
        for (const GenLink& l : p->links) {
            if (l.joint.kind == Joint::Fixed) continue;
            const double v = q[c++];
            if (!std::isfinite(v)) return "joint " + l.name + " not finite";
            if (l.joint.kind == Joint::Revolute && !(v >= l.joint.lower - 1e-9 && v <= l.joint.upper + 1e-9)) {
                std::snprintf(buf, sizeof buf, "joint %s = %.17g outside its limits [%.17g, %.17g]", l.name.c_str(), v, l.joint.lower, l.joint.upper);
                return buf;
            }
        }
        return {};
    }

    // The planner's interpolation, as the docs and engine/core/space.hpp describe it.
    void interpolate(const double* a, const double* b, double t, double* out) const {
        std::size_t c = 0;
        if (p->base.kind == Base::Planar) {
            out[0] = a[0] + t * (b[0] - a[0]);
            out[1] = a[1] + t * (b[1] - a[1]);
            out[2] = wrap(a[2] + t * wrap(b[2] - a[2]));
            c = 3;
        } else if (p->base.kind == Base::Spatial) {
            for (int i = 0; i < 3; ++i) out[i] = a[i] + t * (b[i] - a[i]);
            const Eigen::Quaterniond qa(a[6], a[3], a[4], a[5]), qb(b[6], b[3], b[4], b[5]);
            const Eigen::Quaterniond s = qa.slerp(t, qb);
            out[3] = s.x(), out[4] = s.y(), out[5] = s.z(), out[6] = s.w();
            c = 7;
        }
        for (const GenLink& l : p->links) {
            if (l.joint.kind == Joint::Fixed) continue;
            out[c] = wraps(l.joint) ? wrap(a[c] + t * wrap(b[c] - a[c])) : a[c] + t * (b[c] - a[c]);
            ++c;
        }
    }

    // A bound on how far any body point moves per unit of t along a -> b.
    double speed(const double* a, const double* b) const {
        double v = 0;
        std::size_t c = 0;
        if (p->base.kind == Base::Planar) {
            v += std::hypot(b[0] - a[0], b[1] - a[1]) + std::abs(wrap(b[2] - a[2])) * lever[0];
            c = 3;
        } else if (p->base.kind == Base::Spatial) {
            const double d = std::min(1.0, std::abs(a[3] * b[3] + a[4] * b[4] + a[5] * b[5] + a[6] * b[6]));
            v += std::hypot(b[0] - a[0], b[1] - a[1], b[2] - a[2]) + 2 * std::acos(d) * lever[0];
            c = 7;
        }
        for (std::size_t j = 0; j < p->links.size(); ++j) {
            const GenLink& l = p->links[j];
            if (l.joint.kind == Joint::Fixed) continue;
            const double dq = wraps(l.joint) ? wrap(b[c] - a[c]) : b[c] - a[c];
            v += std::abs(dq) * lever[j + 1];
            ++c;
        }
        return v;
    }
};

ProblemChecker::ProblemChecker(const GenProblem& p) : impl_(std::make_unique<Impl>(p)) {}
ProblemChecker::~ProblemChecker() = default;

std::size_t ProblemChecker::stride() const { return impl_->stride; }
void ProblemChecker::wrap_full_turns(bool on) { impl_->wrap_full = on; }

std::vector<double> ProblemChecker::storage(const std::vector<double>& w) const {
    const GenProblem& p = *impl_->p;
    std::vector<double> q;
    std::size_t c = 0;
    if (p.base.kind == Base::Planar) {
        q = {w[0], w[1], wrap(w[2])};
        c = 3;
    } else if (p.base.kind == Base::Spatial) {
        const Eigen::Quaterniond r(rpy({w[3], w[4], w[5]}));
        q = {w[0], w[1], w[2], r.x(), r.y(), r.z(), r.w()};
        c = 6;
    }
    for (const GenLink& l : p.links) {
        if (l.joint.kind == Joint::Fixed) continue;
        q.push_back(l.joint.kind == Joint::Continuous ? wrap(w[c]) : w[c]);
        ++c;
    }
    return q;
}

std::string ProblemChecker::check_state(const double* q) {
    ++states_;
    if (std::string l = impl_->limits(q); !l.empty()) return l;
    impl_->fk(q);
    std::string what;
    if (impl_->bound(&what, false) < 0) return what;
    return {};
}

double ProblemChecker::clearance(const double* q) {
    impl_->fk(q);
    return impl_->bound(nullptr, true);
}

bool ProblemChecker::same(const double* a, const double* b, double tol) const {
    const GenProblem& p = *impl_->p;
    std::size_t c = 0;
    if (p.base.kind == Base::Planar) {
        if (std::abs(a[0] - b[0]) > tol || std::abs(a[1] - b[1]) > tol || std::abs(wrap(a[2] - b[2])) > tol) return false;
        c = 3;
    } else if (p.base.kind == Base::Spatial) {
        for (int i = 0; i < 3; ++i)
            if (std::abs(a[i] - b[i]) > tol) return false;
        const double d = std::abs(a[3] * b[3] + a[4] * b[4] + a[5] * b[5] + a[6] * b[6]);
        if (1 - d > tol * tol + 1e-15) return false;
        c = 7;
    }
    for (const GenLink& l : p.links) {
        if (l.joint.kind == Joint::Fixed) continue;
        const double d = l.joint.kind == Joint::Continuous ? wrap(a[c] - b[c]) : a[c] - b[c];
        if (std::abs(d) > tol) return false;
        ++c;
    }
    return true;
}

std::string ProblemChecker::check_path(const std::vector<double>& path, const std::vector<double>& start,
                                       const std::vector<double>& goal) {
    const std::size_t s = impl_->stride;
    if (s == 0 || path.size() % s != 0 || path.empty()) return "the path is empty or not a whole number of states";
    const std::size_t n = path.size() / s;
    if (!same(path.data(), start.data())) return "the path does not start at the start";
    if (!same(path.data() + (n - 1) * s, goal.data())) return "the path does not end at the goal";
    std::vector<double> q(s);
    const double floor = kDenseStep * impl_->diagonal;
    for (std::size_t k = 0; k + 1 < n || k == 0; ++k) {
        const double* a = path.data() + k * s;
        const double* b = k + 1 < n ? a + s : a;
        const double v = impl_->speed(a, b);
        const double min_dt = v > 0 ? floor / v : 1.0;
        if (v > 0 && 1.0 / min_dt > 5e7) return "segment " + std::to_string(k) + " too long to check";
        for (double t = 0;;) {
            impl_->interpolate(a, b, t, q.data());
            ++states_;
            if (std::string l = impl_->limits(q.data()); !l.empty()) return "segment " + std::to_string(k) + " at t=" + std::to_string(t) + ": " + l;
            impl_->fk(q.data());
            std::string what;
            const double lb = impl_->bound(&what, false);
            if (lb < 0) {
                char buf[96];
                std::snprintf(buf, sizeof buf, "segment %zu of %zu at t=%.9f: ", k, n - 1, t);
                return buf + what;
            }
            if (t >= 1) break;
            // Relative motion of two bodies is at most twice any point's.
            t = std::min(1.0, t + std::max(v > 0 ? lb / (2 * v) : 1.0, min_dt));
        }
    }
    return {};
}

}  // namespace qs::gen
