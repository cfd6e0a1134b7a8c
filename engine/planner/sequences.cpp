#include "engine/planner/sequences.hpp"

#include <algorithm>
#include <map>

#include "engine/planner/qrrt.hpp"

namespace qs {

std::string paper_name(const Model& model, const std::vector<std::uint16_t>& levels) {
    std::string name = "QRRT_(";
    for (std::size_t i = 0; i < levels.size(); ++i) {
        if (i) name += ',';
        name += std::to_string(model.levels[levels[i]].dimension);
    }
    return name + ")";
}

namespace {

// Names the subsets as enumerate_sequences documents.
std::vector<Sequence> named(const Model& model, std::vector<std::vector<std::uint16_t>> subsets) {
    std::map<std::string, int> uses;
    for (const auto& s : subsets) ++uses[paper_name(model, s)];
    std::vector<Sequence> out;
    for (auto& s : subsets) {
        std::string name = paper_name(model, s);
        if (uses[name] > 1) {
            name += '[';
            for (std::size_t i = 0; i < s.size(); ++i) name += (i ? "," : "") + model.levels[s[i]].name;
            name += ']';
        }
        out.push_back({std::move(name), std::move(s)});
    }
    return out;
}

}  // namespace

std::vector<Sequence> enumerate_sequences(const Model& model) {
    const std::size_t J = model.levels.empty() ? 0 : model.levels.size() - 1;
    if (model.levels.empty() || J > 20) return {};
    const auto full = static_cast<std::uint16_t>(J);
    std::vector<std::vector<std::uint16_t>> subsets;
    for (std::uint32_t mask = 0; mask < (1u << J); ++mask) {
        std::vector<std::uint16_t> levels;
        for (std::uint16_t l = 0; l < J; ++l)
            if (mask & (1u << l)) levels.push_back(l);
        levels.push_back(full);
        if (!check_sequence(model, Sequence{"", levels})) continue;
        subsets.push_back(std::move(levels));
    }
    std::stable_sort(subsets.begin(), subsets.end(), [](const auto& a, const auto& b) {
        return a.size() != b.size() ? a.size() < b.size() : a < b;
    });
    return named(model, std::move(subsets));
}

std::vector<Sequence> pruned_sequences(const Model& model) {
    if (model.levels.empty()) return {};
    const auto J = static_cast<std::uint16_t>(model.levels.size() - 1);
    std::vector<std::vector<std::uint16_t>> subsets;
    const auto add = [&](std::vector<std::uint16_t> levels) {
        std::sort(levels.begin(), levels.end());
        levels.push_back(J);
        if (!check_sequence(model, Sequence{"", levels})) return;
        if (std::find(subsets.begin(), subsets.end(), levels) != subsets.end()) return;
        subsets.push_back(std::move(levels));
    };
    add({});
    for (std::uint16_t l = 0; l < J; ++l) add({l});
    for (const int first : {static_cast<int>(J) - 1, static_cast<int>(J) - 2}) {
        std::vector<std::uint16_t> every_second;
        for (int l = first; l >= 0; l -= 2) every_second.push_back(static_cast<std::uint16_t>(l));
        if (!every_second.empty()) add(every_second);
    }
    std::vector<std::uint16_t> all;
    for (std::uint16_t l = 0; l < J; ++l) all.push_back(l);
    add(all);
    // The enumeration's names, so that a candidate is called as `qsplan bench` calls it.
    const std::vector<Sequence> every = enumerate_sequences(model);
    std::vector<Sequence> out = named(model, subsets);
    for (Sequence& s : out)
        for (const Sequence& e : every)
            if (e.levels == s.levels) s.name = e.name;
    return out;
}

std::vector<Sequence> auto_candidates(const Model& model) {
    if (!model.problem.default_sequence && model.problem.sequences.size() >= 2) return model.problem.sequences;
    return pruned_sequences(model);
}

}  // namespace qs
