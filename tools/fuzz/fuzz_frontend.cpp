// The front end's fuzz target: lex, parse, check and compile arbitrary bytes, then assert the
// invariants any input must keep. Built three ways: with libFuzzer (clang, QSPLAN_FUZZ=ON),
// with replay_main.cpp as an ordinary program over a corpus, and linked into the test suite.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "dsl/compile.hpp"
#include "dsl/source.hpp"
#include "dsl/syntax.hpp"
#include "dsl/token.hpp"

namespace {

[[noreturn]] void broken(const char* what) {
    std::fprintf(stderr, "fuzz_frontend: invariant broken: %s\n", what);
    std::abort();
}

// Includes are served from memory: "a.qs" (anywhere) holds a let, everything else is missing,
// so the include paths (resolution, cycles, depth, missing files) run without the disk.
qs::Expected<std::string, std::string> memory_loader(const std::string& path) {
    if (path.size() >= 4 && path.compare(path.size() - 4, 4, "a.qs") == 0)
        return std::string("let included = 1\ninclude \"a.qs\"\n");
    return qs::fail<std::string>("no such file");
}

void round_trip(std::string_view text) {
    qs::dsl::DiagSink sink;
    const auto toks = qs::dsl::lex(text, 0, sink);
    const qs::dsl::Tree tree = qs::dsl::parse(text, 0, toks, sink);
    if (!sink.empty()) return;
    const std::string printed = qs::dsl::print(tree);
    qs::dsl::DiagSink sink2;
    const auto toks2 = qs::dsl::lex(printed, 0, sink2);
    const qs::dsl::Tree tree2 = qs::dsl::parse(printed, 0, toks2, sink2);
    if (!sink2.empty()) {
        std::fprintf(stderr, "%s\n---\n%s", printed.c_str(), qs::render(qs::dsl::resolve({{"printed", printed}}, sink2)).c_str());
        broken("the printed tree does not parse");
    }
    if (!qs::dsl::same_tree(tree, tree2)) broken("parse(print(parse(x))) != parse(x)");
    if (qs::dsl::print(tree2) != printed) broken("print is not idempotent");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    round_trip(text);
    const qs::dsl::Loader loader = memory_loader;
    // Lower counts than the documented limits keep each input fast; the limit paths still run.
    const qs::dsl::Limits limits{64, 20000};
    const auto result = qs::dsl::compile("fuzz.qs", text, {}, loader, limits);
    if (result) {
        const qs::Model& m = *result;
        if (m.levels.empty() || !m.levels.back().full) broken("a model without its full level");
        if (m.problem.sequences.empty()) broken("a model without a sequence");
        if (m.problem.start.size() != m.levels.back().stride) broken("start does not match the full level");
        for (const qs::Level& l : m.levels) {
            if (l.lower.size() != l.stride || l.upper.size() != l.stride) broken("level bounds do not match the stride");
            if (l.body_begin > l.body_end || l.body_end > m.bodies.size()) broken("a body range out of bounds");
            if (l.pair_end > m.self_pairs.a.size()) broken("a pair range out of bounds");
        }
        return 0;
    }
    const qs::Diagnostics& d = result.error();
    if (d.empty()) broken("a failure without diagnostics");
    if (d.size() > qs::dsl::kMaxErrors + 1) broken("more diagnostics than the cap");
    for (const qs::Diagnostic& x : d) {
        if (x.message.empty()) broken("an empty message");
        if (x.line > 0 && (x.column < 1 || x.length < 1)) broken("a located diagnostic without a column");
        if (x.line_text.find('\n') != std::string::npos) broken("a source line with a newline");
    }
    (void)qs::render(d);
    return 0;
}
