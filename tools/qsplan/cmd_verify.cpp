// qsplan verify FILE.qs PATH.json [--clearance D] [--sampled [--resolution R]] [--set NAME=VALUE]...
// Certifies a path written by `qsplan FILE.qs --out PATH.json`: every segment is proven to keep
// the clearance (the problem's, the one PATH.json records, or --clearance) from every obstacle and
// every non-adjacent body along its whole length (engine/planner/certify.hpp, tight mode with a
// quarter of the planner's floor), and the proven minimum clearance is printed with where it lies
// and between which bodies; exit 1 names the segment and t where the proof stops.
// --sampled instead re-checks the path with the FCL checker, at ten times
// the problem's resolution: every state interpolate(a, b, i / n) of every segment, with n also
// large enough that no body point moves more than fine_move between states (engine/planner/motion.hpp):
// the same states the planner's final check accepted. The `--set` values recorded in PATH.json are applied unless
// the command line gives its own. `--resolution R` checks at R x the extent instead (a much finer
// step, to look between the states the planner checked). Exit 0 valid, 1 invalid (the first bad segment is reported),
// 2 bad input (unreadable or malformed file, wrong dimension, out of bounds).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dsl/frontend.hpp"
#include "engine/collision/clearance.hpp"
#include "engine/collision/collision.hpp"
#include "engine/collision/fcl_checker.hpp"
#include "engine/planner/certify.hpp"
#include "engine/planner/motion.hpp"
#include "engine/core/space.hpp"
#include "tools/qsplan/commands.hpp"
#include "tools/common/cli_args.hpp"
#include "tools/common/path_json.hpp"

namespace qs::cli {

namespace {

int usage_error(const std::string& message) {
    return cmdline::usage_error("qsplan verify", message,
                                "usage: qsplan verify FILE.qs PATH.json [--clearance D] [--sampled [--resolution R]]\n"
                                "                            [--set NAME=VALUE]...\n");
}

std::string config_text(const double* q, std::size_t n) {
    std::string s = "(";
    char buf[32];
    for (std::size_t i = 0; i < n; ++i) {
        std::snprintf(buf, sizeof buf, "%.17g", q[i]);
        s += (i ? ", " : "") + std::string(buf);
    }
    return s + ")";
}

Expected<nlohmann::json, std::string> read_json(const std::string& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) return fail(file + ": cannot read the file");
    std::stringstream buffer;
    buffer << in.rdbuf();
    nlohmann::json doc = nlohmann::json::parse(buffer.str(), nullptr, false);
    if (doc.is_discarded()) return fail(file + ": not valid JSON");
    return doc;
}

// The clearance the plan recorded (nothing when it records none); the error when malformed.
Expected<std::optional<double>, std::string> recorded_clearance(const std::string& file) {
    auto doc = read_json(file);
    if (!doc) return fail(doc.error());
    if (!doc->is_object() || !doc->contains("clearance")) return std::optional<double>{};
    const auto& c = (*doc)["clearance"];
    if (!c.is_number() || !(c.get<double>() >= 0)) return fail(file + ": \"clearance\" should be a number >= 0");
    return std::optional<double>{c.get<double>()};
}

// The overrides the plan recorded, if the file holds any; the error when they are malformed.
Expected<std::vector<Override>, std::string> recorded_overrides(const std::string& file) {
    auto read = read_json(file);
    if (!read) return fail(read.error());
    const nlohmann::json& doc = *read;
    std::vector<Override> out;
    if (!doc.is_object() || !doc.contains("overrides")) return out;
    const auto& o = doc["overrides"];
    if (!o.is_array()) return fail(file + ": \"overrides\" should be an array");
    for (const auto& e : o) {
        if (!e.is_object() || !e.contains("name") || !e["name"].is_string() || !e.contains("value") ||
            !e["value"].is_number())
            return fail(file + ": each of \"overrides\" should be {\"name\": ..., \"value\": ...}");
        out.push_back({e["name"].get<std::string>(), e["value"].get<double>()});
    }
    return out;
}

// Succeeds when q lies in the level's space; else the error says what is wrong with it.
Expected<void, std::string> bounds_error(const Metric& m, const double* q) {
    char buf[160];
    for (std::size_t i = 0; i < m.stride();) {
        if (m.kind[i] == CoordKind::Quat) {
            const double n = std::sqrt(q[i] * q[i] + q[i + 1] * q[i + 1] + q[i + 2] * q[i + 2] + q[i + 3] * q[i + 3]);
            if (!(std::fabs(n - 1) <= 1e-6)) {
                std::snprintf(buf, sizeof buf, "its rotation quaternion has norm %.9g, not 1", n);
                return fail(std::string(buf));
            }
            i += 4;
            continue;
        }
        const double lo = m.kind[i] == CoordKind::Wrapped ? -kPi : m.lower[i];
        const double hi = m.kind[i] == CoordKind::Wrapped ? kPi : m.upper[i];
        const double tol = 1e-9 * std::max(1.0, hi - lo);
        if (!(q[i] >= lo - tol && q[i] <= hi + tol)) {
            std::snprintf(buf, sizeof buf, "coordinate %zu = %.17g is outside [%.17g, %.17g]", i, q[i], lo, hi);
            return fail(std::string(buf));
        }
        ++i;
    }
    return {};
}

// The certificate of the whole path (start and goal included): exit 0 certified, 1 not.
int certify(const Model& model, const std::vector<double>& path, double clearance) {
    const std::size_t level = model.levels.size() - 1;
    const Level& full = model.full_level();
    const Metric m = metric_for(full);
    const std::size_t stride = m.stride(), waypoints = path.size() / stride;
    if (distance(m, path.data(), model.problem.start.data()) > 1e-9) {
        std::printf("path invalid: it starts at %s, not at the problem's start %s\n", config_text(path.data(), stride).c_str(),
                    config_text(model.problem.start.data(), stride).c_str());
        return 1;
    }
    const double* last = path.data() + (waypoints - 1) * stride;
    if (distance(m, last, model.problem.goal.data()) > 1e-9) {
        std::printf("path invalid: it ends at %s, not at the problem's goal %s\n", config_text(last, stride).c_str(),
                    config_text(model.problem.goal.data(), stride).c_str());
        return 1;
    }
    NativeClearance query(model);
    const CertifyLimits lim = report_limits(model, clearance, 0.1);
    EdgeCertifier<NativeClearance> cert(model, m, level, lim);
    if (waypoints == 1) {  // a path of one state: its clearance is the certificate
        const NearestPair p = query.nearest(level, path.data());
        if (p.distance < clearance + lim.floor) {
            std::printf("path not certified: its only state keeps %.6g (%s), below the clearance %.6g\n", p.distance,
                        query.describe(p).c_str(), clearance);
            return 1;
        }
        std::printf("path certified: one state, clearance %.6g (%s)\n", p.distance, query.describe(p).c_str());
        return 0;
    }
    const PathCertificate pc = certify_path(cert, query, stride, path);
    // Name the bodies at the state where the proof is tightest (or stopped).
    std::vector<double> q(stride);
    interpolate(m, path.data() + pc.edge * stride, path.data() + (pc.edge + 1) * stride, pc.at.proven_t, q.data());
    const NearestPair near = query.nearest(level, q.data());
    std::string between = query.describe(near);
    if (pc.at.pair >= 0) {
        const std::size_t p = full.pair_begin + static_cast<std::size_t>(pc.at.pair);
        between = model.bodies.name[model.self_pairs.a[p]] + " and " + model.bodies.name[model.self_pairs.b[p]];
    }
    if (!pc.certified) {
        std::printf("path not certified: segment %zu (waypoint %zu -> %zu) at t = %.6f: %s %s %.6g apart, below the "
                    "clearance %.6g plus the floor %.3g (colliding or too close to prove)\n",
                    pc.edge, pc.edge, pc.edge + 1, pc.at.t, between.c_str(), "are at most", near.distance, clearance,
                    lim.floor);
        return 1;
    }
    std::printf("path certified: %zu segments keep at least %.6g (required %.6g): tightest at segment %zu, t = %.3f, "
                "%s; %llu clearance queries (exact native distances)\n",
                waypoints - 1, pc.at.proven, clearance, pc.edge, pc.at.proven_t, between.c_str(),
                static_cast<unsigned long long>(pc.steps));
    return 0;
}

}  // namespace

int verify(Args args) {
    std::vector<std::string> files;
    std::vector<Override> overrides;
    bool cli_overrides = false;
    double resolution = 0;  // 0: the problem's fine resolution
    bool sampled = false;
    std::optional<double> clearance;
    cmdline::Reader in(args);
    while (!in.done()) {
        const std::string_view a = in.next();
        if (a == "--sampled") {
            sampled = true;
        } else if (a == "--clearance") {
            const auto v = in.value();
            if (!v) return usage_error("--clearance needs a distance");
            const auto d = cmdline::parse_number<double>(*v);
            if (!d || !(*d >= 0) || !std::isfinite(*d))
                return usage_error("--clearance " + std::string(*v) + ": expected a distance of 0 or more (model units)");
            clearance = *d;
        } else if (a == "--resolution") {
            const auto v = in.value();
            if (!v) return usage_error("--resolution needs a number");
            const auto r = cmdline::parse_number<double>(*v);
            if (!r || !(*r > 0) || !std::isfinite(*r))
                return usage_error("--resolution " + std::string(*v) + ": expected a positive number (a fraction of the extent)");
            resolution = *r;
        } else if (a == "--set") {
            const auto v = in.value();
            if (!v) return usage_error("--set needs NAME=VALUE");
            auto o = parse_override(*v);
            if (!o) return usage_error("--set " + std::string(*v) + ": " + o.error());
            overrides.push_back(*o);
            cli_overrides = true;
        } else if (cmdline::is_option(a)) {
            return usage_error("unknown option '" + std::string(a) + "'");
        } else {
            files.emplace_back(a);
        }
    }
    if (files.size() != 2) return usage_error("expected FILE.qs and PATH.json");
    if (resolution > 0 && !sampled) return usage_error("--resolution belongs to --sampled (certification has no resolution)");
    if (clearance && sampled) return usage_error("--clearance belongs to certification; --sampled checks states only");
    const std::string& qs_file = files[0];
    const std::string& path_file = files[1];

    if (!cli_overrides) {
        auto rec = recorded_overrides(path_file);
        if (!rec) {
            std::fprintf(stderr, "qsplan verify: %s\n", rec.error().c_str());
            return 2;
        }
        overrides = *rec;
        for (const auto& o : overrides)
            std::printf("applying --set %s=%.17g recorded in %s\n", o.name.c_str(), o.value, path_file.c_str());
    }
    CompileOptions options;
    options.overrides = overrides;
    auto compiled = compile_file(qs_file, options);
    if (!compiled) {
        std::fputs(render(compiled.error()).c_str(), stderr);
        return 2;
    }
    const Model& model = *compiled;
    auto loaded = load_path_json(path_file, model);
    if (!loaded) {
        std::fprintf(stderr, "qsplan verify: %s\n", loaded.error().c_str());
        return 2;
    }
    const std::vector<double>& path = *loaded;
    const Level& full = model.full_level();
    const std::size_t level = model.levels.size() - 1;
    const Metric m = metric_for(full);
    const std::size_t stride = m.stride();
    const std::size_t waypoints = stride ? path.size() / stride : 0;
    if (waypoints == 0) {
        std::fprintf(stderr, "qsplan verify: %s: the path is empty (was the plan solved?)\n", path_file.c_str());
        return 2;
    }
    for (std::size_t w = 0; w < waypoints; ++w) {
        if (auto ok = bounds_error(m, path.data() + w * stride); !ok) {
            std::fprintf(stderr, "qsplan verify: %s: configuration %zu is not in the space of robot `%s`: %s\n",
                         path_file.c_str(), w, model.robot_name.c_str(), ok.error().c_str());
            return 2;
        }
    }

    if (!sampled) {
        if (!clearance) {
            auto rec = recorded_clearance(path_file);
            if (!rec) {
                std::fprintf(stderr, "qsplan verify: %s\n", rec.error().c_str());
                return 2;
            }
            clearance = rec->value_or(model.problem.settings.clearance);
        }
        return certify(model, path, *clearance);
    }

    FclChecker fcl(model);
    if (resolution == 0) resolution = fine_resolution(model.problem.settings.resolution);
    std::uint64_t states = 0;
    const SweepBound sweep = sweep_bound(model, full);
    const auto fault = check_path(fcl, m, level, path, model.problem.start.data(), model.problem.goal.data(),
                                  EdgeResolution(edge_step(m, resolution), sweep, fine_move(model)), &states);
    if (fault) {
        const std::string at = config_text(fault->config.data(), stride);
        const auto contact = [&] {
            const auto c = fcl.find_contact(level, fault->config.data());
            return c ? describe(model, *c) : std::string("in collision");
        };
        switch (fault->kind) {
            case PathFault::Kind::Empty: break;  // ruled out above
            case PathFault::Kind::WrongStart:
                std::printf("path invalid: it starts at %s, not at the problem's start %s\n", at.c_str(),
                            config_text(model.problem.start.data(), stride).c_str());
                break;
            case PathFault::Kind::WrongGoal:
                std::printf("path invalid: it ends at %s, not at the problem's goal %s\n", at.c_str(),
                            config_text(model.problem.goal.data(), stride).c_str());
                break;
            case PathFault::Kind::FirstState:
                std::printf("path invalid: its first configuration %s is in collision: %s\n", at.c_str(), contact().c_str());
                break;
            case PathFault::Kind::Segment:
                std::printf("path invalid: segment %zu (waypoint %zu -> %zu) collides at state %u of %u: %s: %s\n",
                            fault->segment, fault->segment, fault->segment + 1, fault->state, fault->states, at.c_str(),
                            contact().c_str());
                break;
        }
        return 1;
    }
    std::printf("path valid: %zu segments, %llu states checked (FCL, resolution %g, body motion between states <= %g)\n",
                waypoints - 1, static_cast<unsigned long long>(states), resolution, fine_move(model));
    return 0;
}

}  // namespace qs::cli
