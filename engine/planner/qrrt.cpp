#include "engine/planner/qrrt.hpp"

#include <cassert>

namespace qs {

const char* to_string(StopReason reason) {
    switch (reason) {
        case StopReason::Solved: return "solved";
        case StopReason::TimeLimit: return "time";
        case StopReason::IterationLimit: return "iterations";
        case StopReason::Interrupted: return "interrupted";
    }
    return "?";
}

Expected<void, std::string> check_sequence(const Model& model, const Sequence& sequence) {
    if (sequence.levels.empty()) return fail("sequence '" + sequence.name + "' has no levels");
    for (std::size_t i = 0; i < sequence.levels.size(); ++i)
        if (sequence.levels[i] >= model.levels.size())
            return fail("sequence '" + sequence.name + "' names level " + std::to_string(sequence.levels[i]) +
                   ", but the model has " + std::to_string(model.levels.size()));
    const Level& last = model.levels[sequence.levels.back()];
    if (!last.full) return fail("sequence '" + sequence.name + "' does not end with the full robot");
    for (std::size_t i = 1; i < sequence.levels.size(); ++i) {
        const Level& a = model.levels[sequence.levels[i - 1]];
        const Level& b = model.levels[sequence.levels[i]];
        if (!is_quotient(a, b)) return fail("in sequence '" + sequence.name + "', " + a.name + " is not a strict simplification of " + b.name);
    }
    if (model.problem.start.size() != last.stride || model.problem.goal.size() != last.stride)
        return fail("start and goal must have " + std::to_string(last.stride) + " storage coordinates");
    return {};
}

namespace detail {

std::vector<LevelSetup> setup_levels(const Model& model, const Sequence& sequence, const Settings& settings) {
    assert(check_sequence(model, sequence).has_value());
    const Level& full = model.full_level();
    const double full_extent = metric_for(full).extent;
    std::vector<LevelSetup> out;
    out.reserve(sequence.levels.size());
    for (const std::uint16_t index : sequence.levels) {
        const Level& lv = model.levels[index];
        LevelSetup s;
        s.level = index;
        s.metric = metric_for(lv);
        s.start.resize(lv.stride);
        s.goal.resize(lv.stride);
        project(full, lv, model.problem.start.data(), s.start.data());
        project(full, lv, model.problem.goal.data(), s.goal.data());
        // OMPL's SelfConfig: range 0 means 0.2 x the level's own extent. Scope::Full takes the
        // full space's extent on every level instead (the same absolute range and step).
        const double range_extent = settings.range_scope == Scope::Full ? full_extent : s.metric.extent;
        const double step_extent = settings.resolution_scope == Scope::Full ? full_extent : s.metric.extent;
        s.range = settings.range > 0 ? settings.range : settings.range_fraction * range_extent;
        s.step = settings.resolution * step_extent;
        s.fine_step = fine_resolution(settings.resolution) * step_extent;
        s.sweep = sweep_bound(model, lv);
        s.fine_move = fine_move(model);
        out.push_back(std::move(s));
    }
    return out;
}

std::size_t least_nodes(const std::uint64_t* nodes, std::size_t active) {
    assert(active > 0);
    std::size_t best = active - 1;
    for (std::size_t i = active - 1; i-- > 0;)
        if (nodes[i] < nodes[best]) best = i;
    return best;
}

}  // namespace detail

}  // namespace qs
