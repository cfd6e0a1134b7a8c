// qsplan bench: statistics, the summary, the OMPL log grammar and the plots.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <random>
#include <sstream>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "tools/bench/ompl_log.hpp"
#include "tools/bench/outputs.hpp"
#include "tools/bench/plots.hpp"
#include "tools/bench/stats.hpp"

using namespace qs::bench;

namespace {

RunRecord run(std::uint64_t index, const std::string& assignment, const std::string& seq, std::vector<std::string> levels,
              std::uint32_t r, bool solved, double time, std::uint64_t iterations) {
    RunRecord x;
    x.index = index;
    x.assignment = assignment;
    if (!assignment.empty()) x.sweep = {{"alpha", std::stod(assignment.substr(6))}};
    x.sequence = seq;
    x.levels = std::move(levels);
    for (std::size_t i = 0; i < x.levels.size(); ++i) x.dims.push_back(static_cast<int>(2 + 2 * i));
    x.dof = 4;
    x.run = r;
    x.seed = 1 + r;
    x.time_limit_s = 10;
    x.solved = solved;
    x.stop = solved ? "solved" : "time";
    x.time_s = time;
    x.iterations = iterations;
    x.nodes = {5};
    x.path_length = solved ? 4.0 + r : 0;
    return x;
}

std::vector<RunRecord> sample() {
    std::vector<RunRecord> rs;
    std::uint64_t i = 0;
    for (const std::string a : {"alpha=0.3", "alpha=0.12"})
        for (std::uint32_t r = 0; r < 4; ++r) {
            rs.push_back(run(i++, a, "QRRT_(4)", {"full"}, r, r != 3, 1.0 + r, 100 + r));
            rs.push_back(run(i++, a, "QRRT_(2,4)", {"R2", "full"}, r, true, 0.5, 50));
        }
    return rs;
}

}  // namespace

TEST_CASE("describe: median of odd and even counts, empty samples") {
    Stat s = describe({3, 1, 2});
    CHECK(s.median == 2);
    CHECK(s.mean == 2);
    CHECK(s.min == 1);
    CHECK(s.max == 3);
    s = describe({4, 1, 3, 2});
    CHECK(s.median == 2.5);
    CHECK(s.mean == 2.5);
    s = describe({});
    CHECK(s.mean == 0);
    CHECK(s.median == 0);
    CHECK(describe({7}).median == 7);
}

TEST_CASE("unsolved runs count at the time limit; the paper's statistics over sequences") {
    const Summary s = summarize(sample(), 16);
    REQUIRE(s.groups.size() == 2);
    CHECK(s.runs == 16);
    const GroupSummary& g = s.groups[0];
    CHECK(g.assignment == "alpha=0.3");
    REQUIRE(g.sequences.size() == 2);
    const SequenceSummary& t = g.sequences[0];
    CHECK(t.sequence == "QRRT_(4)");
    CHECK(t.runs == 4);
    CHECK(t.solved == 3);
    CHECK(t.success_rate == 0.75);
    // times 1, 2, 3 and the unsolved run at its 10 s limit.
    CHECK(t.time.mean == doctest::Approx(4.0));
    CHECK(t.time.median == doctest::Approx(2.5));
    CHECK(t.time.max == 10);
    CHECK(t.iterations.median == doctest::Approx(101.5));
    CHECK(t.path_length.max == 6);  // solved runs only
    CHECK(g.paper.valid);
    CHECK(g.paper.min_sequence == "QRRT_(2,4)");
    CHECK(g.paper.min == doctest::Approx(0.5));
    CHECK(g.paper.max_sequence == "QRRT_(4)");
    CHECK(g.paper.mean == doctest::Approx(2.25));
    CHECK(g.paper.has_trivial);
    CHECK(g.paper.trivial == doctest::Approx(4.0));
    REQUIRE(g.histogram.counts.size() == 10);
    CHECK(g.histogram.counts[1] == 1);  // 0.5 s in [0.4, 0.8)
    CHECK(g.histogram.counts[9] == 1);  // the maximum in the last bin
}

TEST_CASE("the summary does not depend on the order the runs finished in") {
    auto rs = sample();
    const auto a = to_json(summarize(rs, 16));
    std::mt19937 rng(5);
    std::shuffle(rs.begin(), rs.end(), rng);
    CHECK(to_json(summarize(rs, 16)) == a);
    CHECK(a["complete"] == true);
    const auto half = to_json(summarize(std::vector<RunRecord>(rs.begin(), rs.begin() + 5), 16));
    CHECK(half["complete"] == false);
    // The deterministic view drops the times but keeps iterations and success.
    const auto d = deterministic_view(a);
    CHECK(!d["groups"][0]["sequences"][0].contains("time"));
    CHECK(d["groups"][0]["sequences"][0]["iterations"]["median"] == 101.5);
    CHECK(!d["groups"][0].contains("paper"));
}

TEST_CASE("OMPL runs are compared with qsplan's on the same sequence") {
    auto rs = sample();
    std::uint64_t i = 100;
    for (std::uint32_t r = 0; r < 4; ++r) {
        RunRecord o = run(i++, "alpha=0.3", "QRRT_(2,4)", {"R2", "full"}, r, r < 2, 2.0, 0);
        o.tool = "ompl";
        // Run 0's path passes the certificate, run 1's not; run 2's was refused by the fine check.
        if (r < 2) o.certified = r == 0 ? 1 : 0;
        if (r == 2) o.stop = "invalid_path";
        rs.push_back(o);
    }
    const Summary s = summarize(rs, 0);
    REQUIRE(s.groups[0].vs_ompl.size() == 1);
    const VsOmpl& v = s.groups[0].vs_ompl[0];
    CHECK(v.qsplan_median == doctest::Approx(0.5));
    CHECK(v.ompl_median == doctest::Approx(6.0));  // 2, 2, 10, 10
    CHECK(v.median_ratio == doctest::Approx(12.0));
    CHECK(v.ompl_success == 0.5);
    CHECK(v.ompl_uncertified == doctest::Approx(2.0 / 3.0));  // of the 3 paths OMPL returned
    // OMPL's runs do not enter the paper's statistics.
    CHECK(s.groups[0].paper.max == doctest::Approx(4.0));
}

TEST_CASE("the OMPL log follows the grammar ompl_benchmark_statistics reads") {
    auto rs = sample();
    rs.resize(8);  // the first sweep point
    OmplLogMeta m;
    m.experiment = "narrow alpha=0.3";
    m.setup = "setup line";
    m.host = "host";
    m.date = "2026-12-14 06:00:00 UTC";
    m.cpu = "cpu";
    m.seed = 1;
    m.time_limit_s = 10;
    m.runs_per_planner = 4;
    m.total_time_s = 12;
    std::istringstream in(ompl_log(m, rs));
    std::string line;
    std::vector<std::string> lines;
    while (std::getline(in, line)) lines.push_back(line);
    REQUIRE(lines.size() > 20);
    CHECK(lines[0] == "qsplan version 0.1.0");
    CHECK(lines[1] == "Experiment narrow_alpha=0.3");  // one token
    CHECK(lines[2] == "1 experiment properties");
    CHECK(lines[3] == "alpha REAL = 0.3");
    CHECK(lines[4] == "Running on host");
    CHECK(lines[5].rfind("Starting at ", 0) == 0);
    CHECK(lines[6] == "<<<|");
    CHECK(lines[8] == "|>>>");
    CHECK(lines[12] == "1 is the random seed");
    CHECK(lines[13] == "10 seconds per run");
    CHECK(lines[14] == "0 MB per run");
    CHECK(lines[15] == "4 runs per planner");
    CHECK(lines[16] == "12 seconds spent to collect the data");
    CHECK(lines[17] == "1 enum types");
    CHECK(lines[18].rfind("status|", 0) == 0);
    CHECK(lines[19] == "2 planners");
    CHECK(lines[20] == "QRRT_(4)");
    CHECK(lines[21] == "3 common properties");
    // After the common properties: the run properties, the runs, then ".".
    std::size_t k = 25;
    const int props = std::stoi(lines[k]);
    CHECK(lines[k].find("properties for each run") != std::string::npos);
    CHECK(std::find(lines.begin() + static_cast<long>(k), lines.begin() + static_cast<long>(k) + props + 1, "time REAL") !=
          lines.begin() + static_cast<long>(k) + props + 1);
    k += static_cast<std::size_t>(props) + 1;
    CHECK(lines[k] == "4 runs");
    for (int r = 0; r < 4; ++r) {
        const std::string& row = lines[k + 1 + static_cast<std::size_t>(r)];
        // "v; v; ...; " : one "; " after each of the properties.
        std::size_t n = 0;
        for (std::size_t p = row.find("; "); p != std::string::npos; p = row.find("; ", p + 2)) ++n;
        CHECK(n == static_cast<std::size_t>(props));
        CHECK(row.substr(row.size() - 2) == "; ");
    }
    CHECK(lines[k + 5] == ".");
    CHECK(lines.back() == ".");
}

TEST_CASE("plots are SVG with the paper's markers") {
    const Summary s = summarize(sample(), 16);
    const std::string dof = plot_runtime_vs_dof(s, "t");
    CHECK(dof.rfind("<svg", 0) == 0);
    CHECK(dof.find("</svg>") != std::string::npos);
    CHECK(dof.find("trivial") != std::string::npos);
    CHECK(dof.find("<polygon") != std::string::npos);  // the mean's triangle
    const std::string h = plot_histogram(s, "t");
    CHECK(h.find("<rect") != std::string::npos);
    const std::string sw = plot_runtime_vs_sweep(s, "alpha", "t");
    CHECK(sw.find("QRRT_(2,4)") != std::string::npos);
    CHECK(sw.find("stroke-width=\"3.50\"") != std::string::npos);  // the trivial sequence, bold
    CHECK(plot_runtime_vs_sweep(s, "links", "t").empty());
    CHECK(plot_histogram(summarize({}, 0), "t").find("no finished") != std::string::npos);
}

TEST_CASE("runs that could not be carried out are counted apart, not as failures") {
    auto rs = sample();
    std::uint64_t i = 200;
    for (std::uint32_t r = 0; r < 3; ++r) {
        RunRecord o = run(i++, "alpha=0.3", "QRRT_(2,4)", {"R2", "full"}, r, r == 0, 2.0, 0);
        o.tool = "ompl";
        if (r > 0) {
            o.stop = "error";
            o.error = "qsplan_ompl: error: no such file";
        }
        rs.push_back(o);
    }
    const Summary s = summarize(rs, 0);
    const SequenceSummary* o = nullptr;
    for (const auto& q : s.groups[0].sequences)
        if (q.tool == "ompl") o = &q;
    REQUIRE(o);
    CHECK(o->runs == 3);
    CHECK(o->errors == 2);
    CHECK(o->solved == 1);
    CHECK(o->success_rate == 1.0);
    CHECK(o->time.max == 2.0);  // the failed runs do not count at the time limit
    CHECK(to_markdown(s).find("2 failed to run") != std::string::npos);
}

TEST_CASE("report.html: every sequence's row and every plot in one page, replaced whole") {
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("qs-report-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const fs::path report = dir / "report.html", old = dir / "old-report.html";
    std::ofstream(report) << "OLD";
    fs::create_hard_link(report, old);  // an in-place write would show through this link
    OutputMeta meta;
    meta.stem = "tiny";
    meta.sweep_names = {"alpha"};
    meta.runs_expected = 16;
    meta.runs_per_sequence = 4;
    const auto written = write_outputs(dir.string(), sample(), meta);
    REQUIRE_MESSAGE(written.has_value(), (written ? "" : written.error()));
    const auto text = [](const fs::path& p) {
        std::ifstream in(p);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    const std::string page = text(report);
    CHECK(text(old) == "OLD");  // replaced by a rename: the old file's contents untouched
    CHECK(page.rfind("<!DOCTYPE html>", 0) == 0);
    CHECK(page.find("</html>") != std::string::npos);
    // One table row per sequence and sweep point, as in summary.md.
    const Summary s = summarize(sample(), 16);
    for (const GroupSummary& g : s.groups) {
        CHECK(page.find("<h2>" + g.assignment + " (4 dof)</h2>") != std::string::npos);
        for (const SequenceSummary& q : g.sequences) {
            const std::string row = "<tr><td>qsplan</td><td>" + q.sequence + "</td>";
            CHECK(page.find(row) != std::string::npos);
        }
    }
    std::size_t rows = 0;
    for (std::size_t at = page.find("<tr><td>"); at != std::string::npos; at = page.find("<tr><td>", at + 1)) ++rows;
    CHECK(rows == 4);  // 2 sweep points x 2 sequences
    // Every SVG written beside it, inlined whole.
    std::size_t svgs = 0;
    for (const std::string& f : *written) {
        if (f.size() < 4 || f.compare(f.size() - 4, 4, ".svg") != 0) continue;
        ++svgs;
        CHECK(page.find(text(f)) != std::string::npos);
    }
    CHECK(svgs == 3);  // runtime_vs_dof, histogram, runtime_vs_alpha
    // Nothing but the outputs (and the hard link) is left in the directory: no temporary file.
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
    std::set<std::string> expected{"old-report.html"};
    for (const std::string& f : *written) expected.insert(fs::path(f).filename().string());
    CHECK(names == expected);
    CHECK(expected.count("report.html") == 1);
    fs::remove_all(dir);
}
