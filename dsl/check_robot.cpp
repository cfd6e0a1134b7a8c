// The robot: its base, links, joints and bodies, flattened into the model's chain.
#include "dsl/checker.hpp"

namespace qs::dsl::check {

bool Checker::body(Cursor& c, NodeId word, std::vector<BodyDesc>& out) {
    const Tree& t = *c.t;
    const Kw shape = c.peek_word();
    const Kw round = plane_ ? Kw::Disk : Kw::Sphere;
    if (shape != Kw::Capsule && shape != Kw::Box && shape != round) {
        std::string help;
        if (!c.done() && (c.peek_word() == Kw::Disk || c.peek_word() == Kw::Sphere))
            help = plane_ ? "in the plane a round body is a `disk`" : "in space a round body is a `sphere`";
        expected_one_of(c, word, "a body shape", {"capsule", "box", text(round)}, std::move(help));
        return false;
    }
    const NodeId shape_node = c.next();
    BodyDesc b;
    if (shape == Kw::Capsule) {
        Vec3 from, to;
        if (c.peek_word() == Kw::From) {
            const NodeId f = c.next();
            const auto p = point(c, f, "a point");
            if (!p) return false;
            if (c.peek_word() != Kw::To) {
                error(c.done() ? item_span(c, f) : t.span(c.peek()), "expected `to` after the capsule's `from` point");
                return false;
            }
            const NodeId tw = c.next();
            const auto q = point(c, tw, "a point");
            if (!q) return false;
            from = *p;
            to = *q;
        } else {
            const NodeId ln = c.peek();
            const auto len = number(c, shape_node, "the capsule's length (or `from P to Q`)");
            if (!len) return false;
            if (*len < 0) {
                error(t.span(ln), "a capsule's length must be zero or positive, found " + fmt(*len));
                return false;
            }
            to = {*len, 0, 0};
        }
        if (c.peek_word() != Kw::Radius) {
            error(c.done() ? item_span(c, c.items[c.i - 1]) : t.span(c.peek()), "expected `radius` in the capsule body",
                  "write `body capsule 0.5 radius 0.04`");
            return false;
        }
        const NodeId rw = c.next();
        const auto r = positive(c, rw, "the radius", true);
        if (!r) return false;
        const Vec3 d = to - from;
        const double len = norm(d);
        if (len == 0 && *r == 0) {
            error(t.span(shape_node), "a capsule of length 0 and radius 0 has no extent: it can never collide",
                  "give it a length or a radius");
            return false;
        }
        b.kind = ShapeKind::Capsule;
        if (len > 0) b.local.rot = plane_ ? rot_z(std::atan2(d.y, d.x)) : frame_with_x((1.0 / len) * d);
        b.local.pos = 0.5 * (from + to);
        b.half = {len / 2, 0, 0};
        b.radius = *r;
    } else if (shape == Kw::Box) {
        if (c.peek_word() != Kw::Size) {
            error(c.done() ? item_span(c, shape_node) : t.span(c.peek()), "expected `size` after `box`", "write `body box size (0.4, 0.2)`");
            return false;
        }
        const NodeId sw = c.next();
        const NodeId sn = c.peek();
        const auto s = point(c, sw, "a size");
        if (!s) return false;
        if (s->x <= 0 || s->y <= 0 || (!plane_ && s->z <= 0)) {
            error(t.span(sn), "a box's size must be positive in every axis", "`size` is the full width of each side");
            return false;
        }
        b.kind = ShapeKind::Box;
        b.half = {s->x / 2, s->y / 2, plane_ ? 0.5 : s->z / 2};
    } else {
        const auto r = positive(c, shape_node, "the radius");
        if (!r) return false;
        b.kind = ShapeKind::Sphere;
        b.radius = *r;
    }
    // Optional placement, binding to this shape.
    bool have_at = false, have_rot = false;
    for (;;) {
        const Kw w = c.peek_word();
        if (w == Kw::At && !have_at && shape != Kw::Capsule) {
            const NodeId aw = c.next();
            const auto p = point(c, aw, "a position");
            if (!p) return false;
            b.local.pos = *p;
            have_at = true;
        } else if ((w == Kw::Rot || w == Kw::Rpy) && !have_rot && shape == Kw::Box) {
            const NodeId rw = c.next();
            const auto r = rotation(c, rw);
            if (!r) return false;
            b.local.rot = *r;
            have_rot = true;
        } else {
            break;
        }
    }
    out.push_back(b);
    return true;
}

bool Checker::next_offset(Cursor& c, NodeId word, Pose& out) {
    const Tree& t = *c.t;
    if (c.peek_kind() == NodeKind::Vector) {
        const auto p = point(c, word, "an offset");
        if (!p) return false;
        out.pos = *p;
    } else {
        const auto l = number(c, word, "an offset (a length or a vector)");
        if (!l) return false;
        out.pos = {*l, 0, 0};
    }
    if (c.peek_word() == Kw::Rot || c.peek_word() == Kw::Rpy) {
        const NodeId rw = c.next();
        const auto r = rotation(c, rw);
        if (!r) return false;
        out.rot = *r;
    }
    (void)t;
    return true;
}

bool Checker::axis(Cursor& c, Vec3& out) {
    const Tree& t = *c.t;
    if (c.peek_kind() == NodeKind::Name) {
        const std::string_view a = t.text_of(c.peek());
        if (a == "x" || a == "y" || a == "z") {
            const NodeId n = c.next();
            if (plane_ && a != "z") {
                error(t.span(n), "in the plane every joint turns about z", "drop the axis");
                return false;
            }
            out = a == "x" ? Vec3{1, 0, 0} : a == "y" ? Vec3{0, 1, 0} : Vec3{0, 0, 1};
            return true;
        }
    }
    if (!plane_ && c.peek_kind() == NodeKind::Vector && t.children(c.peek()).size() == 3) {
        const NodeId n = c.peek();
        const auto v = fixed_values(c, n, "an axis", 3);
        if (!v) return false;
        const Vec3 a{(*v)[0], (*v)[1], (*v)[2]};
        if (norm(a) < 1e-9) {
            error(t.span(n), "a joint axis must not be zero");
            return false;
        }
        out = (1.0 / norm(a)) * a;
    }
    return true;
}

bool Checker::joint(Cursor& c, NodeId word, LinkDesc& l) {
    const Tree& t = *c.t;
    const Kw k = c.peek_word();
    if (k != Kw::Revolute && k != Kw::Continuous && k != Kw::Fixed) {
        expected_one_of(c, word, "a joint kind", {"revolute", "continuous", "fixed"});
        return false;
    }
    const NodeId kn = c.next();
    l.joint = k == Kw::Revolute ? JointKind::Revolute : k == Kw::Continuous ? JointKind::Continuous : JointKind::Fixed;
    if (k == Kw::Fixed) return true;
    if (!axis(c, l.axis)) return false;
    if (k == Kw::Continuous) {
        l.lower = -kPi;
        l.upper = kPi;
        return true;
    }
    if (c.peek_kind() != NodeKind::Vector) {
        error(c.done() ? item_span(c, c.items[c.i - 1]) : t.span(c.peek()), "expected the joint's limits `(LOW, HIGH)`",
              "write `joint revolute (-90 deg, 90 deg)`, or `joint continuous` for a joint without limits");
        return false;
    }
    const NodeId ln = c.peek();
    const auto lim = fixed_values(c, kn, "the limits (LOW, HIGH)", 2);
    if (!lim) return false;
    if ((*lim)[0] > (*lim)[1]) {
        error(t.span(ln), "joint limits (" + fmt((*lim)[0]) + ", " + fmt((*lim)[1]) + "): the lower limit is above the upper",
              "swap them");
        return false;
    }
    if ((*lim)[0] == (*lim)[1]) {
        error(t.span(ln), "joint limits (" + fmt((*lim)[0]) + ", " + fmt((*lim)[1]) + ") leave no motion",
              "use `joint fixed` for a joint that does not move");
        return false;
    }
    l.lower = (*lim)[0];
    l.upper = (*lim)[1];
    // One whole turn between the stops is what a joint that turns freely looks like when written
    // as revolute; it is planned as written (its stops are real, the path never crosses them),
    // and the warning says how to get the other meaning. Wider spans (two turns) are deliberate.
    if (std::abs((l.upper - l.lower) - 2 * kPi) < 1e-3)
        warning(t.span(ln), "revolute joint limits (" + fmt(l.lower) + ", " + fmt(l.upper) +
                                ") span one whole turn: the joint has a stop there and never turns through it",
                "if the joint turns freely, write `joint continuous` (its angle wraps around); a `revolute` "
                "joint keeps its stops whatever its limits span");
    return true;
}

bool Checker::link_block(const Tree& t, NodeId blk, LinkDesc& l) {
    bool have_joint = false, have_next = false;
    const std::size_t errors = sink_.count();
    static constexpr Kw kAllowed[] = {Kw::Joint, Kw::Body, Kw::Next};
    const auto where_ = [&] { return "link " + quote(l.name); };
    const bool intact = clauses(t, blk, where_, kAllowed, [&](Cursor& c, NodeId w) {
        switch (t.word(w)) {
            case Kw::Joint:
                if (have_joint) {
                    error(t.span(w), "a second `joint` in link " + quote(l.name), "a link has one joint");
                    return false;
                }
                have_joint = true;
                return joint(c, w, l);
            case Kw::Body: return body(c, w, l.bodies);
            default:
                if (have_next) {
                    error(t.span(w), "a second `next` in link " + quote(l.name));
                    return false;
                }
                have_next = true;
                return next_offset(c, w, l.next);
        }
    });
    if (sink_.count() != errors || !intact) return false;
    if (!have_joint) {
        error(l.span, "link " + quote(l.name) + " has no joint", "add `joint revolute (LOW, HIGH)`, `joint continuous` or `joint fixed`");
        return false;
    }
    return true;
}

bool Checker::add_link(LinkDesc l, Span span) {
    if (links_.size() >= max_links_) {
        error(span, "more than " + std::to_string(max_links_) + " links");
        return false;
    }
    for (const LinkDesc& o : links_)
        if (o.name == l.name) {
            error(span, "a second link named " + quote(l.name), "the first is at " + where(o.span));
            return false;
        }
    links_.push_back(std::move(l));
    return true;
}

bool Checker::robot(const Deferred& d) {
    const Tree& t = *d.tree;
    Cursor c = enter(d);
    const auto nm = name(c, c.items[0], "a robot name");
    if (!nm) return false;
    robot_name_ = std::string(*nm);
    robot_span_ = t.span(c.items[1]);
    const auto blk = block(c, c.items[1], "the robot");
    if (!blk || !end_of(c, "the robot's block")) return false;
    const std::size_t errors = sink_.count();
    bool have_base = false, have_self = false;
    bool intact = true;
    Chain& ch = model_.chain;
    ch.position_lower = model_.world_lower;
    ch.position_upper = model_.world_upper;
    static constexpr Kw kAllowed[] = {Kw::Base, Kw::Link, Kw::Repeat, Kw::SelfCollision};
    const auto where_ = [&] { return "robot " + quote(robot_name_); };
    intact = clauses(t, *blk, where_, kAllowed, [&](Cursor& p, NodeId w) {
        switch (t.word(w)) {
            case Kw::Base:
                if (have_base) {
                    error(t.span(w), "a second `base` in robot " + quote(robot_name_));
                    return false;
                }
                have_base = true;
                return base(p, w);
            case Kw::SelfCollision: {
                const Kw v = p.peek_word();
                if (v != Kw::On && v != Kw::Off) {
                    error(p.done() ? item_span(p, w) : t.span(p.peek()), "expected `on` or `off` after `self_collision`");
                    return false;
                }
                if (have_self) {
                    error(t.span(w), "`self_collision` is given twice");
                    return false;
                }
                have_self = true;
                p.next();
                ch.self_collision = v == Kw::On;
                return true;
            }
            case Kw::Link: {
                const auto ln = name(p, w, "a link name");
                if (!ln) return false;
                const NodeId ln_node = p.items[p.i - 1];
                const auto lb = block(p, ln_node, "the link");
                if (!lb) return false;
                LinkDesc l;
                l.name = std::string(*ln);
                l.span = t.span(ln_node);
                if (!link_block(t, *lb, l)) return true;
                return add_link(std::move(l), t.span(ln_node));
            }
            default: {  // repeat N link PREFIX { ... }
                const NodeId nn = p.peek();
                const auto n = integer(p, w, "the repeat count", 1, static_cast<double>(max_links_));
                if (!n) return false;
                if (p.peek_word() != Kw::Link) {
                    error(p.done() ? item_span(p, nn) : t.span(p.peek()), "expected `link` after the repeat count",
                          "write `repeat 8 link l { ... }`");
                    return false;
                }
                const NodeId lw = p.next();
                const auto prefix = name(p, lw, "a link name prefix");
                if (!prefix) return false;
                const NodeId pn = p.items[p.i - 1];
                const auto lb = block(p, pn, "the link");
                if (!lb) return false;
                LinkDesc l;
                l.name = std::string(*prefix) + "1";
                l.span = t.span(pn);
                if (!link_block(t, *lb, l)) return true;
                if (links_.size() + static_cast<std::size_t>(*n) > max_links_) {
                    error(t.span(nn), "the robot would have more than " + std::to_string(max_links_) + " links");
                    return false;
                }
                for (std::int64_t i = 1; i <= *n; ++i) {
                    LinkDesc copy = l;
                    copy.name = std::string(*prefix) + std::to_string(i);
                    if (!add_link(std::move(copy), t.span(pn))) return false;
                }
                return true;
            }
        }
    });
    if (sink_.count() != errors || !intact) return false;
    if (!have_base) {
        error(robot_span_, "robot " + quote(robot_name_) + " has no `base`",
              plane_ ? "add `base fixed { at (0, 0) }` or `base planar { body disk 0.1 }`" : "add `base fixed` or `base spatial { ... }`");
        return false;
    }
    return build_chain();
}

bool Checker::base(Cursor& c, NodeId word) {
    const Tree& t = *c.t;
    const Kw k = c.peek_word();
    if (k != Kw::Fixed && k != Kw::Planar && k != Kw::Spatial) {
        expected_one_of(c, word, "a base kind", {"fixed", "planar", "spatial"});
        return false;
    }
    const NodeId kn = c.next();
    if (k == Kw::Planar && !plane_) {
        error(t.span(kn), "a `planar` base moves in the plane, but the world is space", "use `base spatial`");
        return false;
    }
    if (k == Kw::Spatial && plane_) {
        error(t.span(kn), "a `spatial` base moves in space, but the world is a plane", "use `base planar`");
        return false;
    }
    Chain& ch = model_.chain;
    ch.base = k == Kw::Fixed ? BaseKind::Fixed : k == Kw::Planar ? BaseKind::Planar : BaseKind::Spatial;
    if (c.done()) return true;  // `base fixed` alone: at the origin, no bodies
    const auto blk = block(c, kn, "the base");
    if (!blk) return false;
    std::vector<Kw> allowed = {Kw::Body, Kw::Next};
    if (k == Kw::Fixed) {
        allowed.push_back(Kw::At);
        allowed.push_back(plane_ ? Kw::Rot : Kw::Rpy);
    } else {
        allowed.push_back(Kw::Bounds);
    }
    bool have_at = false, have_rot = false, have_next = false, have_bounds = false;
    clauses(t, *blk, [] { return std::string_view("the base"); }, allowed, [&](Cursor& p, NodeId w) {
        auto once = [&](bool& given) {
            if (given) error(t.span(w), quote(t.text_of(w)) + " is given twice in the base");
            const bool ok = !given;
            given = true;
            return ok;
        };
        switch (t.word(w)) {
            case Kw::Body: return body(p, w, base_bodies_);
            case Kw::Next: return once(have_next) && next_offset(p, w, ch.base_next);
            case Kw::At: {
                if (!once(have_at)) return false;
                const auto pt = point(p, w, "a position");
                if (!pt) return false;
                ch.base_pose.pos = *pt;
                return true;
            }
            case Kw::Bounds: return once(have_bounds) && bounds(p, w, ch.position_lower, ch.position_upper);
            default: {
                if (!once(have_rot)) return false;
                const auto r = rotation(p, w);
                if (!r) return false;
                ch.base_pose.rot = *r;
                return true;
            }
        }
    });
    return true;
}

bool Checker::build_chain() {
    Chain& ch = model_.chain;
    Bodies& bodies = model_.bodies;
    auto add_body = [&](std::uint16_t frame, const BodyDesc& b, std::string nm) {
        bodies.frame.push_back(frame);
        bodies.kind.push_back(b.kind);
        bodies.local.push_back(b.local);
        bodies.half.push_back(b.half);
        bodies.radius.push_back(b.radius);
        bodies.name.push_back(std::move(nm));
    };
    for (std::size_t i = 0; i < base_bodies_.size(); ++i)
        add_body(0, base_bodies_[i], i == 0 ? "base" : "base." + std::to_string(i + 1));
    std::int16_t coord = 0;
    for (std::size_t j = 0; j < links_.size(); ++j) {
        const LinkDesc& l = links_[j];
        ch.joint_kind.push_back(l.joint);
        ch.joint_axis.push_back(l.axis);
        ch.joint_lower.push_back(l.lower);
        ch.joint_upper.push_back(l.upper);
        ch.joint_coordinate.push_back(l.joint == JointKind::Fixed ? std::int16_t{-1} : coord++);
        ch.next.push_back(l.next);
        ch.link_name.push_back(l.name);
        for (std::size_t i = 0; i < l.bodies.size(); ++i)
            add_body(static_cast<std::uint16_t>(j + 1), l.bodies[i], i == 0 ? l.name : l.name + "." + std::to_string(i + 1));
    }
    if (ch.base != BaseKind::Fixed) {
        const char* axis[] = {"x", "y", "z"};
        const double lo[] = {ch.position_lower.x, ch.position_lower.y, ch.position_lower.z};
        const double hi[] = {ch.position_upper.x, ch.position_upper.y, ch.position_upper.z};
        const double wl[] = {model_.world_lower.x, model_.world_lower.y, model_.world_lower.z};
        const double wu[] = {model_.world_upper.x, model_.world_upper.y, model_.world_upper.z};
        for (int i = 0; i < (plane_ ? 2 : 3); ++i)
            if (lo[i] < wl[i] || hi[i] > wu[i]) {
                error(robot_span_, std::string("the base's bounds leave the world in ") + axis[i] + ": " + fmt(lo[i]) + " .. " +
                                       fmt(hi[i]) + " is not inside " + fmt(wl[i]) + " .. " + fmt(wu[i]));
                return false;
            }
    }
    if (ch.base == BaseKind::Fixed && coord == 0) {
        error(robot_span_, "robot " + quote(robot_name_) + " cannot move: its base is fixed and it has no movable joint");
        return false;
    }
    if (bodies.size() == 0) {
        error(robot_span_, "robot " + quote(robot_name_) + " has no body: no part of it can collide",
              "give its base or a link a `body`");
        return false;
    }
    return true;
}

}  // namespace qs::dsl::check
