#include "tools/qsplan/endpoints.hpp"

#include "dsl/frontend.hpp"

namespace qs::cli {

std::string endpoint_collision(const Model& model, std::string_view what, const Contact& contact,
                               std::string_view context) {
    const SourceLocation& at = what == "goal" ? model.problem.goal_at : model.problem.start_at;
    Diagnostic d;
    d.file = at.line > 0 ? at.file : model.source_path;
    d.line = at.line;
    d.column = at.column;
    d.length = at.length;
    d.line_text = at.line_text;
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

}  // namespace qs::cli
