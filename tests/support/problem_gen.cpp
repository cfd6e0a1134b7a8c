// The problem generator (problem_gen.hpp): drawing, then the `.qs` writer, then feature counts.
#include "tests/support/problem_gen.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "tests/support/problem_check.hpp"

namespace qs::gen {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string num(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v == 0 ? 0.0 : v);
    return buf;
}

std::string vec(const V3& v, bool space) {
    return "(" + num(v[0]) + ", " + num(v[1]) + (space ? ", " + num(v[2]) : "") + ")";
}

V3 rand_vec(GenRng& r, double lo, double hi, bool space) {
    return {r.uniform(lo, hi), r.uniform(lo, hi), space ? r.uniform(lo, hi) : 0.0};
}

V3 rand_rpy(GenRng& r, bool space) {
    if (!space) return {0, 0, r.uniform(-kPi, kPi)};
    return {r.uniform(-kPi, kPi), r.uniform(-kPi / 2, kPi / 2), r.uniform(-kPi, kPi)};
}

// A body or obstacle shape of about `scale` metres.
GenShape rand_shape(GenRng& r, bool space, double scale, bool obstacle) {
    GenShape s;
    const std::size_t k = r.below(obstacle ? 3 : 5);
    if (k == 0) {
        s.kind = Shape::Box;
        s.size = rand_vec(r, 0.15 * scale, scale, space);
        if (!space) s.size[2] = 1.0;  // the docs' z half extent 0.5
        s.has_at = obstacle || r.chance(0.6);
        if (s.has_at) s.at = rand_vec(r, -0.5 * scale, 0.8 * scale, space);
        s.has_rot = r.chance(0.6);
        if (s.has_rot) s.rpy = rand_rpy(r, space);
    } else if (k == 1) {
        s.kind = Shape::Sphere;
        s.radius = r.uniform(0.1 * scale, 0.5 * scale);
        s.has_at = obstacle || r.chance(0.5);
        if (s.has_at) s.at = rand_vec(r, -0.5 * scale, 0.8 * scale, space);
    } else {
        s.kind = Shape::Capsule;
        s.by_length = !obstacle && k == 2;
        s.radius = obstacle && r.chance(0.1) ? 0.0 : r.uniform(0.03 * scale, 0.25 * scale);
        if (s.by_length) {
            s.to = {r.uniform(0.3 * scale, scale), 0, 0};
        } else {
            s.from = rand_vec(r, -0.6 * scale, 0.9 * scale, space);
            s.to = rand_vec(r, -0.6 * scale, 0.9 * scale, space);
            if (s.radius == 0 && std::hypot(s.to[0] - s.from[0], s.to[1] - s.from[1], s.to[2] - s.from[2]) < 1e-3)
                s.radius = 0.05 * scale;
        }
    }
    return s;
}

GenOffset rand_offset(GenRng& r, bool space, double len) {
    GenOffset o;
    o.given = r.chance(0.9);
    if (!o.given) return o;
    o.scalar = r.chance(0.5);
    o.t = o.scalar ? V3{r.uniform(0.3 * len, len), 0, 0} : rand_vec(r, -0.5 * len, len, space);
    o.has_rot = r.chance(space ? 0.5 : 0.3);
    if (o.has_rot) o.rpy = rand_rpy(r, space);
    return o;
}

GenJoint rand_joint(GenRng& r, bool space, bool ompl) {
    GenJoint j;
    const double u = r.uniform(0, 1);
    j.kind = u < 0.72 ? Joint::Revolute : u < 0.86 ? Joint::Continuous : Joint::Fixed;
    if (ompl && j.kind == Joint::Continuous) j.kind = Joint::Revolute;
    if (space) {
        const std::size_t a = r.below(5);
        if (a < 3) {
            j.axis_name = "xyz"[a];
            j.axis = {a == 0 ? 1.0 : 0.0, a == 1 ? 1.0 : 0.0, a == 2 ? 1.0 : 0.0};
        } else if (a == 3) {
            j.axis_name = 'v';
            do j.axis = rand_vec(r, -1, 1, true);
            while (std::hypot(j.axis[0], j.axis[1], j.axis[2]) < 0.2);
        }
    } else if (r.chance(0.3)) {
        j.axis_name = 'z';
    }
    if (j.kind != Joint::Revolute) return j;
    const std::size_t kind = r.below(ompl ? 3 : 5);
    if (kind == 0) {  // small
        const double c = r.uniform(-1, 1), w = r.uniform(0.05, 0.4);
        j.lower = c - w, j.upper = c + w;
    } else if (kind == 1) {  // asymmetric
        j.lower = -r.uniform(0.1, 3), j.upper = r.uniform(0.1, 1.5);
        if (r.chance(0.5)) std::swap(j.lower, j.upper), j.lower = -j.lower, j.upper = -j.upper;
    } else if (kind == 2) {  // general
        j.lower = r.uniform(-3, 3), j.upper = j.lower + r.uniform(0.1, 3);
    } else if (kind == 3) {  // the full circle
        if (r.chance(0.5)) {
            j.limits_text = "(-pi, pi)", j.lower = -kPi, j.upper = kPi;
        } else {
            j.limits_text = "(-180 deg, 180 deg)", j.lower = -(180 * (kPi / 180)), j.upper = 180 * (kPi / 180);
        }
    } else {  // two turns
        if (r.chance(0.5)) {
            j.limits_text = "(-2 * pi, 2 * pi)", j.lower = -(2 * kPi), j.upper = 2 * kPi;
        } else {
            j.limits_text = "(-360 deg, 360 deg)", j.lower = -(360 * (kPi / 180)), j.upper = 360 * (kPi / 180);
        }
    }
    if (j.limits_text.empty()) j.limits_text = "(" + num(j.lower) + ", " + num(j.upper) + ")";
    return j;
}

int base_dim(const GenProblem& p) {
    return p.base.kind == Base::Fixed ? 0 : p.base.kind == Base::Planar ? 3 : 6;
}

int movable_prefix(const GenProblem& p, int links) {
    int m = 0;
    for (int i = 0; i < links; ++i) m += p.links[static_cast<std::size_t>(i)].joint.kind != Joint::Fixed;
    return m;
}

// The largest ball at the base origin inside a base body, by this generator's own rule (bodies
// centred at the origin only): 0 when there is none.
double position_fit(const GenProblem& p) {
    double fit = 0;
    for (const GenShape& s : p.base.bodies) {
        if (s.kind == Shape::Sphere && !s.has_at) fit = std::max(fit, s.radius);
        if (s.kind == Shape::Box && !s.has_at)
            fit = std::max(fit, 0.5 * std::min({s.size[0], s.size[1], p.space ? s.size[2] : s.size[0]}));
        if (s.kind == Shape::Capsule && s.by_length) fit = std::max(fit, s.radius);
    }
    return fit;
}

GenProblem draw(GenRng& r, const GenOptions& opt) {
    GenProblem p;
    p.space = r.chance(0.5);
    for (int a = 0; a < (p.space ? 3 : 2); ++a) {
        p.world_lower[static_cast<std::size_t>(a)] = -r.uniform(1.5, 4);
        p.world_upper[static_cast<std::size_t>(a)] = r.uniform(1.5, 4);
    }
    const double u = r.uniform(0, 1);
    p.base.kind = u < 0.4 ? Base::Fixed : p.space ? Base::Spatial : Base::Planar;
    const int n = 1 + static_cast<int>(r.below(static_cast<std::size_t>(opt.max_links)));
    const double len = 0.5 * std::min(1.0, 5.0 / n);

    GenBase& b = p.base;
    if (b.kind == Base::Fixed) {
        b.has_at = r.chance(0.7);
        if (b.has_at) b.at = rand_vec(r, -1, 1, p.space);
        b.has_rot = r.chance(0.5);
        if (b.has_rot) b.rpy = rand_rpy(r, p.space);
    } else {
        b.has_bounds = r.chance(0.4);
        for (int a = 0; a < 3; ++a) {
            const auto i = static_cast<std::size_t>(a);
            const double w = p.world_upper[i] - p.world_lower[i];
            b.lower[i] = p.world_lower[i] + (b.has_bounds ? r.uniform(0, 0.3) * w : 0);
            b.upper[i] = p.world_upper[i] - (b.has_bounds ? r.uniform(0, 0.3) * w : 0);
        }
    }
    for (std::size_t k = 0, nb = r.below(3); k < nb; ++k) b.bodies.push_back(rand_shape(r, p.space, len, false));
    b.next = rand_offset(r, p.space, len);

    int group = 0;
    for (int i = 0; i < n;) {
        GenLink l;
        l.joint = rand_joint(r, p.space, opt.ompl_compatible);
        const std::size_t nb = r.chance(0.2) ? 0 : 1 + r.below(3);
        for (std::size_t k = 0; k < nb; ++k) l.bodies.push_back(rand_shape(r, p.space, len, false));
        l.next = rand_offset(r, p.space, len);
        const int copies = r.chance(0.12) && n - i >= 2 ? 2 + static_cast<int>(r.below(static_cast<std::size_t>(std::min(3, n - i - 1)))) : 1;
        for (int c = 0; c < copies; ++c, ++i) {
            GenLink lc = l;
            if (copies > 1) {
                lc.repeat_group = group;
                lc.name = "g" + std::to_string(group) + "_" + std::to_string(c + 1);
            } else {
                lc.name = "l" + std::to_string(i + 1);
            }
            p.links.push_back(lc);
        }
        if (copies > 1) ++group;
    }
    // A fixed base needs a movable joint; a robot needs a body.
    if (b.kind == Base::Fixed && movable_prefix(p, n) == 0) {
        GenJoint& j = p.links.back().joint;
        p.links.back().repeat_group = -1;
        p.links.back().name = "l" + std::to_string(n);
        do j = rand_joint(r, p.space, opt.ompl_compatible);
        while (j.kind != Joint::Revolute);
    }
    bool bodies = !b.bodies.empty();
    for (const GenLink& l : p.links) bodies = bodies || !l.bodies.empty();
    if (!bodies) b.bodies.push_back(rand_shape(r, p.space, len, false));

    p.self_collision = opt.obstacles ? r.chance(0.7) : false;
    p.write_self_collision = !p.self_collision || r.chance(0.3);

    if (opt.obstacles) {
        const double extent = std::min(p.world_upper[0] - p.world_lower[0], p.world_upper[1] - p.world_lower[1]);
        for (std::size_t k = 0, no = r.below(static_cast<std::size_t>(opt.max_obstacles) + 1); k < no; ++k) {
            GenShape s = rand_shape(r, p.space, 0.15 * extent, true);
            const V3 c{r.uniform(p.world_lower[0], p.world_upper[0]), r.uniform(p.world_lower[1], p.world_upper[1]),
                       p.space ? r.uniform(p.world_lower[2], p.world_upper[2]) : 0.0};
            for (std::size_t a = 0; a < 3; ++a) s.at[a] += c[a], s.from[a] += c[a], s.to[a] += c[a];
            p.obstacles.push_back(s);
        }
    }

    // Quotients of distinct dimensions below the full one.
    const int full = p.full_dimension();
    std::vector<int> used{full};
    for (int k = b.kind == Base::Fixed ? 1 : 0; k < n; ++k) {
        if (!r.chance(0.35)) continue;
        const int d = base_dim(p) + movable_prefix(p, k);
        if (d == 0 || std::find(used.begin(), used.end(), d) != used.end()) continue;
        used.push_back(d);
        GenQuotient q;
        q.name = "Q" + std::to_string(k);
        q.keep = k;
        q.by_names = k > 0 && r.chance(0.3);
        q.dimension = d;
        p.quotients.push_back(q);
    }
    if (b.kind != Base::Fixed && position_fit(p) > 0 && r.chance(0.6)) {
        GenQuotient q;
        q.name = "P";
        q.position = true;
        q.radius = position_fit(p) * r.uniform(0.3, 0.95);
        q.dimension = p.space ? 3 : 2;
        p.quotients.push_back(q);
    }
    std::vector<const GenQuotient*> chosen;
    for (const GenQuotient& q : p.quotients)
        if (r.chance(0.7)) chosen.push_back(&q);
    std::sort(chosen.begin(), chosen.end(), [](const GenQuotient* x, const GenQuotient* y) { return x->dimension < y->dimension; });
    std::vector<std::string> seq;
    for (const GenQuotient* q : chosen) seq.push_back(q->name);
    seq.push_back(p.robot_name());
    p.sequences.push_back(seq);
    p.sequence_names.push_back(r.chance(0.5) ? "main" : "");
    if (seq.size() > 1 && r.chance(0.5)) {
        p.sequences.push_back({p.robot_name()});
        p.sequence_names.push_back("direct");
    }
    p.plan_seed = 1 + r.below(1000000);
    p.simplify = r.chance(0.8);
    if (r.chance(0.15)) p.fiber_base = "edge";
    if (r.chance(0.15)) p.extend = "partial";
    return p;
}

// Written coordinates of a random configuration within limits and bounds.
std::vector<double> rand_config(GenRng& r, const GenProblem& p) {
    std::vector<double> q;
    if (p.base.kind != Base::Fixed) {
        for (int a = 0; a < (p.space ? 3 : 2); ++a)
            q.push_back(r.uniform(p.base.lower[static_cast<std::size_t>(a)], p.base.upper[static_cast<std::size_t>(a)]));
        const V3 rpy = rand_rpy(r, p.space);
        if (p.space) q.insert(q.end(), rpy.begin(), rpy.end());
        else q.push_back(rpy[2]);
    }
    for (const GenLink& l : p.links) {
        if (l.joint.kind == Joint::Fixed) continue;
        q.push_back(l.joint.kind == Joint::Continuous ? r.uniform(-kPi, kPi) : r.uniform(l.joint.lower, l.joint.upper));
    }
    return q;
}

bool free_config(ProblemChecker& c, const GenProblem& p, const std::vector<double>& q) {
    const std::vector<double> s = c.storage(q);
    return c.check_state(s.data()).empty() && c.clearance(s.data()) >= kEndClearance;
    (void)p;
}

}  // namespace

std::uint64_t GenRng::next() {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

double GenRng::uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(next() >> 11) * 0x1.0p-53;
}

std::size_t GenRng::below(std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(next() % n); }

int GenProblem::movable() const { return movable_prefix(*this, static_cast<int>(links.size())); }
int GenProblem::full_dimension() const { return base_dim(*this) + movable(); }

GenProblem generate(std::uint64_t seed, const GenOptions& options) {
    for (std::uint64_t attempt = 0;; ++attempt) {
        GenRng r{seed * 0x100000001b3ull + attempt * 0x9e3779b97f4a7c15ull + (options.obstacles ? 0 : 7) +
                 (options.ompl_compatible ? 13 : 0)};
        GenProblem p = draw(r, options);
        p.seed = seed;
        p.mode = !options.obstacles ? "free" : options.ompl_compatible ? "ompl" : "obstacles";
        ProblemChecker c(p);
        bool ok = false;
        for (int t = 0; t < 40 && !ok; ++t) {
            p.start = rand_config(r, p);
            ok = free_config(c, p, p.start);
        }
        if (!ok) continue;
        ok = false;
        for (int t = 0; t < 40 && !ok; ++t) {
            p.goal = rand_config(r, p);
            ok = free_config(c, p, p.goal) && !c.same(c.storage(p.start).data(), c.storage(p.goal).data(), 1e-6);
        }
        if (ok) return p;
    }
}

namespace {

std::string shape_text(const GenShape& s, bool space) {
    switch (s.kind) {
        case Shape::Box: {
            std::string t = "box size " + vec(s.size, space);
            if (s.has_at) t += " at " + vec(s.at, space);
            if (s.has_rot) t += space ? " rpy " + vec(s.rpy, true) : " rot " + num(s.rpy[2]);
            return t;
        }
        case Shape::Sphere: return std::string(space ? "sphere " : "disk ") + num(s.radius) + (s.has_at ? " at " + vec(s.at, space) : "");
        case Shape::Capsule:
            if (s.by_length) return "capsule " + num(s.to[0]) + " radius " + num(s.radius);
            return "capsule from " + vec(s.from, space) + " to " + vec(s.to, space) + " radius " + num(s.radius);
    }
    return {};
}

std::string offset_text(const GenOffset& o, bool space) {
    if (!o.given) return {};
    std::string t = "next " + (o.scalar ? num(o.t[0]) : vec(o.t, space));
    if (o.has_rot) t += space ? " rpy " + vec(o.rpy, true) : " rot " + num(o.rpy[2]);
    return t;
}

std::string link_body(const GenLink& l, bool space, const std::string& indent) {
    std::string t = indent + "joint ";
    const GenJoint& j = l.joint;
    t += j.kind == Joint::Revolute ? "revolute" : j.kind == Joint::Continuous ? "continuous" : "fixed";
    if (j.kind != Joint::Fixed && j.axis_name) t += j.axis_name == 'v' ? " " + vec(j.axis, true) : std::string(" ") + j.axis_name;
    if (j.kind == Joint::Revolute) t += " " + j.limits_text;
    t += "\n";
    for (const GenShape& s : l.bodies) t += indent + "body " + shape_text(s, space) + "\n";
    if (l.next.given) t += indent + offset_text(l.next, space) + "\n";
    return t;
}

std::string values(const std::vector<double>& v) {
    if (v.size() == 1) return num(v[0]);
    std::string t = "(";
    for (std::size_t i = 0; i < v.size(); ++i) t += (i ? ", " : "") + num(v[i]);
    return t + ")";
}

}  // namespace

std::string to_qs(const GenProblem& p) {
    const bool sp = p.space;
    std::string t = "# qsgen mode=" + p.mode + " seed=" + std::to_string(p.seed) + "\n";
    t += std::string("world ") + (sp ? "space" : "plane") + " {\n";
    t += "  bounds " + vec(p.world_lower, sp) + " " + vec(p.world_upper, sp) + "\n";
    for (std::size_t i = 0; i < p.obstacles.size(); ++i) {
        const GenShape& s = p.obstacles[i];
        const std::string name = "o" + std::to_string(i);
        if (s.kind == Shape::Box) {
            t += "  box " + name + " { at " + vec(s.at, sp) + " size " + vec(s.size, sp);
            if (s.has_rot) t += sp ? " rpy " + vec(s.rpy, true) : " rot " + num(s.rpy[2]);
            t += " }\n";
        } else if (s.kind == Shape::Sphere) {
            t += std::string("  ") + (sp ? "sphere " : "disk ") + name + " { at " + vec(s.at, sp) + " radius " + num(s.radius) + " }\n";
        } else {
            t += "  capsule " + name + " { from " + vec(s.from, sp) + " to " + vec(s.to, sp) + " radius " + num(s.radius) + " }\n";
        }
    }
    t += "}\n\nrobot " + p.robot_name() + " {\n";
    const GenBase& b = p.base;
    t += std::string("  base ") + (b.kind == Base::Fixed ? "fixed" : b.kind == Base::Planar ? "planar" : "spatial") + " {\n";
    if (b.has_at) t += "    at " + vec(b.at, sp) + "\n";
    if (b.has_rot) t += sp ? "    rpy " + vec(b.rpy, true) + "\n" : "    rot " + num(b.rpy[2]) + "\n";
    if (b.has_bounds) t += "    bounds " + vec(b.lower, sp) + " " + vec(b.upper, sp) + "\n";
    for (const GenShape& s : b.bodies) t += "    body " + shape_text(s, sp) + "\n";
    if (b.next.given) t += "    " + offset_text(b.next, sp) + "\n";
    t += "  }\n";
    for (std::size_t i = 0; i < p.links.size();) {
        const GenLink& l = p.links[i];
        if (l.repeat_group < 0) {
            t += "  link " + l.name + " {\n" + link_body(l, sp, "    ") + "  }\n";
            ++i;
            continue;
        }
        std::size_t e = i;
        while (e < p.links.size() && p.links[e].repeat_group == l.repeat_group) ++e;
        t += "  repeat " + std::to_string(e - i) + " link g" + std::to_string(l.repeat_group) + "_ {\n" + link_body(l, sp, "    ") + "  }\n";
        i = e;
    }
    if (p.write_self_collision) t += std::string("  self_collision ") + (p.self_collision ? "on" : "off") + "\n";
    t += "}\n";
    if (!p.quotients.empty()) {
        t += "\nquotients " + p.robot_name() + " {\n";
        for (const GenQuotient& q : p.quotients) {
            t += "  " + q.name + " = ";
            if (q.position) {
                t += std::string("position ") + (sp ? "sphere " : "disk ") + num(q.radius);
            } else if (q.by_names) {
                t += "keep";
                for (int k = 0; k < q.keep; ++k) t += " " + p.links[static_cast<std::size_t>(k)].name;
            } else {
                t += "keep " + std::to_string(q.keep) + " links";
            }
            t += "\n";
        }
        t += "}\n";
    }
    t += "\nproblem {\n";
    if (p.seed % 3 == 0) t += "  robot " + p.robot_name() + "\n";
    t += "  start " + values(p.start) + "\n";
    t += "  goal " + values(p.goal) + "\n";
    for (std::size_t s = 0; s < p.sequences.size(); ++s) {
        t += "  sequence " + (p.sequence_names[s].empty() ? "" : p.sequence_names[s] + " = ");
        for (std::size_t k = 0; k < p.sequences[s].size(); ++k) t += (k ? " " : "") + p.sequences[s][k];
        t += "\n";
    }
    t += "  iterations " + std::to_string(p.iterations) + "\n";
    t += "  seed " + std::to_string(p.plan_seed) + "\n";
    t += "  time " + num(p.time_s) + " s\n";
    if (!p.simplify) t += "  simplify off\n";
    if (!p.fiber_base.empty()) t += "  fiber_base " + p.fiber_base + "\n";
    if (!p.extend.empty()) t += "  extend " + p.extend + "\n";
    t += "}\n";
    return t;
}

void count_features(const GenProblem& p, std::vector<std::pair<std::string, long>>& counts) {
    std::map<std::string, long> m(counts.begin(), counts.end());
    ++m[p.space ? "world.space" : "world.plane"];
    ++m[std::string("base.") + (p.base.kind == Base::Fixed ? "fixed" : p.base.kind == Base::Planar ? "planar" : "spatial")];
    ++m["links." + std::to_string(p.links.size())];
    const auto shape = [&](const GenShape& s, const std::string& where) {
        const char* k = s.kind == Shape::Box ? (s.has_rot ? "box_rotated" : "box")
                        : s.kind == Shape::Sphere ? (p.space ? "sphere" : "disk")
                        : s.by_length ? "capsule_length" : s.radius == 0 ? "capsule_segment" : "capsule_from_to";
        ++m[where + "." + k];
    };
    for (const GenShape& s : p.obstacles) shape(s, "obstacle");
    for (const GenShape& s : p.base.bodies) shape(s, "body");
    for (const GenLink& l : p.links) {
        for (const GenShape& s : l.bodies) shape(s, "body");
        if (l.bodies.empty()) ++m["link.bodiless"];
        if (l.bodies.size() > 1) ++m["link.several_bodies"];
        if (l.repeat_group >= 0) ++m["link.in_repeat"];
        if (l.next.has_rot) ++m["next.rotated"];
        const GenJoint& j = l.joint;
        ++m[std::string("joint.") + (j.kind == Joint::Revolute ? "revolute" : j.kind == Joint::Continuous ? "continuous" : "fixed")];
        if (j.kind != Joint::Fixed) ++m[std::string("axis.") + (j.axis_name == 0 ? "default" : j.axis_name == 'v' ? "vector" : std::string(1, j.axis_name))];
        if (j.kind == Joint::Revolute) {
            const double span = j.upper - j.lower;
            ++m[span >= 4 * kPi - 1e-9 ? "limits.two_turns" : span >= 2 * kPi - 1e-9 ? "limits.full_circle"
                : span <= 0.8 ? "limits.small" : std::abs(j.upper + j.lower) > 0.2 ? "limits.asymmetric" : "limits.other"];
        }
    }
    for (const GenQuotient& q : p.quotients) ++m[q.position ? "quotient.position" : q.by_names ? "quotient.keep_names" : "quotient.keep_n"];
    ++m["sequence.levels." + std::to_string(p.sequences.front().size())];
    if (!p.self_collision) ++m["self_collision.off"];
    counts.assign(m.begin(), m.end());
}

}  // namespace qs::gen
