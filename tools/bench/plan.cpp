#include "tools/bench/plan.hpp"

#include "tools/common/cli_args.hpp"

namespace qs::bench {

Expected<Shard, std::string> parse_shard(std::string_view text) {
    const std::size_t slash = text.find('/');
    const auto bad = [&] { return fail("--shard: expected I/N with 1 <= I <= N (1-based), not '" + std::string(text) + "'"); };
    if (slash == std::string_view::npos) return bad();
    const auto index = cmdline::parse_number<decltype(Shard::index)>(text.substr(0, slash));
    const auto count = cmdline::parse_number<decltype(Shard::count)>(text.substr(slash + 1));
    if (!index || !count) return bad();
    Shard s;
    s.index = *index, s.count = *count;
    if (s.count < 1 || s.index < 1 || s.index > s.count) return bad();
    return s;
}

std::vector<RunSpec> build_runs(const std::vector<BenchPoint>& points, std::uint32_t runs, std::uint64_t base_seed,
                                const std::string& ompl_planner) {
    std::vector<RunSpec> out;
    std::uint64_t index = 0;
    for (std::uint32_t a = 0; a < points.size(); ++a)
        for (std::uint32_t r = 0; r < runs; ++r)
            for (std::uint32_t s = 0; s < points[a].sequences.size(); ++s) {
                out.push_back({index++, a, s, r, base_seed + r, Tool::Qsplan});
                if (!ompl_planner.empty() && !ompl_levels(points[a].sequences[s], ompl_planner).empty())
                    out.push_back({index++, a, s, r, base_seed + r, Tool::Ompl});
            }
    return out;
}

}  // namespace qs::bench
