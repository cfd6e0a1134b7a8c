#include "tools/bench/stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>

namespace qs::bench {

using nlohmann::json;

Stat describe(std::vector<double> v) {
    Stat s;
    if (v.empty()) return s;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    s.min = v.front();
    s.max = v.back();
    s.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(n);
    s.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    return s;
}

double counted_time(const RunRecord& r) { return r.solved ? r.time_s : r.time_limit_s; }

namespace {

struct Acc {
    SequenceSummary s;
    std::vector<double> time, iterations, length;
};

void finish(Acc& a) {
    const std::size_t carried_out = a.s.runs - a.s.errors;
    a.s.success_rate = carried_out ? static_cast<double>(a.s.solved) / static_cast<double>(carried_out) : 0.0;
    a.s.time = describe(a.time);
    a.s.iterations = describe(a.iterations);
    a.s.path_length = describe(a.length);
}

void paper_stats(GroupSummary& g, std::size_t bins) {
    std::vector<const SequenceSummary*> q;
    for (const auto& s : g.sequences)
        if (s.tool == "qsplan" && s.runs > s.errors) q.push_back(&s);
    if (q.empty()) return;
    PaperStats& p = g.paper;
    p.valid = true;
    const SequenceSummary* lo = q.front();
    const SequenceSummary* hi = q.front();
    double sum = 0;
    for (const auto* s : q) {
        if (s->time.mean < lo->time.mean) lo = s;
        if (s->time.mean > hi->time.mean) hi = s;
        sum += s->time.mean;
        if (!p.has_trivial && s->levels.size() == 1) {
            p.has_trivial = true;
            p.trivial_sequence = s->sequence;
            p.trivial = s->time.mean;
        }
    }
    p.min_sequence = lo->sequence;
    p.min = lo->time.mean;
    p.max_sequence = hi->sequence;
    p.max = hi->time.mean;
    p.mean = sum / static_cast<double>(q.size());

    const double top = hi->time.mean > 0 ? hi->time.mean : 1.0;
    bins = std::max<std::size_t>(bins, 1);
    for (std::size_t i = 0; i <= bins; ++i) g.histogram.edges.push_back(top * static_cast<double>(i) / static_cast<double>(bins));
    g.histogram.counts.assign(bins, 0);
    for (const auto* s : q) {
        auto b = static_cast<std::size_t>(s->time.mean / top * static_cast<double>(bins));
        ++g.histogram.counts[std::min(b, bins - 1)];
    }
}

void compare_ompl(GroupSummary& g) {
    for (const auto& q : g.sequences) {
        if (q.tool != "qsplan") continue;
        for (const auto& o : g.sequences) {
            if (o.tool != "ompl" || o.sequence != q.sequence || o.runs == o.errors) continue;
            VsOmpl v;
            v.sequence = q.sequence;
            v.ompl_planner = o.planner;
            v.qsplan_median = q.time.median;
            v.ompl_median = o.time.median;
            v.qsplan_success = q.success_rate;
            v.ompl_success = o.success_rate;
            v.median_ratio = q.time.median > 0 ? o.time.median / q.time.median : 0.0;
            v.ompl_uncertified = o.returned ? static_cast<double>(o.uncertified) / static_cast<double>(o.returned) : 0.0;
            g.vs_ompl.push_back(v);
        }
    }
}

json stat_json(const Stat& s) {
    return {{"mean", s.mean}, {"median", s.median}, {"min", s.min}, {"max", s.max}};
}

std::string fmt(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, v != 0 && std::fabs(v) < 0.01 ? "%.2e" : "%.3f", v);
    return buf;
}

std::string count(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, v == std::floor(v) ? "%.0f" : "%.1f", v);
    return buf;
}

std::string pct(double rate) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f%%", rate * 100);
    return buf;
}

}  // namespace

Summary summarize(std::vector<RunRecord> runs, std::uint64_t runs_expected, std::size_t bins) {
    std::sort(runs.begin(), runs.end(), [](const RunRecord& a, const RunRecord& b) { return a.index < b.index; });
    Summary out;
    out.runs = runs.size();
    out.runs_expected = runs_expected;
    std::vector<std::vector<Acc>> acc;
    std::map<std::string, std::size_t> group_of;
    std::vector<std::map<std::string, std::size_t>> seq_of;
    for (const RunRecord& r : runs) {
        auto [gi, new_group] = group_of.try_emplace(r.assignment, out.groups.size());
        if (new_group) {
            GroupSummary g;
            g.assignment = r.assignment;
            g.sweep = r.sweep;
            g.dof = r.dof;
            out.groups.push_back(std::move(g));
            acc.emplace_back();
            seq_of.emplace_back();
        }
        const std::size_t G = gi->second;
        const std::string key = r.tool + '|' + r.planner + '|' + r.sequence;
        auto [si, new_seq] = seq_of[G].try_emplace(key, acc[G].size());
        if (new_seq) {
            Acc a;
            a.s.tool = r.tool;
            a.s.planner = r.planner;
            a.s.sequence = r.sequence;
            a.s.levels = r.levels;
            a.s.dims = r.dims;
            acc[G].push_back(std::move(a));
        }
        Acc& a = acc[G][si->second];
        ++a.s.runs;
        // A run that could not be carried out (an OMPL child that failed) says nothing about
        // the planner: it is counted apart and left out of every other statistic.
        if (!r.error.empty()) {
            ++a.s.errors;
            continue;
        }
        if (r.solved) ++a.s.solved;
        const bool refused = r.stop == "invalid_path";
        if (r.solved || refused) ++a.s.returned;
        if (refused || (r.solved && r.certified == 0)) ++a.s.uncertified;
        a.time.push_back(counted_time(r));
        a.iterations.push_back(static_cast<double>(r.iterations));
        if (r.solved) a.length.push_back(r.path_length);
    }
    for (std::size_t G = 0; G < out.groups.size(); ++G) {
        for (Acc& a : acc[G]) {
            finish(a);
            out.groups[G].sequences.push_back(std::move(a.s));
        }
        paper_stats(out.groups[G], bins);
        compare_ompl(out.groups[G]);
    }
    return out;
}

json to_json(const Summary& s) {
    json groups = json::array();
    for (const GroupSummary& g : s.groups) {
        json sweep = json::object();
        for (const auto& [n, v] : g.sweep) sweep[n] = v;
        json seqs = json::array();
        for (const SequenceSummary& q : g.sequences)
            seqs.push_back({{"tool", q.tool},
                            {"planner", q.planner},
                            {"sequence", q.sequence},
                            {"levels", q.levels},
                            {"dims", q.dims},
                            {"runs", q.runs},
                            {"solved", q.solved},
                            {"errors", q.errors},
                            {"success_rate", q.success_rate},
                            {"time", stat_json(q.time)},
                            {"iterations", stat_json(q.iterations)},
                            {"path_length", stat_json(q.path_length)}});
        json gj = {{"assignment", g.assignment}, {"sweep", sweep}, {"dof", g.dof}, {"sequences", seqs}};
        if (g.paper.valid) {
            json p = {{"min", {{"sequence", g.paper.min_sequence}, {"time", g.paper.min}}},
                      {"max", {{"sequence", g.paper.max_sequence}, {"time", g.paper.max}}},
                      {"mean", g.paper.mean}};
            p["trivial"] = g.paper.has_trivial ? json{{"sequence", g.paper.trivial_sequence}, {"time", g.paper.trivial}} : json(nullptr);
            gj["paper"] = p;
            gj["histogram"] = {{"edges", g.histogram.edges}, {"counts", g.histogram.counts}};
        }
        if (!g.vs_ompl.empty()) {
            json v = json::array();
            for (const VsOmpl& c : g.vs_ompl)
                v.push_back({{"sequence", c.sequence},
                             {"ompl_planner", c.ompl_planner},
                             {"qsplan_median", c.qsplan_median},
                             {"ompl_median", c.ompl_median},
                             {"qsplan_success", c.qsplan_success},
                             {"ompl_success", c.ompl_success},
                             {"median_ratio", c.median_ratio},
                             {"ompl_uncertified", c.ompl_uncertified}});
            gj["vs_ompl"] = v;
        }
        groups.push_back(std::move(gj));
    }
    return {{"runs", s.runs},
            {"runs_expected", s.runs_expected},
            {"complete", s.runs_expected == 0 || s.runs >= s.runs_expected},
            {"time_rule", "unsolved runs count at their time limit in time statistics; seconds, path shortcutting excluded"},
            {"groups", groups}};
}

std::string summary_preamble(const Summary& s) {
    std::string t = std::to_string(s.runs) + " runs";
    if (s.runs_expected) t += " of " + std::to_string(s.runs_expected);
    return t + ". Times in seconds, path shortcutting excluded; an unsolved run counts at its time limit "
               "in the time columns and separately in the success rate.";
}

std::string group_heading(const GroupSummary& g) {
    return (g.assignment.empty() ? std::string("Results") : g.assignment) + " (" + std::to_string(g.dof) + " dof)";
}

Table sequence_table(const GroupSummary& g) {
    Table t{{"tool", "sequence", "levels", "runs", "success", "mean", "median", "min", "max", "iterations (median)"},
            {false, false, false, true, true, true, true, true, true, true},
            {}};
    for (const SequenceSummary& q : g.sequences) {
        std::string levels;
        for (const auto& l : q.levels) levels += (levels.empty() ? "" : " ") + l;
        std::vector<std::string> row{q.tool + (q.tool == "ompl" ? " " + q.planner : ""), q.sequence, levels,
                                     std::to_string(q.runs) + (q.errors ? " (" + std::to_string(q.errors) + " failed to run)" : "")};
        if (q.runs == q.errors)
            row.insert(row.end(), 6, "n/a");
        else
            row.insert(row.end(), {pct(q.success_rate), fmt(q.time.mean), fmt(q.time.median), fmt(q.time.min),
                                   fmt(q.time.max), count(q.iterations.median)});
        t.rows.push_back(std::move(row));
    }
    return t;
}

std::string paper_sentence(const GroupSummary& g) {
    if (!g.paper.valid) return "";
    const std::size_t sequences = std::accumulate(g.histogram.counts.begin(), g.histogram.counts.end(), std::size_t{0});
    return "Over the " + std::to_string(sequences) + " sequences (mean time each): min " + fmt(g.paper.min) + " (" +
           g.paper.min_sequence + "), max " + fmt(g.paper.max) + " (" + g.paper.max_sequence + "), mean " +
           fmt(g.paper.mean) +
           (g.paper.has_trivial ? ", trivial " + fmt(g.paper.trivial) + " (" + g.paper.trivial_sequence + ")."
                                : ", no trivial sequence in the set.");
}

Table vs_ompl_table(const GroupSummary& g) {
    Table t{{"sequence", "OMPL planner", "qsplan median", "OMPL median", "OMPL / qsplan", "qsplan success", "OMPL success",
             "OMPL paths not certified"},
            {false, false, true, true, true, true, true, true},
            {}};
    for (const VsOmpl& v : g.vs_ompl)
        t.rows.push_back({v.sequence, v.ompl_planner, fmt(v.qsplan_median), fmt(v.ompl_median), fmt(v.median_ratio),
                          pct(v.qsplan_success), pct(v.ompl_success), pct(v.ompl_uncertified)});
    return t;
}

namespace {

std::string markdown(const Table& t) {
    std::string md = "|";
    for (const auto& h : t.header) md += " " + h + " |";
    md += "\n|";
    for (const bool right : t.numeric) md += right ? "---:|" : "---|";
    md += "\n";
    for (const auto& row : t.rows) {
        md += "|";
        for (const auto& c : row) md += " " + c + " |";
        md += "\n";
    }
    return md;
}

}  // namespace

std::string to_markdown(const Summary& s) {
    std::string md = "# Bench summary\n\n" + summary_preamble(s) + "\n";
    for (const GroupSummary& g : s.groups) {
        md += "\n## " + group_heading(g) + "\n\n" + markdown(sequence_table(g));
        if (g.paper.valid) md += "\n" + paper_sentence(g) + "\n";
        if (!g.vs_ompl.empty()) md += "\n" + markdown(vs_ompl_table(g));
    }
    return md;
}

json deterministic_view(const json& summary) {
    json out = summary;
    if (!out.contains("groups")) return out;
    for (auto& g : out["groups"]) {
        g.erase("paper");
        g.erase("histogram");
        g.erase("vs_ompl");
        for (auto& q : g["sequences"]) q.erase("time");
    }
    return out;
}

}  // namespace qs::bench
