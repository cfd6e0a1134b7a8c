#include "engine/collision/clearance.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "engine/collision/shape_distance.hpp"
#include "engine/core/kinematics.hpp"

namespace qs {

NativeClearance::NativeClearance(const Model& model) : model_(&model) {
    const Obstacles& o = model.obstacles;
    for (std::size_t i = 0; i < o.box_pose.size(); ++i) {
        obstacles_.push_back(np::make_shape(ShapeKind::Box, o.box_pose[i], o.box_half[i], 0));
        obstacle_name_.push_back("box " + o.box_name[i]);
    }
    for (std::size_t i = 0; i < o.sphere_center.size(); ++i) {
        obstacles_.push_back(np::make_shape(ShapeKind::Sphere, Pose{Mat3{}, o.sphere_center[i]}, {}, o.sphere_radius[i]));
        obstacle_name_.push_back("sphere " + o.sphere_name[i]);
    }
    for (std::size_t i = 0; i < o.capsule_pose.size(); ++i) {
        obstacles_.push_back(np::make_shape(ShapeKind::Capsule, o.capsule_pose[i], {o.capsule_half_length[i], 0, 0},
                                            o.capsule_radius[i]));
        obstacle_name_.push_back("capsule " + o.capsule_name[i]);
    }
    for (const np::Shape& s : obstacles_) obstacle_radius_.push_back(np::bounding_radius(s));
    double scale = 1;
    for (const Vec3 v : {model.world_lower, model.world_upper})
        scale = std::max({scale, std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)});
    squared_ = 1e-12 * scale * scale;
    linear_ = 1e-12 * scale;
    std::size_t links = 0, bodies = 0;
    for (const Level& l : model.levels) {
        links = std::max<std::size_t>(links, l.links);
        bodies = std::max<std::size_t>(bodies, l.body_end - l.body_begin);
    }
    frames_.resize(links + 1);
    poses_.resize(bodies);
    bodies_.resize(bodies);
    body_radius_.resize(bodies);
}

void NativeClearance::place(std::size_t level, const double* q) {
    const Level& l = model_->levels[level];
    const Bodies& b = model_->bodies;
    body_poses(*model_, l, q, frames_.data(), poses_.data());
    for (std::uint32_t i = l.body_begin; i < l.body_end; ++i) {
        const std::size_t k = i - l.body_begin;
        bodies_[k] = np::make_shape(b.kind[i], poses_[k], b.half[i], b.radius[i]);
        body_radius_[k] = np::bounding_radius(bodies_[k]);
    }
    ++states_;
}

double NativeClearance::lower(const np::Shape& a, const np::Shape& b, double above) {
    ++exact_;
    // Past `above` nothing needs to be exact: the caller keeps min(above, this).
    const double reach = above + np::core_radius(a) + np::core_radius(b) + linear_;
    const np::CoreDistance d = np::core_distance(a, b, std::isfinite(reach) ? reach * reach + squared_ : INFINITY);
    return std::max(0.0, std::sqrt(std::max(0.0, d.squared - squared_)) - d.radii - linear_);
}

double NativeClearance::quick(std::size_t k, std::size_t o) const {
    const np::Shape& s = bodies_[k];
    const np::Shape& b = obstacles_[o];
    if (b.kind == ShapeKind::Box) return std::sqrt(np::point_box_sq(s.pose.pos, b.pose, b.half)) - body_radius_[k] - linear_;
    return norm(s.pose.pos - b.pose.pos) - body_radius_[k] - obstacle_radius_[o] - linear_;
}

double NativeClearance::pair_ball(std::size_t i, std::size_t j) const {
    return norm(bodies_[i].pose.pos - bodies_[j].pose.pos) - body_radius_[i] - body_radius_[j] - linear_;
}

bool NativeClearance::settled(std::size_t k, std::size_t o, double best) const {
    // quick(k, o) >= best, without the square root: both sides are non-negative once the radii
    // and the allowance are added to best.
    const double r = best + body_radius_[k] + linear_ + (obstacles_[o].kind == ShapeKind::Box ? 0.0 : obstacle_radius_[o]);
    if (!(r > 0)) return r <= 0;  // (NaN: not settled)
    const np::Shape& s = bodies_[k];
    const np::Shape& b = obstacles_[o];
    const double d2 = b.kind == ShapeKind::Box ? np::point_box_sq(s.pose.pos, b.pose, b.half)
                                               : dot(s.pose.pos - b.pose.pos, s.pose.pos - b.pose.pos);
    return d2 >= r * r;
}

void NativeClearance::prepare(std::size_t level, const double* a, std::span<const double> reach,
                              std::span<const double> pair_reach) {
    const Level& l = model_->levels[level];
    const std::size_t n = l.body_end - l.body_begin, pairs = l.pair_end - l.pair_begin;
    assert(reach.size() >= n && pair_reach.size() >= pairs);
    place(level, a);
    --states_;  // not a measured state
    candidate_.clear();
    begin_.assign(1, 0);
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t first = candidate_.size();
        for (std::size_t o = 0; o < obstacles_.size(); ++o) {
            const double d = quick(k, o);
            if (!(d < reach[k])) continue;
            // Insertion by distance at a: near obstacles first lower the best sooner in bound().
            candidate_.push_back(static_cast<std::uint32_t>(o));
            key_.resize(candidate_.size());
            std::size_t j = candidate_.size() - 1;
            for (; j > first && key_[j - 1] > d; --j) {
                candidate_[j] = candidate_[j - 1];
                key_[j] = key_[j - 1];
            }
            candidate_[j] = static_cast<std::uint32_t>(o);
            key_[j] = d;
        }
        begin_.push_back(static_cast<std::uint32_t>(candidate_.size()));
    }
    const SelfPairs& sp = model_->self_pairs;
    pair_kept_.assign(pairs, 0);
    for (std::size_t p = 0; p < pairs; ++p) {
        const std::size_t i = sp.a[l.pair_begin + p] - l.body_begin, j = sp.b[l.pair_begin + p] - l.body_begin;
        const double ball = pair_ball(i, j);
        pair_kept_[p] = ball < pair_reach[p];
    }
    prepared_ = static_cast<std::int64_t>(level);
}

void NativeClearance::bound(std::size_t level, const double* q, std::span<const double> cap_body,
                            std::span<double> body_out, std::span<const double> cap_pair, std::span<double> pair_out) {
    const Level& l = model_->levels[level];
    const std::size_t n = l.body_end - l.body_begin, pairs = l.pair_end - l.pair_begin;
    assert(cap_body.size() >= n && body_out.size() >= n && cap_pair.size() >= pairs && pair_out.size() >= pairs);
    place(level, q);
    const bool prepared = prepared_ == static_cast<std::int64_t>(level);
    for (std::size_t k = 0; k < n; ++k) {
        // The quick bounds settle every obstacle that cannot come nearer than the best so far,
        // which starts at the cap (a quick bound is a lower bound itself).
        double best = cap_body[k];
        const auto visit = [&](std::size_t o) {
            if (settled(k, o, best)) return;
            best = std::min(best, lower(bodies_[k], obstacles_[o], best));
        };
        if (prepared)
            for (std::uint32_t c = begin_[k]; c < begin_[k + 1]; ++c) visit(candidate_[c]);
        else
            for (std::size_t o = 0; o < obstacles_.size(); ++o) visit(o);
        body_out[k] = best;
    }
    const SelfPairs& sp = model_->self_pairs;
    for (std::size_t p = 0; p < pairs; ++p) {
        if (prepared && !pair_kept_[p]) {
            pair_out[p] = cap_pair[p];
            continue;
        }
        const std::size_t i = sp.a[l.pair_begin + p] - l.body_begin, j = sp.b[l.pair_begin + p] - l.body_begin;
        const double ball = pair_ball(i, j);
        pair_out[p] = ball >= cap_pair[p] ? cap_pair[p] : std::min(cap_pair[p], lower(bodies_[i], bodies_[j], cap_pair[p]));
    }
}

NearestPair NativeClearance::nearest(std::size_t level, const double* q) {
    const Level& l = model_->levels[level];
    place(level, q);
    NearestPair best;
    // Each body's nearest obstacle by its quick bound first, so that the best so far falls fast
    // and the quick bounds settle most other pairs; contact (0) ends the search.
    for (std::uint32_t i = l.body_begin; i < l.body_end && best.distance > 0; ++i) {
        const std::size_t k = i - l.body_begin;
        std::size_t first = obstacles_.size();
        double first_quick = INFINITY;
        for (std::size_t o = 0; o < obstacles_.size(); ++o) {
            const double d = quick(k, o);
            if (d < first_quick) first_quick = d, first = o;
        }
        if (first == obstacles_.size() || first_quick >= best.distance) continue;
        const auto visit = [&](std::size_t o) {
            const double d = lower(bodies_[k], obstacles_[o], best.distance);
            if (d < best.distance) best = {d, i, false, static_cast<std::uint32_t>(o)};
        };
        visit(first);
        for (std::size_t o = 0; o < obstacles_.size() && best.distance > 0; ++o)
            if (o != first && !settled(k, o, best.distance)) visit(o);
    }
    const SelfPairs& sp = model_->self_pairs;
    for (std::uint32_t p = l.pair_begin; p < l.pair_end && best.distance > 0; ++p) {
        const std::size_t i = sp.a[p] - l.body_begin, j = sp.b[p] - l.body_begin;
        const double ball = pair_ball(i, j);
        if (ball >= best.distance) continue;
        const double d = lower(bodies_[i], bodies_[j], best.distance);
        if (d < best.distance) best = {d, sp.a[p], true, sp.b[p]};
    }
    return best;
}

std::string NativeClearance::describe(const NearestPair& p) const {
    if (!std::isfinite(p.distance)) return "nothing (no obstacle and no self pair)";
    const std::string& a = model_->bodies.name[p.body];
    return a + " and " + (p.self ? model_->bodies.name[p.other] : obstacle_name_[p.other]);
}

}  // namespace qs
