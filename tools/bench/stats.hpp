#pragma once
// The bench summary, computed from finished runs alone (so a merge of shard logs and an
// unsharded run give the same summary): per sequence the run count, success rate and
// mean/median/min/max of time and iterations; over the sequences of one sweep point the paper's
// statistics (minimum, maximum and mean of the per-sequence mean times, and the trivial
// sequence's) and the histogram of sequences by mean time (figures 4-8, right).
//
// Unsolved runs count at their time limit in every time statistic, as the paper's averages do,
// and separately in the success rate. Runs that could not be carried out (`error`, an OMPL
// child that failed) are counted in `errors` and left out of every other statistic.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/bench/record.hpp"

namespace qs::bench {

struct Stat {
    double mean = 0, median = 0, min = 0, max = 0;
};
// Zeros for an empty sample; the median of an even count is the mean of the middle two.
[[nodiscard]] Stat describe(std::vector<double> values);

// The time a run counts with: its solve time when solved, else its time limit.
[[nodiscard]] double counted_time(const RunRecord& r);

struct SequenceSummary {
    std::string tool, planner, sequence;
    std::vector<std::string> levels;
    std::vector<int> dims;
    std::size_t runs = 0, solved = 0, errors = 0;  // runs includes errors
    // OMPL: paths it returned (solved, or refused by the fine check), and of those the ones
    // that fail the certificate (every refused one, and any solved one whose proof fails).
    std::size_t returned = 0, uncertified = 0;
    double success_rate = 0;                       // solved / (runs - errors)
    Stat time, iterations, path_length;  // path_length over solved runs only
};

struct PaperStats {
    bool valid = false;  // at least one qsplan sequence
    std::string min_sequence, max_sequence;
    double min = 0, max = 0, mean = 0;
    bool has_trivial = false;
    std::string trivial_sequence;
    double trivial = 0;
};

struct Histogram {
    std::vector<double> edges;          // bins + 1 edges, from 0
    std::vector<std::size_t> counts;    // qsplan sequences per bin of mean time
};

struct VsOmpl {
    std::string sequence, ompl_planner;
    double qsplan_median = 0, ompl_median = 0;
    double qsplan_success = 0, ompl_success = 0;
    double median_ratio = 0;  // OMPL's median / qsplan's: how many times faster qsplan is
    double ompl_uncertified = 0;  // of the paths OMPL returned, the share that fail the certificate
};

struct GroupSummary {
    std::string assignment;
    std::vector<std::pair<std::string, double>> sweep;
    int dof = 0;
    std::vector<SequenceSummary> sequences;
    PaperStats paper;
    Histogram histogram;
    std::vector<VsOmpl> vs_ompl;
};

struct Summary {
    std::size_t runs = 0;
    std::uint64_t runs_expected = 0;  // 0: unknown
    std::vector<GroupSummary> groups;  // in run order
};

// `runs` in any order; the summary follows the run index order.
[[nodiscard]] Summary summarize(std::vector<RunRecord> runs, std::uint64_t runs_expected, std::size_t histogram_bins = 10);

[[nodiscard]] nlohmann::json to_json(const Summary& s);
[[nodiscard]] std::string to_markdown(const Summary& s);

// A group's tables as text cells, which summary.md and report.html lay out each their way.
struct Table {
    std::vector<std::string> header;
    std::vector<bool> numeric;  // per column: right aligned
    std::vector<std::vector<std::string>> rows;
};
// The header line of the summary ("N runs of M. Times in seconds ..."), a group's heading, its
// per-sequence table, the sentence of the paper's statistics ("" without them) and the OMPL
// comparison (no rows without --vs-ompl).
[[nodiscard]] std::string summary_preamble(const Summary& s);
[[nodiscard]] std::string group_heading(const GroupSummary& g);
[[nodiscard]] Table sequence_table(const GroupSummary& g);
[[nodiscard]] std::string paper_sentence(const GroupSummary& g);
[[nodiscard]] Table vs_ompl_table(const GroupSummary& g);

// The summary without what depends on measured times (time statistics, the paper's statistics,
// histograms, OMPL ratios): what two benches of the same deterministic runs agree on bit for bit.
[[nodiscard]] nlohmann::json deterministic_view(const nlohmann::json& summary);

}  // namespace qs::bench
