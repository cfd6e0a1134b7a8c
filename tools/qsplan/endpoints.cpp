#include "tools/qsplan/endpoints.hpp"

#include <cstdio>

#include "dsl/frontend.hpp"

namespace qs::cli {

namespace {
Diagnostic at_statement(const Model& model, std::string_view what) {
    const SourceLocation& at = what == "goal" ? model.problem.goal_at : model.problem.start_at;
    Diagnostic d;
    d.file = at.line > 0 ? at.file : model.source_path;
    d.line = at.line;
    d.column = at.column;
    d.length = at.length;
    d.line_text = at.line_text;
    return d;
}
}  // namespace

std::string endpoint_collision(const Model& model, std::string_view what, const Contact& contact,
                               std::string_view context) {
    Diagnostic d = at_statement(model, what);
    // Built with append: GCC 12 warns falsely (-Wrestrict) on `"literal" + std::string`.
    d.message.append(what).append(" is in collision");
    if (!context.empty()) d.message.append(" ").append(context);
    d.message.append(": ").append(describe(model, contact));
    d.help = contact.self ? "the robot folds onto itself there: change the joint values, or write `self_collision off` "
                            "in the robot if its links may overlap"
                          : "every body must be clear of every obstacle at the " + std::string(what) +
                                ": change its values or move the obstacle";
    return render({d});
}


std::optional<std::string> endpoint_too_close(const Model& model, NativeClearance& clearance, std::string_view what,
                                              const std::vector<double>& q, double required) {
    const NearestPair p = clearance.nearest(model.levels.size() - 1, q.data());
    if (p.distance >= required) return std::nullopt;
    Diagnostic d = at_statement(model, what);
    char buf[160];
    std::snprintf(buf, sizeof buf, " is %.6g from the nearest thing (%s), closer than the %.6g certified planning needs",
                  p.distance, clearance.describe(p).c_str(), required);
    d.message.append(what).append(buf);
    d.help = "the problem's `clearance` plus a floor of 1e-5 of the world's diagonal must separate every body from "
             "everything at the " + std::string(what) + ": move it, lower the clearance, or plan with `motion resolution`";
    return render({d});
}

}  // namespace qs::cli
