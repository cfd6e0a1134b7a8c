#include "tools/bench/outputs.hpp"

#include <cctype>
#include <map>

#include "tools/common/atomic_file.hpp"
#include "tools/bench/ompl_log.hpp"
#include "tools/bench/plots.hpp"
#include "tools/bench/report.hpp"
#include "tools/bench/stats.hpp"

namespace qs::bench {

std::string ompl_log_name(const std::string& assignment) {
    if (assignment.empty()) return "ompl.log";
    std::string s;
    for (const char c : assignment) s += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '=' || c == '-' || c == '_') ? c : '_';
    return "ompl_" + s + ".log";
}

Expected<std::vector<std::string>, std::string> write_outputs(const std::string& dir, const std::vector<RunRecord>& runs,
                                                              const OutputMeta& meta) {
    std::vector<std::string> written;
    const auto put = [&](const std::string& name, const std::string& text) -> Expected<void, std::string> {
        const std::string path = dir + "/" + name;
        auto ok = write_file_atomically(path, text);
        if (!ok) return fail(ok.error());
        written.push_back(path);
        return {};
    };
    const Summary s = summarize(runs, meta.runs_expected);
    if (auto ok = put("summary.json", to_json(s).dump(2) + "\n"); !ok) return fail(ok.error());
    if (auto ok = put("summary.md", to_markdown(s)); !ok) return fail(ok.error());

    std::map<std::string, std::vector<RunRecord>> by_point;
    std::vector<std::string> order;
    for (const RunRecord& r : runs) {
        auto& v = by_point[r.assignment];
        if (v.empty()) order.push_back(r.assignment);
        v.push_back(r);
    }
    for (const std::string& a : order) {
        const auto& rs = by_point[a];
        OmplLogMeta m;
        m.experiment = meta.stem + (a.empty() ? "" : "_" + a);  // one token: the script keeps the last
        m.setup = meta.setup;
        m.host = host_name();
        m.date = now_text();
        m.cpu = cpu_model();
        m.seed = meta.base_seed;
        m.time_limit_s = rs.front().time_limit_s;
        m.runs_per_planner = meta.runs_per_sequence;
        m.total_time_s = 0;
        for (const RunRecord& r : rs) m.total_time_s += r.time_s + r.simplify_time_s;
        if (auto ok = put(ompl_log_name(a), ompl_log(m, rs)); !ok) return fail(ok.error());
    }
    // The plots, each its own file and all of them again in report.html, written last.
    std::vector<std::pair<std::string, std::string>> plots = {
        {"runtime_vs_dof.svg", plot_runtime_vs_dof(s, meta.stem + ": runtime against dof")},
        {"histogram.svg", plot_histogram(s, meta.stem + ": sequences by runtime")}};
    for (const std::string& name : meta.sweep_names) {
        std::string svg = plot_runtime_vs_sweep(s, name, meta.stem + ": runtime against " + name);
        if (!svg.empty()) plots.emplace_back("runtime_vs_" + name + ".svg", std::move(svg));
    }
    for (const auto& [name, svg] : plots)
        if (auto ok = put(name, svg); !ok) return fail(ok.error());
    if (auto ok = put("report.html", report_html(s, meta.stem + ": bench report", plots)); !ok) return fail(ok.error());
    return written;
}

}  // namespace qs::bench
