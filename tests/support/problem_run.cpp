// problem_run.hpp: the pipeline and its properties, planned in-process with the checkers the
// qsplan command uses (tools/qsplan/cmd_plan.cpp): NativeChecker plans, CertifiedChecker over
// FclChecker re-checks at the fine resolution.
#include "tests/support/problem_run.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "dsl/frontend.hpp"
#include "dsl/source.hpp"
#include "dsl/syntax.hpp"
#include "dsl/token.hpp"
#include "engine/collision/certified_checker.hpp"
#include "engine/collision/clearance.hpp"
#include "engine/planner/certify.hpp"
#include "engine/collision/collision.hpp"
#include "engine/collision/fcl_checker.hpp"
#include "engine/planner/motion.hpp"
#include "engine/planner/qrrt.hpp"
#include "engine/core/space.hpp"
#include "tests/support/model_equal.hpp"
#include "tests/support/problem_check.hpp"

namespace qs::gen {

namespace {

RunOutcome fail(RunOutcome o, const char* property, std::string why) {
    o.property = property;
    o.failure = std::string(property) + ": " + why;
    return o;
}

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", v);
    return buf;
}

std::string config_text(const std::vector<double>& q) {
    std::string t;
    char buf[32];
    for (double v : q) std::snprintf(buf, sizeof buf, "%s%.17g", t.empty() ? "" : " ", v), t += buf;
    return t;
}

}  // namespace

double test_scale() {
    const char* s = std::getenv("QS_TEST_SCALE");
    if (!s) return 1;
    char* end = nullptr;
    const double v = std::strtod(s, &end);
    return end != s && v > 0 && std::isfinite(v) ? v : 1;
}

long scaled(long n) { return std::max(1L, std::lround(static_cast<double>(n) * test_scale())); }

std::string keep_failure(const std::string& dir, const std::string& name, const std::string& text) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    const std::string path = dir + "/" + name + ".qs";
    std::ofstream out(path, std::ios::binary);
    out << text;
    return out ? path : std::string();
}

RunOutcome run_problem(const GenProblem& p, const std::string& text, const RunOptions& options) {
    RunOutcome o;
    auto compiled = compile_source("generated.qs", text);
    if (!compiled) return fail(o, "compiles", render(compiled.error()));
    const Model& model = *compiled;

    // The canonical printer: print(parse(text)) compiles to the same model.
    {
        dsl::DiagSink sink;
        const auto tokens = dsl::lex(text, 0, sink);
        const dsl::Tree tree = dsl::parse(text, 0, tokens, sink);
        if (!sink.empty()) return fail(o, "parses", "the parser reports errors the compiler did not");
        const std::string printed = dsl::print(tree);
        auto again = compile_source("printed.qs", printed);
        if (!again) return fail(o, "print round trip", "the printed text does not compile:\n" + render(again.error()) + printed);
        if (std::string d = model_difference(model, *again); !d.empty())
            return fail(o, "print round trip", "the printed text compiles to a different model: " + d);
    }

    ProblemChecker check(p);
    const std::vector<double> start = check.storage(p.start), goal = check.storage(p.goal);
    if (model.problem.start.size() != check.stride() || !check.same(model.problem.start.data(), start.data(), 1e-12))
        return fail(o, "compiled start", "the compiler's start (" + config_text(model.problem.start) + ") is not the file's (" + config_text(start) + ")");
    if (model.problem.goal.size() != check.stride() || !check.same(model.problem.goal.data(), goal.data(), 1e-12))
        return fail(o, "compiled goal", "the compiler's goal (" + config_text(model.problem.goal) + ") is not the file's (" + config_text(goal) + ")");

    const Settings& settings = model.problem.settings;
    for (const Sequence& seq : model.problem.sequences) {
        if (auto ok = check_sequence(model, seq); !ok) return fail(o, "sequence", seq.name + ": " + ok.error());
        for (const auto& L : detail::setup_levels(model, seq, settings)) {
            const double d = distance(L.metric, L.goal.data(), L.goal.data());
            if (!(d < detail::kGoalTolerance))
                return fail(o, "goal test", "level " + model.levels[L.level].name + " of " + seq.name + ": its goal is at distance " +
                                                number(d) + " from itself, never accepted (goal " + config_text(L.goal) + ")");
        }
    }

    NativeChecker native(model);
    FclChecker fcl(model);
    const std::size_t full = model.levels.size() - 1;
    for (const auto& [what, q] : {std::pair<const char*, const std::vector<double>*>{"start", &model.problem.start}, {"goal", &model.problem.goal}})
        if (!native.is_free(full, q->data()) || !fcl.is_free(full, q->data()))
            return fail(o, "free ends", std::string("the engine finds the ") + what + " in collision; the re-check finds clearance " +
                                            std::to_string(check.clearance(q == &model.problem.start ? start.data() : goal.data())));

    const Sequence& seq = model.problem.sequences.front();
    const auto plan = [&] {
        NativeChecker n(model);
        FclChecker f(model);
        CertifiedChecker fine(model, f);
        NativeClearance c(model);
        return plan_qrrt(model, seq, settings, n, fine, c);  // the file's motion: certified
    };
    const PlanResult r = plan();
    o.solved = r.solved;
    o.iterations = r.iterations;
    o.waypoints = r.waypoints();
    if (options.require_solved && !r.solved)
        return fail(o, "empty world solved", "not solved in " + std::to_string(r.iterations) + " iterations (stop: " + to_string(r.stop) + ")");
    if (r.solved && settings.motion == Motion::Certified) {
        // Every returned path carries a certificate; a second, independent proof (tight, a
        // quarter of the floor) must accept it too.
        NativeClearance c(model);
        const Metric m = metric_for(model.full_level());
        EdgeCertifier<NativeClearance> cert(model, m, full, report_limits(model, settings.clearance, 0.1));
        const PathCertificate pc = certify_path(cert, c, m.stride(), r.path);
        if (!pc.certified)
            return fail(o, "certificate", "edge " + std::to_string(pc.edge) + " of the returned path is not certified at t " +
                                              number(pc.at.t));
        if (!(pc.at.proven >= settings.clearance))
            return fail(o, "certificate", "the path proves clearance " + number(pc.at.proven) + ", below the required " +
                                              number(settings.clearance));
    }
    if (r.solved) {
        const std::string bad = check.check_path(r.path, start, goal);
        o.dense_states = check.states_checked();
        if (!bad.empty()) {
            // Diagnosis: which known mistake explains it. A path that passes when full-turn
            // revolute joints move the short way was planned as if they were continuous; one
            // whose states at the planner's fine resolution are all free (FCL) collides between them.
            ProblemChecker wrapped(p);
            wrapped.wrap_full_turns(true);
            if (wrapped.check_path(r.path, start, goal).empty())
                return fail(o, "dense re-check, full-turn joint wrapped", bad);
            FclChecker ref(model);
            const Metric m = metric_for(model.full_level());
            const auto fault = qs::check_path(ref, m, full, r.path, model.problem.start.data(), model.problem.goal.data(),
                                              edge_step(m, fine_resolution(settings.resolution)));
            if (!fault || (fault->kind != PathFault::Kind::Segment && fault->kind != PathFault::Kind::FirstState))
                return fail(o, "dense re-check, between fine states", bad);
            return fail(o, "dense re-check", bad);
        }
    }
    if (options.repeat) {
        const PlanResult again = plan();
        if (again.solved != r.solved || again.path != r.path || again.iterations != r.iterations)
            return fail(o, "same seed same path", "a second run with seed " + std::to_string(settings.seed) + " gave another result");
    }
    return o;
}

}  // namespace qs::gen
