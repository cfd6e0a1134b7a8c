// Quotient spaces: their definitions, admissibility (nesting) and the levels built from them.
#include "dsl/checker.hpp"

namespace qs::dsl::check {

std::uint16_t Checker::movable_in_prefix(std::size_t k) const {
    std::uint16_t n = 0;
    for (std::size_t j = 0; j < k; ++j) n = static_cast<std::uint16_t>(n + (links_[j].joint != JointKind::Fixed));
    return n;
}

bool Checker::quotients() {
    const std::size_t errors = sink_.count();
    for (const Deferred& d : quotients_) {
        const Tree& t = *d.tree;
        const auto items = t.children(d.stmt);
        if (items.size() < 2 || t.kind_of(items[1]) != NodeKind::Name) {
            Cursor c{&t, items, 1, d.stmt};
            (void)name(c, items[0], "the robot's name");
            continue;
        }
        if (t.text_of(items[1]) != robot_name_) continue;  // another robot's (checked above)
        visible_ = d.visible;
        Cursor c{&t, items, 2, d.stmt};
        const auto blk = block(c, items[1], "the quotient spaces");
        if (!blk || !end_of(c, "the quotients' block")) continue;
        quotient_block(t, *blk);
    }
    if (sink_.count() != errors) return false;
    return build_levels();
}

// A loop lets a robot whose link count is a constant name its quotients once:
// `for k in 1 .. n { R = keep k links }` gives R_1 ... R_(n-1).
void Checker::quotient_block(const Tree& t, NodeId blk) {
    for (const NodeId stmt : t.children(blk)) {
        if (sink_.full()) break;
        if (has_error(t, stmt)) continue;
        Cursor q{&t, t.children(stmt), 0, stmt};
        if (q.peek_word() != Kw::For) {
            quotient(q);
            continue;
        }
        const NodeId word = q.next();
        const auto range = loop_range(q, word);
        if (!range) continue;
        if (range->count() > kMaxQuotients) {
            error(t.span(word), "the loop makes " + std::to_string(range->count()) + " quotient spaces; at most " +
                                    std::to_string(kMaxQuotients) + " are allowed",
                  "loop over fewer values: `for k in 1 .. n` makes n - 1");
            continue;
        }
        for_each_value(*range, [&] {
            quotient_block(t, range->blk);
            return true;
        });
        (void)end_of(q, "the loop");
    }
}

void Checker::quotient(Cursor& c) {
    const Tree& t = *c.t;
    const auto nm = c.peek_kind() == NodeKind::Name ? std::optional<std::string_view>(t.text_of(c.next())) : std::nullopt;
    if (!nm) {
        error(t.span(c.peek()), "expected a quotient definition `NAME = keep N links` or `NAME = position disk R`, found " +
                                    describe_item(t, c.peek()));
        return;
    }
    const NodeId nn = c.items[0];
    if (c.peek_kind() != NodeKind::Punct || static_cast<Tok>(t.op_of(c.peek())) != Tok::Equals) {
        error(c.done() ? item_span(c, nn) : t.span(c.peek()), "expected `=` after the quotient's name",
              "write `" + std::string(*nm) + " = keep 2 links`");
        return;
    }
    const NodeId eq = c.next();
    Quotient q;
    q.name = std::string(*nm) + suffix_;
    q.span = t.span(nn);
    const Kw k = c.peek_word();
    if (k == Kw::Keep) {
        const NodeId kw = c.next();
        if (c.done()) {
            error(item_span(c, kw), "expected `N links` or link names after `keep`");
            return;
        }
        // `keep l1 l2` names links; `keep n links` counts them with a constant.
        const bool counted = c.i + 1 < c.items.size() && t.word(c.items[c.i + 1]) == Kw::Links;
        if (c.peek_kind() == NodeKind::Name && !counted) {
            std::vector<NodeId> named;
            while (c.peek_kind() == NodeKind::Name) named.push_back(c.next());
            if (!end_of(c, "the kept links")) return;
            if (!keep_names(t, named, q)) return;
        } else {
            const NodeId cn = c.peek();
            const auto n = integer(c, kw, "the number of kept links", 0, static_cast<double>(max_links_));
            if (!n) return;
            if (c.peek_word() != Kw::Links) {
                error(c.done() ? item_span(c, cn) : t.span(c.peek()), "expected `links` after the number", "write `keep 2 links`");
                return;
            }
            c.next();
            if (!end_of(c, "`keep N links`")) return;
            if (static_cast<std::size_t>(*n) > links_.size()) {
                error(t.span(cn), "robot " + quote(robot_name_) + " has only " + std::to_string(links_.size()) + " links");
                return;
            }
            q.links = static_cast<std::uint16_t>(*n);
        }
        if (q.links == links_.size()) {
            error(t.span(kw), "quotient " + quote(q.name) + " keeps every link: it is the full robot " + quote(robot_name_),
                  "the robot's own name is the full space; remove this line");
            return;
        }
        if (model_.chain.base == BaseKind::Fixed && movable_in_prefix(q.links) == 0) {
            error(t.span(kw), "quotient " + quote(q.name) + " has no degree of freedom (a fixed base and no movable joint)",
                  "keep at least one link with a movable joint");
            return;
        }
    } else if (k == Kw::Position) {
        const NodeId pw = c.next();
        const Kw shape = c.peek_word();
        const BaseKind b = model_.chain.base;
        if (b == BaseKind::Fixed) {
            error(t.span(pw), "`position` needs a free base; robot " + quote(robot_name_) + " has a fixed base");
            return;
        }
        const Kw want = b == BaseKind::Planar ? Kw::Disk : Kw::Sphere;
        if (shape != want) {
            error(c.done() ? item_span(c, pw) : t.span(c.peek()),
                  std::string("expected `") + std::string(text(want)) + "` after `position`",
                  b == BaseKind::Planar ? "write `position disk 0.1` (a planar base)" : "write `position sphere 0.1` (a spatial base)");
            return;
        }
        const NodeId sw = c.next();
        const auto r = positive(c, sw, "the radius");
        if (!r || !end_of(c, "the position quotient")) return;
        q.position = true;
        q.radius = *r;
    } else {
        const std::vector<std::string_view> words = {"keep", "position"};
        error(c.done() ? item_span(c, eq) : t.span(c.peek()),
              "expected `keep` or `position` after `=`" + (c.done() ? std::string() : ", found " + describe_item(t, c.peek())),
              c.peek_kind() == NodeKind::Name ? did_you_mean(t.text_of(c.peek()), words) : "");
        return;
    }
    if (q.name == robot_name_) {
        error(q.span, "quotient " + quote(q.name) + " has the robot's name", "the robot's own name means the full space");
        return;
    }
    for (const Quotient& o : quotient_list_) {
        if (o.name == q.name) {
            error(q.span, "a second quotient named " + quote(q.name),
                  "the first is at " + where(o.span) +
                      (suffix_.empty() ? std::string() : "; inside a loop the name gets the loop value appended"));
            return;
        }
        if (o.position == q.position && (q.position || o.links == q.links)) {
            error(q.span, "quotients " + quote(o.name) + " and " + quote(q.name) + " are the same space (the same base and links)",
                  "say it once");
            return;
        }
    }
    if (quotient_list_.size() >= kMaxQuotients) {
        error(q.span, "more than " + std::to_string(kMaxQuotients) + " quotient spaces");
        return;
    }
    quotient_list_.push_back(std::move(q));
}

bool Checker::keep_names(const Tree& t, const std::vector<NodeId>& named, Quotient& q) {
    std::vector<std::string_view> names;
    for (const LinkDesc& l : links_) names.push_back(l.name);
    std::vector<std::size_t> index;
    for (const NodeId n : named) {
        const std::string_view s = t.text_of(n);
        const auto it = std::find(names.begin(), names.end(), s);
        if (it == names.end()) {
            std::string help = did_you_mean(s, names);
            if (help.empty() && !names.empty()) help = "the links are " + std::string(names.front()) + " .. " + std::string(names.back());
            error(t.span(n), "unknown link " + quote(s) + " in robot " + quote(robot_name_), help);
            return false;
        }
        index.push_back(static_cast<std::size_t>(it - names.begin()));
    }
    const std::string canonical =
        "removing an intermediate link is admissible only in the canonical sense (every configuration of "
        "the removed link would have to be checked), not the efficient one qsplan plans with; keep a prefix "
        "of the chain";
    for (std::size_t i = 0; i < index.size(); ++i) {
        for (std::size_t j = 0; j < i; ++j)
            if (index[j] == index[i]) {
                error(t.span(named[i]), "link " + quote(names[index[i]]) + " is named twice");
                return false;
            }
        if (index[i] != i) {
            // Name the first link that is missing from the prefix.
            std::size_t missing = 0;
            while (std::find(index.begin(), index.end(), missing) != index.end()) ++missing;
            const bool out_of_order = missing >= index.size();
            error(t.span(named[i]),
                  out_of_order ? "links must be kept in chain order: " + quote(names[index[i]]) + " is link " +
                                     std::to_string(index[i] + 1) + ", not link " + std::to_string(i + 1)
                               : "keeping " + quote(names[index[i]]) + " without " + quote(names[missing]) +
                                     " removes an intermediate link",
                  canonical);
            return false;
        }
    }
    q.links = static_cast<std::uint16_t>(index.size());
    return true;
}

double Checker::fit_radius(std::uint32_t end) const {
    const Chain& ch = model_.chain;
    std::size_t rigid = 0;  // frames 1..rigid are fixed to the base
    while (rigid < links_.size() && links_[rigid].joint == JointKind::Fixed) ++rigid;
    std::vector<Pose> frame(rigid + 1);
    Pose cur = ch.base_next;
    for (std::size_t j = 1; j <= rigid; ++j) {
        frame[j] = cur;
        cur = cur * links_[j - 1].next;
    }
    const Bodies& b = model_.bodies;
    double best = -1;
    for (std::uint32_t i = 0; i < end; ++i) {
        if (b.frame[i] > rigid) break;
        const Pose pose = b.frame[i] == 0 ? b.local[i] : frame[b.frame[i]] * b.local[i];
        Vec3 c = inverse(pose) * Vec3{0, 0, 0};  // the base origin in the shape's frame
        if (plane_) c.z = 0;
        double fit = -1;
        switch (b.kind[i]) {
            case ShapeKind::Sphere: fit = b.radius[i] - norm(c); break;
            case ShapeKind::Box: {
                fit = std::min(b.half[i].x - std::abs(c.x), b.half[i].y - std::abs(c.y));
                if (!plane_) fit = std::min(fit, b.half[i].z - std::abs(c.z));
                break;
            }
            case ShapeKind::Capsule:
                fit = b.radius[i] - distance_to_segment(c, {-b.half[i].x, 0, 0}, {b.half[i].x, 0, 0});
                break;
        }
        best = std::max(best, fit);
    }
    return best;
}

void Checker::fill_bounds(Level& l) const {
    const Chain& ch = model_.chain;
    auto push = [&](double lo, double hi) {
        l.lower.push_back(lo);
        l.upper.push_back(hi);
    };
    switch (l.base) {
        case BaseMode::None: break;
        case BaseMode::R2: push(ch.position_lower.x, ch.position_upper.x); push(ch.position_lower.y, ch.position_upper.y); break;
        case BaseMode::SE2:
            push(ch.position_lower.x, ch.position_upper.x);
            push(ch.position_lower.y, ch.position_upper.y);
            push(-kPi, kPi);
            break;
        case BaseMode::R3:
        case BaseMode::SE3:
            push(ch.position_lower.x, ch.position_upper.x);
            push(ch.position_lower.y, ch.position_upper.y);
            push(ch.position_lower.z, ch.position_upper.z);
            if (l.base == BaseMode::SE3)
                for (int i = 0; i < 4; ++i) push(-1, 1);
            break;
    }
    l.continuous.clear();
    for (std::size_t j = 0; j < l.links; ++j)
        if (ch.joint_kind[j] != JointKind::Fixed) {
            push(ch.joint_lower[j], ch.joint_upper[j]);
            l.continuous.push_back(ch.joint_kind[j] == JointKind::Continuous ? 1 : 0);
        }
}

bool Checker::build_levels() {
    const Chain& ch = model_.chain;
    const BaseMode full_base = ch.base == BaseKind::Fixed ? BaseMode::None : ch.base == BaseKind::Planar ? BaseMode::SE2 : BaseMode::SE3;
    const auto base_dim = [](BaseMode m) -> std::uint16_t {
        switch (m) {
            case BaseMode::None: return 0;
            case BaseMode::R2: return 2;
            case BaseMode::SE2: return 3;
            case BaseMode::R3: return 3;
            case BaseMode::SE3: return 6;
        }
        return 0;
    };
    const auto base_stride = [&](BaseMode m) -> std::uint16_t { return m == BaseMode::SE3 ? 7 : base_dim(m); };
    // Body ends per prefix: bodies are sorted by frame.
    const Bodies& b = model_.bodies;
    const auto full_bodies = static_cast<std::uint32_t>(b.size());  // before position balls are appended
    const auto body_end = [&](std::size_t links) {
        std::uint32_t e = 0;
        while (e < full_bodies && b.frame[e] <= links) ++e;
        return e;
    };
    struct Pending {
        Level level;
        const Quotient* q;
    };
    std::vector<Pending> levels;
    for (const Quotient& q : quotient_list_) {
        Level l;
        l.name = q.name;
        if (q.position) {
            l.base = ch.base == BaseKind::Planar ? BaseMode::R2 : BaseMode::R3;
            l.links = 0;
        } else {
            l.base = full_base;
            l.links = q.links;
        }
        l.joint_dofs = movable_in_prefix(l.links);
        l.dimension = static_cast<std::uint16_t>(base_dim(l.base) + l.joint_dofs);
        l.stride = static_cast<std::uint16_t>(base_stride(l.base) + l.joint_dofs);
        levels.push_back({std::move(l), &q});
    }
    {
        Level l;
        l.name = robot_name_;
        l.base = full_base;
        l.links = static_cast<std::uint16_t>(links_.size());
        l.joint_dofs = movable_in_prefix(links_.size());
        l.dimension = static_cast<std::uint16_t>(base_dim(l.base) + l.joint_dofs);
        l.stride = static_cast<std::uint16_t>(base_stride(l.base) + l.joint_dofs);
        l.full = true;
        levels.push_back({std::move(l), nullptr});
    }
    std::stable_sort(levels.begin(), levels.end(), [](const Pending& x, const Pending& y) {
        if (x.level.full != y.level.full) return y.level.full;
        if (x.level.dimension != y.level.dimension) return x.level.dimension < y.level.dimension;
        return x.level.links < y.level.links;
    });
    bool ok = true;
    for (std::size_t i = 0; i + 1 < levels.size(); ++i) {
        const Level& a = levels[i].level;
        const Level& n = levels[i + 1].level;
        if (a.dimension == n.dimension) {
            const Quotient* q = levels[i].q ? levels[i].q : levels[i + 1].q;
            error(q->span, "quotients " + quote(a.name) + " and " + quote(n.name) + " have the same dimension " + std::to_string(a.dimension),
                  n.full ? "the links it removes have only fixed joints; a quotient must remove a degree of freedom"
                         : "the links between them have only fixed joints; keep one of the two");
            ok = false;
        }
    }
    if (!ok) return false;
    // Bodies: keep-levels use a prefix; position levels get their own ball appended.
    for (Pending& p : levels) {
        Level& l = p.level;
        if (l.base == BaseMode::R2 || l.base == BaseMode::R3) {
            const Quotient& q = *p.q;
            for (const Pending& other : levels) {
                if (&other == &p || other.level.base == BaseMode::R2 || other.level.base == BaseMode::R3) continue;
                const double fit = fit_radius(body_end(other.level.links));
                if (q.radius > fit) {
                    const char* ball = plane_ ? "disk" : "sphere";
                    error(q.span, "`" + q.name + " = position " + ball + " " + fmt(q.radius) + "` is not a simplification of " +
                                      quote(other.level.name) + ": the " + ball + " at the base origin does not fit inside a body of the base",
                          fit > 0 ? "a collision of the smaller robot must imply one of the larger (admissible nesting); a " +
                                        std::string(ball) + " of radius at most " + fmt(fit) + " fits"
                                  : "a collision of the smaller robot must imply one of the larger (admissible nesting); "
                                    "no body of the base contains the base origin: give the base a `body` around its origin");
                    ok = false;
                    break;
                }
            }
            Bodies& bb = model_.bodies;
            l.body_begin = static_cast<std::uint32_t>(bb.size());
            bb.frame.push_back(0);
            bb.kind.push_back(ShapeKind::Sphere);
            bb.local.push_back({});
            bb.half.push_back({});
            bb.radius.push_back(q.radius);
            bb.name.push_back(q.name + (plane_ ? ".disk" : ".sphere"));
            l.body_end = l.body_begin + 1;
        } else {
            l.body_begin = 0;
            l.body_end = body_end(l.links);
        }
        fill_bounds(l);
    }
    if (!ok) return false;
    // Self pairs ordered by their later body, so that each keep-level's pairs are a prefix.
    // Adjacency counts only frames that carry bodies: two links joined through bodiless
    // links (stacked joints, as in a spherical wrist) meet at their common joint by
    // construction, so checking them would put every configuration in collision.
    std::vector<int> bodied_rank(ch.links() + 1, -1);
    int bodied = 0;
    for (std::uint32_t i = 0; i < full_bodies; ++i)
        if (bodied_rank[b.frame[i]] < 0) bodied_rank[b.frame[i]] = bodied++;
    SelfPairs& sp = model_.self_pairs;
    if (ch.self_collision) {
        // Bodies are sorted by frame, so the ranks never decrease along them and the partners
        // of body j (rank more than one below j's) are the bodies before rank_begin[rank - 1].
        std::vector<std::uint32_t> rank_begin(static_cast<std::size_t>(bodied) + 1, full_bodies);
        for (std::uint32_t i = full_bodies; i-- > 0;) rank_begin[static_cast<std::size_t>(bodied_rank[b.frame[i]])] = i;
        const auto partners = [&](std::uint32_t j) -> std::uint32_t {
            const int r = bodied_rank[b.frame[j]];
            return r < 2 ? 0 : rank_begin[static_cast<std::size_t>(r - 1)];
        };
        std::size_t total = 0;
        for (std::uint32_t j = 0; j < full_bodies; ++j) total += partners(j);
        sp.a.resize(total);
        sp.b.resize(total);
        std::size_t k = 0;
        for (std::uint32_t j = 0; j < full_bodies; ++j)
            for (std::uint32_t i = 0, end = partners(j); i < end; ++i, ++k) {
                sp.a[k] = i;
                sp.b[k] = j;
            }
    }
    for (Pending& p : levels) {
        Level& l = p.level;
        if (l.base == BaseMode::R2 || l.base == BaseMode::R3) continue;
        l.pair_begin = 0;
        l.pair_end = static_cast<std::uint32_t>(std::lower_bound(sp.b.begin(), sp.b.end(), l.body_end) - sp.b.begin());
    }
    for (Pending& p : levels) model_.levels.push_back(std::move(p.level));
    model_.robot_name = robot_name_;
    return true;
}

}  // namespace qs::dsl::check
