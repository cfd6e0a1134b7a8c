// The problem: start, goal, sequences and planner settings.
#include "dsl/checker.hpp"
#include "engine/core/setting_names.hpp"

namespace qs::dsl::check {

bool Checker::configuration(Cursor& c, NodeId word, std::vector<double>& out) {
    const Tree& t = *c.t;
    const Chain& ch = model_.chain;
    const Level& full = model_.full_level();
    std::vector<std::string> names;
    if (ch.base == BaseKind::Planar) names = {"x", "y", "theta"};
    if (ch.base == BaseKind::Spatial) names = {"x", "y", "z", "roll", "pitch", "yaw"};
    for (std::size_t j = 0; j < ch.links(); ++j)
        if (ch.joint_kind[j] != JointKind::Fixed) names.push_back(ch.link_name[j]);
    const NodeId vn = c.peek();
    std::vector<Span> spans;
    auto v = values(c, word, "a configuration", 0, &spans);
    if (!v) return false;
    const std::string what(t.text_of(word));
    // `start (90 deg, 0) rest 0`: the remaining values, so that one file serves every link count.
    if (c.peek_word() == Kw::Rest) {
        const NodeId rw = c.next();
        const NodeId rn = c.peek();
        const auto fill = number(c, rw, "the value of the remaining coordinates");
        if (!fill) return false;
        if (v->size() >= names.size()) {
            error(t.span(rw), what + " already has " + std::to_string(v->size()) + " values, all that robot " + quote(robot_name_) +
                                  " has; `rest` would fill none",
                  "remove `rest` and its value");
            return false;
        }
        v->resize(names.size(), *fill);
        spans.resize(names.size(), t.span(rn));
    }
    if (v->size() != names.size()) {
        std::string list;
        for (std::size_t i = 0; i < names.size(); ++i) list += (i ? ", " : "") + names[i];
        error(t.span(vn), what + " has " + std::to_string(v->size()) + " values; robot " + quote(robot_name_) + " needs " +
                              std::to_string(names.size()),
              "the order is (" + list + ")" + (ch.links() > full.joint_dofs ? "; fixed joints take no value" : ""));
        return false;
    }
    const std::size_t nb = ch.base == BaseKind::Planar ? 3 : ch.base == BaseKind::Spatial ? 6 : 0;
    const double plo[] = {ch.position_lower.x, ch.position_lower.y, ch.position_lower.z};
    const double phi[] = {ch.position_upper.x, ch.position_upper.y, ch.position_upper.z};
    const std::size_t npos = ch.base == BaseKind::Planar ? 2 : ch.base == BaseKind::Spatial ? 3 : 0;
    auto outside = [&](std::size_t i, double lo, double hi, const char* kind) {
        const double x = (*v)[i];
        if (x >= lo - 1e-9 && x <= hi + 1e-9) return false;
        error(spans[i], what + " is outside the " + kind + ": " + names[i] + " = " + fmt(x) + " is not in [" + fmt(lo) + ", " + fmt(hi) + "]",
              std::string(kind) == "bounds" ? "the base's bounds default to the world's" : "");
        return true;
    };
    for (std::size_t i = 0; i < npos; ++i)
        if (outside(i, plo[i], phi[i], "bounds")) return false;
    out.clear();
    if (ch.base == BaseKind::Planar) {
        out = {(*v)[0], (*v)[1], std::remainder((*v)[2], 2 * kPi)};
    } else if (ch.base == BaseKind::Spatial) {
        const Quat q = quat_from_rpy((*v)[3], (*v)[4], (*v)[5]);
        out = {(*v)[0], (*v)[1], (*v)[2], q.x, q.y, q.z, q.w};
    }
    std::size_t i = nb;
    for (std::size_t j = 0; j < ch.links(); ++j) {
        if (ch.joint_kind[j] == JointKind::Fixed) continue;
        double x = (*v)[i];
        if (ch.joint_kind[j] == JointKind::Continuous) x = std::remainder(x, 2 * kPi);
        else if (outside(i, ch.joint_lower[j], ch.joint_upper[j], "joint limits")) return false;
        else x = std::clamp(x, ch.joint_lower[j], ch.joint_upper[j]);
        out.push_back(x);
        ++i;
    }
    return true;
}

void Checker::problem(const Deferred& d) {
    const Tree& t = *d.tree;
    Cursor c = enter(d);
    const auto blk = block(c, c.items[0], "the problem");
    if (!blk || !end_of(c, "the problem's block")) return;
    Problem& pr = model_.problem;
    Settings& s = pr.settings;
    bool have_start = false, have_goal = false;
    Span goal_span;
    std::vector<Kw> seen;
    std::vector<std::string_view> level_names;
    for (const Level& l : model_.levels) level_names.push_back(l.name);
    const std::vector<Kw> allowed = {Kw::Robot, Kw::Start, Kw::Goal, Kw::Sequence, Kw::Range, Kw::GoalBias,
                                     Kw::Resolution, Kw::Time, Kw::Iterations, Kw::Seed, Kw::Simplify,
                                     Kw::FiberBase, Kw::Extend, Kw::Motion, Kw::Clearance, Kw::Restart};
    NodeId restart_none = kNoNode;  // `restart none`, refused with `sequence auto`
    // After a range or resolution value: `per level` (a fraction of each level's own extent) or
    // `of full` (of the full space's extent, on every level). The words are ordinary names.
    // False on an error; `scope` is left alone when neither follows.
    const auto scope_words = [&](Cursor& p, const std::string& what, Scope& scope) {
        if (p.peek_kind() != NodeKind::Name) return true;
        const std::string_view first = t.text_of(p.peek());
        if (first != "per" && first != "of") return true;
        const NodeId fw = p.next();
        const std::string_view want = first == "per" ? "level" : "full";
        if (p.peek_kind() != NodeKind::Name || t.text_of(p.peek()) != want) {
            error(p.done() ? item_span(p, fw) : t.span(p.peek()), "expected `" + std::string(want) + "` after `" + std::string(first) + "`",
                  what + " is a fraction `per level` (of each level's own extent) or `of full` (of the full space's extent)");
            return false;
        }
        p.next();
        scope = first == "per" ? Scope::Level : Scope::Full;
        return true;
    };
    // A setting whose value is one of a few names, read by `parse`.
    const auto named_value = [&](Cursor& p, NodeId w, auto parse, auto& target, const std::string& message,
                                 const std::string& help) {
        const auto v = p.peek_kind() == NodeKind::Name ? parse(t.text_of(p.peek())) : std::nullopt;
        if (!v) {
            error(p.done() ? item_span(p, w) : t.span(p.peek()), message, help);
            return false;
        }
        p.next();
        target = *v;
        return true;
    };
    const bool intact = clauses(t, *blk, [] { return std::string_view("the problem"); }, allowed, [&](Cursor& p, NodeId w) {
        const Kw k = t.word(w);
        if (k != Kw::Sequence) {
            if (std::find(seen.begin(), seen.end(), k) != seen.end()) {
                error(t.span(w), quote(text(k)) + " is given twice in the problem");
                return false;
            }
            seen.push_back(k);
        }
        switch (k) {
            case Kw::Robot:
                if (p.peek_kind() == NodeKind::Name) {
                    p.next();  // chosen earlier
                    return true;
                }
                return name(p, w, "a robot name").has_value();
            case Kw::Start:
                have_start = configuration(p, w, pr.start);
                start_at_ = {t.span(w).file, t.span(w).begin, t.span(p.items[p.i - 1]).end};
                return have_start;
            case Kw::Goal:
                goal_span = p.done() ? item_span(p, w) : t.span(p.peek());
                have_goal = configuration(p, w, pr.goal);
                goal_at_ = {t.span(w).file, t.span(w).begin, t.span(p.items[p.i - 1]).end};
                return have_goal;
            case Kw::Sequence: return sequence(p, w, level_names);
            case Kw::Range: {
                const NodeId n = p.peek();
                const auto v = positive(p, w, "the range", true);
                if (!v) return false;
                Scope scope = Scope::Level;
                const bool fraction = p.peek_kind() == NodeKind::Name &&
                                      (t.text_of(p.peek()) == "per" || t.text_of(p.peek()) == "of");
                if (!scope_words(p, "the range", scope)) return false;
                if (!fraction) {
                    s.range = *v;  // absolute (0: the default fraction of each level's extent)
                    return true;
                }
                if (*v <= 0 || *v > 1) {
                    error(t.span(n), "a range fraction is above 0 and at most 1, found " + fmt(*v), "OMPL's default is 0.2");
                    return false;
                }
                s.range = 0;
                s.range_fraction = *v;
                s.range_scope = scope;
                return true;
            }
            case Kw::GoalBias: {
                const NodeId n = p.peek();
                const auto v = number(p, w, "the goal bias");
                if (!v) return false;
                if (*v < 0 || *v > 1) {
                    error(t.span(n), "the goal bias is a probability from 0 to 1, found " + fmt(*v));
                    return false;
                }
                s.goal_bias = *v;
                return true;
            }
            case Kw::Resolution: {
                const NodeId n = p.peek();
                const auto v = number(p, w, "the resolution");
                if (!v) return false;
                if (*v <= 0 || *v > 1) {
                    error(t.span(n), "the resolution is a fraction of the level's extent, above 0 and at most 1, found " + fmt(*v),
                          "OMPL's default is 0.01");
                    return false;
                }
                s.resolution = *v;
                return scope_words(p, "the resolution", s.resolution_scope);
            }
            case Kw::Time: {
                const auto v = positive(p, w, "the time limit");
                if (!v) return false;
                double scale = 1;
                if (p.peek_word() == Kw::Ms) scale = 1e-3;
                if (p.peek_word() == Kw::Ms || p.peek_word() == Kw::S) p.next();
                s.time_limit = *v * scale;
                return true;
            }
            case Kw::Iterations: {
                const auto v = integer(p, w, "the iteration limit", 0, kMaxInteger);
                if (v) s.iteration_limit = static_cast<std::uint64_t>(*v);
                return v.has_value();
            }
            case Kw::Seed: {
                const auto v = integer(p, w, "the seed", 0, kMaxInteger);
                if (v) s.seed = static_cast<std::uint64_t>(*v);
                return v.has_value();
            }
            // The values are ordinary names (`vertex`, `edge`, `whole`, `partial`): reserving
            // them would take common words from every file.
            case Kw::FiberBase:
                return named_value(p, w, parse_fiber_base, s.fiber_base, "expected `vertex` or `edge` after `fiber_base`",
                                   "vertex: a random node of the tree below (the paper); edge: a random point on one of its edges");
            case Kw::Extend:
                return named_value(p, w, parse_extend, s.extend, "expected `whole` or `partial` after `extend`",
                                   "whole: keep a step only when all of it is free (the paper); partial: keep its free part");
            case Kw::Motion: {
                // `resolution` is also a keyword (the setting), so it is matched as a word here.
                const Kw v = p.peek_word();
                if (v == Kw::Resolution) {
                    p.next();
                    s.motion = Motion::Resolution;
                    return true;
                }
                return named_value(p, w, parse_motion, s.motion, "expected `certified` or `resolution` after `motion`",
                                   "certified: every edge proven free along its whole length (the default); "
                                   "resolution: states checked a resolution apart, as OMPL does");
            }
            case Kw::Clearance: {
                const auto v = positive(p, w, "the clearance", true);
                if (v) {
                    s.clearance = *v;
                    clearance_at_ = t.span(w);
                }
                return v.has_value();
            }
            case Kw::Restart: {
                const std::string_view kind = p.peek_kind() == NodeKind::Name ? t.text_of(p.peek()) : std::string_view();
                if (kind != "luby" && kind != "none") {
                    error(p.done() ? item_span(p, w) : t.span(p.peek()), "expected `luby` or `none` after `restart`",
                          "`restart luby 1000` restarts after 1000, 1000, 2000, 1000, 1000, 2000, 4000, ... iterations");
                    return false;
                }
                const NodeId kw = p.next();
                if (kind == "none") {
                    s.restart = RestartKind::None;
                    restart_none = kw;
                    return true;
                }
                const std::string unit_help = "the unit is the first restart's budget in iterations, e.g. `restart luby 1000`";
                if (p.done()) {
                    error(item_span(p, kw), "expected the restart unit (iterations) after `luby`", unit_help);
                    return false;
                }
                const NodeId un = p.peek();
                const auto v = number(p, kw, "the restart unit (iterations)");
                if (!v) return false;
                if (*v != std::floor(*v) || *v < 1 || *v > kMaxInteger) {
                    error(t.span(un), "the restart unit must be a whole number of iterations, at least 1, found " + fmt(*v), unit_help);
                    return false;
                }
                s.restart = RestartKind::Luby;
                s.restart_unit = static_cast<std::uint64_t>(*v);
                return true;
            }
            default: {
                const Kw v = p.peek_word();
                if (v != Kw::On && v != Kw::Off) {
                    error(p.done() ? item_span(p, w) : t.span(p.peek()), "expected `on` or `off` after `simplify`");
                    return false;
                }
                p.next();
                s.simplify = v == Kw::On;
                return true;
            }
        }
    });
    if (!intact) return;
    if (s.clearance > 0 && s.motion == Motion::Resolution)
        error(clearance_at_, "a clearance needs `motion certified`: states checked a resolution apart prove no distance",
              "remove `motion resolution`, or the clearance");
    if (pr.auto_sequence && restart_none != kNoNode)
        error(t.span(restart_none), "`sequence auto` interleaves its candidates by restarts; `restart none` leaves it none",
              "remove `restart none` (auto then restarts on its default schedule), or write `restart luby UNIT`");
    if (have_start && have_goal && pr.start == pr.goal)
        error(goal_span, "the goal equals the start: there is nothing to plan");
    if (!have_start && std::find(seen.begin(), seen.end(), Kw::Start) == seen.end())
        error(t.span(c.items[0]), "the problem has no `start`");
    if (!have_goal && std::find(seen.begin(), seen.end(), Kw::Goal) == seen.end())
        error(t.span(c.items[0]), "the problem has no `goal`");
    if (pr.sequences.empty()) {
        Sequence q;
        q.levels = {static_cast<std::uint16_t>(model_.levels.size() - 1)};
        q.name = "QRRT_(" + std::to_string(model_.full_level().dimension) + ")";
        pr.sequences.push_back(std::move(q));
        pr.default_sequence = true;
    }
}

bool Checker::sequence(Cursor& c, NodeId word, const std::vector<std::string_view>& level_names) {
    const Tree& t = *c.t;
    Sequence q;
    const auto items = c.items;
    // `sequence auto`: the portfolio (engine/planner/portfolio.hpp), unless a level is named so.
    const bool auto_is_level = std::find(level_names.begin(), level_names.end(), "auto") != level_names.end();
    if (!auto_is_level && c.i + 1 == items.size() && t.kind_of(items[c.i]) == NodeKind::Name && t.text_of(items[c.i]) == "auto") {
        const NodeId n = c.next();
        if (model_.problem.auto_sequence) {
            error(t.span(n), "`sequence auto` is given twice in the problem");
            return false;
        }
        model_.problem.auto_sequence = true;
        return true;
    }
    // `sequence NAME = L...` or `sequence L...`
    if (c.i + 1 < items.size() && t.kind_of(items[c.i + 1]) == NodeKind::Punct &&
        static_cast<Tok>(t.op_of(items[c.i + 1])) == Tok::Equals) {
        const NodeId nn = c.peek();
        const auto nm = name(c, word, "a sequence name");
        if (!nm) return false;
        if (*nm == "auto") {
            error(t.span(nn), "`auto` names the sequence portfolio; a sequence cannot take that name", "choose another name");
            return false;
        }
        q.name = std::string(*nm);
        c.next();
    }
    if (c.done()) {
        error(item_span(c, c.items[c.i - 1]), "expected the sequence's levels, ending with " + quote(robot_name_));
        return false;
    }
    std::vector<NodeId> nodes;
    while (!c.done()) {
        const NodeId n = c.peek();
        if (t.kind_of(n) != NodeKind::Name) {
            error(t.span(n), "expected a level name, found " + describe_item(t, n),
                  "the levels are " + [&] {
                      std::string s;
                      for (std::size_t i = 0; i < level_names.size(); ++i) {
                          if (i) s += ' ';
                          s += level_names[i];
                      }
                      return s;
                  }());
            return false;
        }
        c.next();
        const std::string_view s = t.text_of(n);
        const auto it = std::find(level_names.begin(), level_names.end(), s);
        if (it == level_names.end()) {
            error(t.span(n), "unknown level " + quote(s), did_you_mean(s, level_names));
            return false;
        }
        const auto li = static_cast<std::uint16_t>(it - level_names.begin());
        if (!q.levels.empty() && li <= q.levels.back()) {
            const Level& prev = model_.levels[q.levels.back()];
            const Level& cur = model_.levels[li];
            error(t.span(n), li == q.levels.back() ? "level " + quote(s) + " is listed twice"
                                                    : quote(s) + " (dimension " + std::to_string(cur.dimension) + ") cannot follow " +
                                                          quote(prev.name) + " (dimension " + std::to_string(prev.dimension) + ")",
                  "a sequence lists simplifications from the smallest up, each nested in the next");
            return false;
        }
        q.levels.push_back(li);
        nodes.push_back(n);
    }
    if (q.levels.back() + 1u != model_.levels.size()) {
        error(t.span(nodes.back()), "a sequence must end with the full robot " + quote(robot_name_),
              "append `" + robot_name_ + "`");
        return false;
    }
    if (q.name.empty()) {
        q.name = "QRRT_(";
        for (std::size_t i = 0; i < q.levels.size(); ++i)
            q.name += (i ? "," : "") + std::to_string(model_.levels[q.levels[i]].dimension);
        q.name += ")";
    }
    for (const Sequence& o : model_.problem.sequences)
        if (o.name == q.name) {
            error(t.span(word), "a second sequence named " + quote(q.name),
                  o.levels == q.levels ? "it lists the same levels; say it once" : "name it: `sequence NAME = ...`");
            return false;
        }
    model_.problem.sequences.push_back(std::move(q));
    return true;
}

}  // namespace qs::dsl::check
