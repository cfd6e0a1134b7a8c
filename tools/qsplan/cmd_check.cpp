// qsplan check FILE.qs [--set NAME=VALUE]...: compiles the file and prints what it understood,
// or the diagnostics. Exit 0 when the file is good, 2 when it is not.
#include <cstdio>
#include <string>

#include "dsl/frontend.hpp"
#include "engine/core/setting_names.hpp"
#include "engine/planner/sequences.hpp"
#include "tools/qsplan/commands.hpp"

namespace qs::cli {

namespace {

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

std::string plural(std::size_t n, const char* one, const char* many) {
    return std::to_string(n) + " " + (n == 1 ? one : many);
}

std::string space_of(const Level& l) {
    std::string base;
    switch (l.base) {
        case BaseMode::None: break;
        case BaseMode::R2: base = "R^2"; break;
        case BaseMode::SE2: base = "SE(2)"; break;
        case BaseMode::R3: base = "R^3"; break;
        case BaseMode::SE3: base = "SE(3)"; break;
    }
    if (l.joint_dofs == 0) return base;
    const std::string joints = "R^" + std::to_string(l.joint_dofs);
    return base.empty() ? joints : base + " x " + joints;
}

std::string summary(const Model& m) {
    std::string out;
    const bool plane = m.world == WorldKind::Plane;
    const auto vec = [&](Vec3 v) {
        std::string s = "(";
        s += num(v.x);
        s += ',';
        s += num(v.y);
        if (!plane) {
            s += ',';
            s += num(v.z);
        }
        s += ')';
        return s;
    };
    const Obstacles& o = m.obstacles;
    out += std::string("world ") + (plane ? "plane" : "space") + ", bounds " + vec(m.world_lower) + ".." + vec(m.world_upper) + ", " +
           plural(o.size(), "obstacle", "obstacles") + " (" + plural(o.box_pose.size(), "box", "boxes") + ", " +
           plural(o.sphere_center.size(), plane ? "disk" : "sphere", plane ? "disks" : "spheres") + ", " +
           plural(o.capsule_pose.size(), "capsule", "capsules") + ")\n";
    const Chain& ch = m.chain;
    const char* base = ch.base == BaseKind::Fixed ? "fixed" : ch.base == BaseKind::Planar ? "planar" : "spatial";
    out += "robot " + m.robot_name + ": base " + base + ", " + plural(ch.links(), "link", "links") + ", " +
           std::to_string(m.full_level().dimension) + " dof, " + plural(m.full_level().body_end, "body", "bodies") + ", " +
           plural(m.self_pairs.a.size(), "self-collision pair", "self-collision pairs") + "\n";
    for (std::size_t j = 0; j < ch.links(); ++j) {
        out += "  link " + ch.link_name[j] + ": ";
        switch (ch.joint_kind[j]) {
            case JointKind::Revolute: out += "revolute [" + num(ch.joint_lower[j]) + ", " + num(ch.joint_upper[j]) + "]"; break;
            case JointKind::Continuous: out += "continuous"; break;
            case JointKind::Fixed: out += "fixed"; break;
        }
        std::size_t bodies = 0;
        for (const auto f : m.bodies.frame) bodies += f == j + 1;
        out += ", " + plural(bodies, "body", "bodies") + "\n";
    }
    for (const Level& l : m.levels)
        out += "level " + l.name + ": " + space_of(l) + ", dim " + std::to_string(l.dimension) + (l.full ? " (full)" : "") + "\n";
    for (const Sequence& s : m.problem.sequences) {
        out += "sequence " + s.name + ":";
        for (const auto i : s.levels) out += " " + m.levels[i].name;
        out += "\n";
    }
    const Settings& st = m.problem.settings;
    out += "settings: range " + num(st.range) + ", goal_bias " + num(st.goal_bias) + ", resolution " + num(st.resolution) +
           ", time " + num(st.time_limit) + " s, iterations " + std::to_string(st.iteration_limit) + ", seed " +
           std::to_string(st.seed) + ", simplify " + (st.simplify ? "on" : "off") + ", fiber_base " + to_string(st.fiber_base) +
           ", extend " + to_string(st.extend) + "\n";
    // Only when set, so that summaries of files without them read as before.
    if (m.problem.auto_sequence) out += "sequence auto: the portfolio (" + plural(auto_candidates(m).size(), "candidate", "candidates") + ")\n";
    if (st.restart != RestartKind::Unset) out += "restart " + restart_text(st.restart, st.restart_unit) + "\n";
    if (st.range == 0 && (st.range_fraction != 0.2 || st.range_scope != Scope::Level))
        out += "range " + num(st.range_fraction) + (st.range_scope == Scope::Full ? " of full" : " per level") + "\n";
    if (st.resolution_scope == Scope::Full) out += "resolution " + num(st.resolution) + " of full\n";
    return out;
}

}  // namespace

int check(Args args) {
    std::string file;
    CompileOptions options;
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string_view a = args[i];
        if (a == "--help" || a == "-h") {
            std::puts("usage: qsplan check FILE.qs [--set NAME=VALUE]...");
            return 0;
        }
        if (a == "--set" || a.starts_with("--set=")) {
            std::string_view v;
            if (a == "--set") {
                if (i + 1 >= args.size()) {
                    std::fputs("qsplan check: --set needs NAME=VALUE\n", stderr);
                    return 2;
                }
                v = args[++i];
            } else {
                v = a.substr(6);
            }
            auto o = parse_override(v);
            if (!o) {
                std::fprintf(stderr, "qsplan check: %s\n", o.error().c_str());
                return 2;
            }
            options.overrides.push_back(std::move(*o));
            continue;
        }
        if (!file.empty() || (a.starts_with("-") && a != "-")) {
            std::fprintf(stderr, "qsplan check: unexpected argument `%.*s`\nusage: qsplan check FILE.qs [--set NAME=VALUE]...\n",
                         static_cast<int>(a.size()), a.data());
            return 2;
        }
        file = std::string(a);
    }
    if (file.empty()) {
        std::fputs("usage: qsplan check FILE.qs [--set NAME=VALUE]...\n", stderr);
        return 2;
    }
    Diagnostics warnings;
    options.warnings = &warnings;
    auto model = compile_file(file, options);
    if (!model) {
        std::fputs(render(model.error()).c_str(), stderr);
        return 2;
    }
    std::fputs(render(warnings).c_str(), stderr);
    std::fputs(summary(*model).c_str(), stdout);
    return 0;
}

}  // namespace qs::cli
