#include "tools/bench/ompl_log.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <map>
#include <numeric>

#include "tools/bench/sweep.hpp"

namespace qs::bench {

namespace {

// OMPL's PlannerStatus::StatusType, in its order; the log's "status ENUM" indexes it.
constexpr const char* kStatus = "status|Unknown status|Invalid start|Invalid goal|Unrecognized goal type|Timeout|"
                                "Approximate solution|Exact solution|Crash|Abort";

int status_of(const RunRecord& r) {
    if (!r.error.empty()) return 7;  // Crash
    if (r.solved) return 6;          // Exact solution
    return 4;                        // Timeout (time or iteration limit)
}

std::string planner_name(const RunRecord& r) {
    return r.tool == "qsplan" ? r.sequence : "ompl_" + (r.planner == "QRRT" ? r.sequence : r.planner);
}

std::string one_line(std::string s) {
    std::replace(s.begin(), s.end(), '\n', ' ');
    return s;
}

}  // namespace

std::string ompl_log(const OmplLogMeta& meta, std::vector<RunRecord> runs) {
    std::sort(runs.begin(), runs.end(), [](const RunRecord& a, const RunRecord& b) { return a.index < b.index; });
    std::vector<std::string> order;
    std::map<std::string, std::vector<const RunRecord*>> by_planner;
    for (const RunRecord& r : runs) {
        auto& v = by_planner[planner_name(r)];
        if (v.empty()) order.push_back(planner_name(r));
        v.push_back(&r);
    }
    std::vector<std::pair<std::string, double>> sweep = runs.empty() ? std::vector<std::pair<std::string, double>>{} : runs.front().sweep;

    std::string out = "qsplan version 0.1.0\n";
    std::string experiment = one_line(meta.experiment);
    std::replace(experiment.begin(), experiment.end(), ' ', '_');
    out += "Experiment " + experiment + "\n";
    out += std::to_string(sweep.size()) + " experiment properties\n";
    for (const auto& [name, value] : sweep) out += name + " REAL = " + format_number(value) + "\n";
    out += "Running on " + one_line(meta.host.empty() ? std::string("unknown") : meta.host) + "\n";
    out += "Starting at " + one_line(meta.date) + "\n";
    out += "<<<|\n" + meta.setup + (meta.setup.empty() || meta.setup.back() == '\n' ? "" : "\n") + "|>>>\n";
    out += "<<<|\n" + one_line(meta.cpu) + "\n|>>>\n";
    out += std::to_string(meta.seed) + " is the random seed\n";
    out += format_number(meta.time_limit_s) + " seconds per run\n";
    out += "0 MB per run\n";
    out += std::to_string(meta.runs_per_planner) + " runs per planner\n";
    out += format_number(meta.total_time_s) + " seconds spent to collect the data\n";
    out += "1 enum types\n";
    out += std::string(kStatus) + "\n";
    out += std::to_string(order.size()) + " planners\n";
    for (const std::string& name : order) {
        const auto& rs = by_planner[name];
        const RunRecord& first = *rs.front();
        std::string levels;
        for (const auto& l : first.levels) levels += (levels.empty() ? "" : ",") + l;
        out += name + "\n";
        out += "3 common properties\n";
        out += "levels VARCHAR(512) = " + levels + "\n";
        out += "planner VARCHAR(128) = " + first.planner + "\n";
        out += "tool VARCHAR(128) = " + first.tool + "\n";
        const char* props[] = {"collision_checks INTEGER", "graph_states INTEGER", "iterations INTEGER",
                               "path_length REAL",         "run INTEGER",          "seed INTEGER",
                               "simplification_time REAL", "solved BOOLEAN",       "status ENUM",
                               "time REAL"};
        out += std::to_string(std::size(props)) + " properties for each run\n";
        for (const char* p : props) out += std::string(p) + "\n";
        out += std::to_string(rs.size()) + " runs\n";
        for (const RunRecord* r : rs) {
            const std::uint64_t states = std::accumulate(r->nodes.begin(), r->nodes.end(), std::uint64_t{0});
            out += std::to_string(r->collision_checks) + "; " + std::to_string(states) + "; " + std::to_string(r->iterations) +
                   "; " + (r->solved ? format_number(r->path_length) : std::string()) + "; " + std::to_string(r->run) + "; " +
                   std::to_string(r->seed) + "; " + format_number(r->simplify_time_s) + "; " + (r->solved ? "1" : "0") +
                   "; " + std::to_string(status_of(*r)) + "; " + format_number(r->time_s) + "; \n";
        }
        out += ".\n";
    }
    return out;
}

std::string host_name() {
    char buf[256] = {};
    if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
    return buf;
}

std::string cpu_model() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("model name", 0) == 0) {
            const auto colon = line.find(':');
            if (colon != std::string::npos) return line.substr(colon + 2);
        }
    return "unknown";
}

std::string now_text() {
    const std::time_t t = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[64];
    std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
    return buf;
}

}  // namespace qs::bench
