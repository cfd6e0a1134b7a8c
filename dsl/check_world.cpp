// The world (bounds, obstacles and the loops that repeat them), and check_all, which runs the
// checks of the world, robot, quotient spaces and problem in that order.
#include "dsl/checker.hpp"

namespace qs::dsl::check {

void Checker::check_all() {
    const bool quiet = !sink_.empty();  // a broken statement may be the missing part
    if (!world_) {
        if (quiet) return;
        error({0, 0, 0}, "the file has no `world`", "add `world plane { bounds (-1, -1) (1, 1) }`");
        return;
    }
    if (!world()) return;
    if (robots_.empty()) {
        if (!quiet) error({0, 0, 0}, "the file has no `robot`");
        return;
    }
    if (problems_.empty()) {
        if (!quiet) error({0, 0, 0}, "the file has no `problem`", "add `problem { start (...) goal (...) }`");
    } else if (problems_.size() > 1) {
        error(problems_[1].tree->span(problems_[1].stmt), "a second `problem`; a file has exactly one");
    }
    const Deferred* chosen = choose_robot();
    std::vector<std::string_view> robot_names;
    for (const Deferred& r : robots_) {
        Cursor c{r.tree, r.tree->children(r.stmt), 1, r.stmt};
        if (c.peek_kind() == NodeKind::Name) robot_names.push_back(r.tree->text_of(c.peek()));
    }
    for (std::size_t i = 0; i < robot_names.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
            if (robot_names[i] == robot_names[j]) error(robots_[i].tree->span(robots_[i].stmt), "a second robot named " + quote(robot_names[i]));
    for (const Deferred& q : quotients_) {
        Cursor c{q.tree, q.tree->children(q.stmt), 1, q.stmt};
        if (c.peek_kind() == NodeKind::Name) {
            const std::string_view n = q.tree->text_of(c.peek());
            if (std::find(robot_names.begin(), robot_names.end(), n) == robot_names.end())
                error(q.tree->span(c.peek()), "`quotients` of unknown robot " + quote(n), did_you_mean(n, robot_names));
        }
    }
    if (!chosen || sink_.full()) return;
    if (!robot(*chosen)) return;
    if (!quotients()) return;
    if (!problems_.empty()) problem(problems_[0]);
}

const Deferred* Checker::choose_robot() {
    std::optional<std::string_view> wanted;
    Span at{};
    if (!problems_.empty()) {
        const Deferred& p = problems_[0];
        Cursor c{p.tree, p.tree->children(p.stmt), 1, p.stmt};
        if (c.peek_kind() == NodeKind::Block)
            for (const NodeId s : p.tree->children(c.peek())) {
                const auto items = p.tree->children(s);
                if (items.size() >= 2 && p.tree->word(items[0]) == Kw::Robot && p.tree->kind_of(items[1]) == NodeKind::Name) {
                    wanted = p.tree->text_of(items[1]);
                    at = p.tree->span(items[1]);
                }
            }
    }
    std::vector<std::string_view> names;
    for (const Deferred& r : robots_) {
        const auto items = r.tree->children(r.stmt);
        const std::string_view n = items.size() >= 2 && r.tree->kind_of(items[1]) == NodeKind::Name ? r.tree->text_of(items[1]) : "";
        names.push_back(n);
        if (wanted && n == *wanted) return &r;
    }
    if (wanted) {
        error(at, "unknown robot " + quote(*wanted), did_you_mean(*wanted, names));
        return nullptr;
    }
    if (robots_.size() == 1) return &robots_[0];
    error(problems_.empty() ? Span{} : problems_[0].tree->span(problems_[0].stmt),
          "the file has " + std::to_string(robots_.size()) + " robots; say which one to plan for",
          "add `robot " + std::string(names[0]) + "` to the problem");
    return nullptr;
}

bool Checker::world() {
    const Deferred& d = *world_;
    const Tree& t = *d.tree;
    Cursor c = enter(d);
    const NodeId kw = c.items[0];
    const Kw kind = c.peek_word();
    if (kind != Kw::Plane && kind != Kw::Space) {
        error(c.done() ? item_span(c, kw) : t.span(c.peek()), "expected `plane` or `space` after `world`",
              "write `world plane { ... }` (2D) or `world space { ... }` (3D)");
        return false;
    }
    const NodeId kind_node = c.next();
    plane_ = kind == Kw::Plane;
    model_.world = plane_ ? WorldKind::Plane : WorldKind::Space;
    const auto blk = block(c, kind_node, "the world");
    if (!blk || !end_of(c, "the world's block")) return false;
    reserve_obstacles(t, *blk);
    bool have_bounds = false;
    world_block(t, *blk, have_bounds, 0);
    if (!have_bounds && !bounds_failed_) {
        error(t.span(kind_node), "the world has no `bounds`",
              plane_ ? "add `bounds (-3, -3) (3, 3)`" : "add `bounds (-3, -3, -3) (3, 3, 3)`");
    }
    // Bad obstacles do not stop the robot's checks; missing bounds do (they are its defaults).
    return have_bounds;
}

void Checker::reserve_obstacles(const Tree& t, NodeId blk) {
    std::size_t boxes = 0, rounds = 0, capsules = 0;
    for (const NodeId stmt : t.children(blk)) {
        const auto items = t.children(stmt);
        if (items.empty()) continue;
        const Kw w = t.word(items[0]);
        boxes += w == Kw::Box;
        rounds += w == Kw::Disk || w == Kw::Sphere;
        capsules += w == Kw::Capsule;
    }
    const auto cap = [&](std::size_t n) { return std::min(n, max_obstacles_); };
    Obstacles& o = model_.obstacles;
    o.box_pose.reserve(cap(boxes));
    o.box_half.reserve(cap(boxes));
    o.box_name.reserve(cap(boxes));
    o.sphere_center.reserve(cap(rounds));
    o.sphere_radius.reserve(cap(rounds));
    o.sphere_name.reserve(cap(rounds));
    o.capsule_pose.reserve(cap(capsules));
    o.capsule_half_length.reserve(cap(capsules));
    o.capsule_radius.reserve(cap(capsules));
    o.capsule_name.reserve(cap(capsules));
    obstacle_names_.reserve(cap(boxes + rounds + capsules));
}

bool Checker::bounds(Cursor& c, NodeId word, Vec3& lower, Vec3& upper) {
    const NodeId lo_node = c.peek();
    const auto lo = point(c, word, "the lower corner");
    if (!lo) return false;
    const auto hi = point(c, lo_node, "the upper corner");
    if (!hi) return false;
    const char* axis[] = {"x", "y", "z"};
    const double l[] = {lo->x, lo->y, lo->z}, u[] = {hi->x, hi->y, hi->z};
    for (int i = 0; i < (plane_ ? 2 : 3); ++i) {
        if (!(l[i] < u[i])) {
            error(c.t->span(c.stmt), std::string(l[i] == u[i] ? "zero-length" : "inverted") + " bounds: the lower " +
                                         axis[i] + " (" + fmt(l[i]) + ") must be below the upper " + axis[i] + " (" + fmt(u[i]) + ")",
                  "write `bounds LOWER UPPER` with every component of LOWER below UPPER");
            return false;
        }
        // Finite corners can still be too far apart: every level's extent, range and edge
        // step derive from upper - lower.
        if (!std::isfinite(u[i] - l[i])) {
            error(c.t->span(c.stmt), std::string("the bounds are too large: the extent in ") + axis[i] + " (" + fmt(u[i]) + " - " +
                                         fmt(l[i]) + ") is not a finite number");
            return false;
        }
    }
    lower = *lo;
    upper = *hi;
    return true;
}

void Checker::world_block(const Tree& t, NodeId blk, bool& have_bounds, int depth) {
    static constexpr Kw kPlane[] = {Kw::Bounds, Kw::Box, Kw::Disk, Kw::Capsule, Kw::For};
    static constexpr Kw kSpace[] = {Kw::Bounds, Kw::Box, Kw::Sphere, Kw::Capsule, Kw::For};
    const auto where_ = [&] { return std::string_view(plane_ ? "a plane world" : "a space world"); };
    if (!clauses(t, blk, where_, plane_ ? std::span<const Kw>(kPlane) : std::span<const Kw>(kSpace), [&](Cursor& c, NodeId word) {
        switch (t.word(word)) {
            case Kw::Bounds:
                if (depth > 0) {
                    error(t.span(word), "`bounds` inside a `for` loop");
                    return false;
                }
                if (have_bounds) {
                    error(t.span(word), "the world's `bounds` are given twice");
                    return false;
                }
                if (!bounds(c, word, model_.world_lower, model_.world_upper)) {
                    bounds_failed_ = true;
                    return false;
                }
                have_bounds = true;
                return end_of(c, "the bounds");
            case Kw::For: return loop(c, word, have_bounds, depth);
            default: return obstacle(c, word);
        }
    }))
        bounds_failed_ = true;  // a broken statement may have held the bounds
}

std::optional<Checker::LoopRange> Checker::loop_range(Cursor& c, NodeId word) {
    const Tree& t = *c.t;
    const auto var = name(c, word, "a loop variable");
    if (!var) return std::nullopt;
    const NodeId var_node = c.items[c.i - 1];
    if (c.peek_word() != Kw::In) {
        error(c.done() ? item_span(c, var_node) : t.span(c.peek()), "expected `in` after the loop variable",
              "write `for i in 0 .. 10 { ... }`");
        return std::nullopt;
    }
    const NodeId in = c.next();
    const NodeId a_node = c.peek();
    const auto a = number(c, in, "the first value");
    if (!a) return std::nullopt;
    if (c.peek_kind() != NodeKind::Punct || static_cast<Tok>(t.op_of(c.peek())) != Tok::DotDot) {
        error(c.done() ? item_span(c, a_node) : t.span(c.peek()), "expected `..` in the loop's range",
              "write `for i in 0 .. 10 { ... }`");
        return std::nullopt;
    }
    const NodeId dots = c.next();
    const auto b = number(c, dots, "the end value");
    if (!b) return std::nullopt;
    const auto blk = block(c, dots, "the loop's body");
    if (!blk) return std::nullopt;
    if (std::abs(*a) > 1e9 || std::abs(*b) > 1e9) {
        error(t.span(a_node), "loop bounds must lie within -1e9 .. 1e9");
        return std::nullopt;
    }
    if (let_index_.count(*var) != 0) {
        error(t.span(var_node), "the loop variable " + quote(*var) + " hides a constant of the same name");
        return std::nullopt;
    }
    return LoopRange{*var, *blk, static_cast<std::int64_t>(std::floor(*a)), static_cast<std::int64_t>(std::floor(*b))};
}

bool Checker::loop(Cursor& c, NodeId word, bool& have_bounds, int depth) {
    const Tree& t = *c.t;
    const auto range = loop_range(c, word);
    if (!range) return false;
    const std::size_t count = range->count();
    if (count > max_obstacles_ || loop_iterations_ + count > max_obstacles_) {
        error(t.span(word), "the loops repeat more than " + std::to_string(max_obstacles_) + " times in all",
              "a problem has at most " + std::to_string(max_obstacles_) + " obstacles");
        return false;
    }
    loop_iterations_ += count;
    for_each_value(*range, [&] {
        if (obstacles_capped_) return false;
        world_block(t, range->blk, have_bounds, depth + 1);
        return !obstacles_capped_;
    });
    return end_of(c, "the loop");
}

bool Checker::obstacle(Cursor& c, NodeId word) {
    const Tree& t = *c.t;
    const Kw kind = t.word(word);
    const auto nm = name(c, word, "an obstacle name");
    if (!nm) return false;
    const NodeId name_node = c.items[c.i - 1];
    const auto blk = block(c, name_node, "the obstacle");
    if (!blk) return false;
    std::optional<Vec3> at, size, from, to;
    std::optional<double> radius;
    Mat3 rot;
    bool have_rot = false;
    static constexpr Kw kPlaneBox[] = {Kw::At, Kw::Size, Kw::Rot}, kSpaceBox[] = {Kw::At, Kw::Size, Kw::Rpy};
    static constexpr Kw kCapsule[] = {Kw::From, Kw::To, Kw::Radius}, kRound[] = {Kw::At, Kw::Radius};
    const std::span<const Kw> allowed = kind == Kw::Box ? std::span<const Kw>(plane_ ? kPlaneBox : kSpaceBox)
                                        : kind == Kw::Capsule ? std::span<const Kw>(kCapsule)
                                                              : std::span<const Kw>(kRound);
    // Built only for a message: most obstacles have none.
    const auto what = [&] { return std::string(text(kind)) + " " + quote(*nm); };
    const std::size_t errors = sink_.count();
    const bool intact = clauses(t, *blk, what, allowed, [&](Cursor& p, NodeId w) {
        auto once = [&](bool given) {
            if (given) error(t.span(w), quote(t.text_of(w)) + " is given twice in " + what());
            return !given;
        };
        switch (t.word(w)) {
            case Kw::At: if (!once(at.has_value())) return false; at = point(p, w, "a position"); return at.has_value();
            case Kw::From: if (!once(from.has_value())) return false; from = point(p, w, "a point"); return from.has_value();
            case Kw::To: if (!once(to.has_value())) return false; to = point(p, w, "a point"); return to.has_value();
            case Kw::Size: {
                if (!once(size.has_value())) return false;
                const NodeId sn = p.peek();
                size = point(p, w, "a size");
                if (!size) return false;
                if (size->x <= 0 || size->y <= 0 || (!plane_ && size->z <= 0)) {
                    error(t.span(sn), "a box's size must be positive in every axis",
                          "`size` is the full width of each side");
                    size.reset();
                    return false;
                }
                return true;
            }
            case Kw::Radius:
                if (!once(radius.has_value())) return false;
                radius = positive(p, w, "the radius", kind == Kw::Capsule);
                return radius.has_value();
            default: {
                if (!once(have_rot)) return false;
                const auto r = rotation(p, w);
                if (!r) return false;
                rot = *r;
                have_rot = true;
                return true;
            }
        }
    });
    if (sink_.count() != errors || !intact) return true;  // reported; the statement's rest is fine
    auto missing = [&](bool ok, std::string_view part) {
        if (!ok) error(t.span(name_node), what() + " has no `" + std::string(part) + "`");
        return ok;
    };
    std::string full_name = suffix_.empty() ? std::string(*nm) : std::string(*nm) + suffix_;
    if (kind == Kw::Box) {
        if (!missing(at.has_value(), "at") || !missing(size.has_value(), "size")) return true;
    } else if (kind == Kw::Capsule) {
        if (!missing(from.has_value(), "from") || !missing(to.has_value(), "to") || !missing(radius.has_value(), "radius")) return true;
        if (norm(*to - *from) == 0 && *radius == 0) {
            error(t.span(name_node), what() + " has length 0 and radius 0: it has no extent", "give it a length or a radius");
            return true;
        }
    } else if (!missing(at.has_value(), "at") || !missing(radius.has_value(), "radius")) {
        return true;
    }
    if (model_.obstacles.size() >= max_obstacles_) {
        error(t.span(name_node), "more than " + std::to_string(max_obstacles_) + " obstacles");
        obstacles_capped_ = true;
        return false;
    }
    const std::string_view unique = suffix_.empty() ? *nm : std::string_view(loop_names_.emplace_back(full_name));
    if (!obstacle_names_.insert(unique)) {
        error(t.span(name_node), "a second obstacle named " + quote(full_name),
              suffix_.empty() ? "obstacle names are unique" : "inside a loop the name gets the loop value appended");
        return true;
    }
    Obstacles& o = model_.obstacles;
    if (kind == Kw::Box) {
        o.box_pose.push_back({rot, *at});
        o.box_half.push_back({size->x / 2, size->y / 2, plane_ ? 0.5 : size->z / 2});
        o.box_name.push_back(std::move(full_name));
    } else if (kind == Kw::Capsule) {
        const Vec3 d = *to - *from;
        const double len = norm(d);
        Mat3 r;
        if (len > 0) r = plane_ ? rot_z(std::atan2(d.y, d.x)) : frame_with_x((1.0 / len) * d);
        o.capsule_pose.push_back({r, 0.5 * (*from + *to)});
        o.capsule_half_length.push_back(len / 2);
        o.capsule_radius.push_back(*radius);
        o.capsule_name.push_back(std::move(full_name));
    } else {
        o.sphere_center.push_back(*at);
        o.sphere_radius.push_back(*radius);
        o.sphere_name.push_back(std::move(full_name));
    }
    return true;
}

}  // namespace qs::dsl::check
