#include "tools/bench/enumerate.hpp"

#include <algorithm>

#include "engine/planner/sequences.hpp"

namespace qs::bench {

namespace {

BenchSequence make(const Model& model, std::string name, std::vector<std::uint16_t> levels) {
    BenchSequence s;
    s.name = std::move(name);
    s.levels = std::move(levels);
    for (const auto l : s.levels) {
        s.level_names.push_back(model.levels[l].name);
        s.dims.push_back(model.levels[l].dimension);
    }
    return s;
}

// Splits at commas outside parentheses and brackets: enumerated names hold commas, "QRRT_(2,4)".
std::vector<std::string> split_names(std::string_view text) {
    std::vector<std::string> out(1);
    int depth = 0;
    for (const char c : text) {
        if (c == '(' || c == '[') ++depth;
        if (c == ')' || c == ']') --depth;
        if (c == ',' && depth == 0) out.emplace_back();
        else out.back() += c;
    }
    return out;
}

}  // namespace

std::string paper_name(const Model& model, const std::vector<std::uint16_t>& levels) { return qs::paper_name(model, levels); }

std::vector<BenchSequence> all_sequences(const Model& model) {
    std::vector<BenchSequence> out;
    for (Sequence& s : enumerate_sequences(model)) out.push_back(make(model, std::move(s.name), std::move(s.levels)));
    return out;
}

std::vector<BenchSequence> file_sequences(const Model& model) {
    std::vector<BenchSequence> out;
    for (const Sequence& s : model.problem.sequences) out.push_back(make(model, s.name, s.levels));
    return out;
}

Expected<std::vector<BenchSequence>, std::string> select_sequences(const Model& model, std::string_view spec) {
    if (spec == "all") return all_sequences(model);
    if (spec == "file") {
        auto seqs = file_sequences(model);
        if (seqs.empty()) seqs.push_back(make(model, "trivial", {static_cast<std::uint16_t>(model.levels.size() - 1)}));
        return seqs;
    }
    const auto file = file_sequences(model);
    const auto every = all_sequences(model);
    std::vector<BenchSequence> out;
    for (const std::string& name : split_names(spec)) {
        if (name.empty()) return fail(std::string("--sequences: an empty name in '") + std::string(spec) + "'");
        const auto pick = [&](const std::vector<BenchSequence>& from) -> const BenchSequence* {
            for (const auto& s : from)
                if (s.name == name) return &s;
            return nullptr;
        };
        if (name == "auto") {
            BenchSequence a;
            a.name = "auto";
            a.candidates = auto_candidates(model);
            for (const Sequence& c : a.candidates) a.level_names.push_back(c.name);
            for (const auto& o : out)
                if (o.name == a.name) return fail(std::string("--sequences: 'auto' is listed twice"));
            out.push_back(std::move(a));
            continue;
        }
        const BenchSequence* s = pick(file);
        if (!s) s = pick(every);
        if (!s && name == "trivial") s = &every.front();
        if (!s) {
            std::string known;
            for (const auto& f : file) known += (known.empty() ? "" : ", ") + f.name;
            return fail("--sequences: no sequence '" + name + "' (the file has: " +
                        (known.empty() ? std::string("none") : known) + "; 'all' enumerates every one)");
        }
        for (const auto& o : out)
            if (o.name == s->name) return fail("--sequences: '" + name + "' is listed twice");
        out.push_back(*s);
    }
    return out;
}

}  // namespace qs::bench
