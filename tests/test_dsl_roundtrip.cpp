// The canonical printer's round trip over every .qs file in the repository, and a deterministic
// mutation fuzz (fixed seed, bounded count) through the fuzz target, so that every test run fuzzes.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "dsl/source.hpp"
#include "dsl/syntax.hpp"
#include "dsl/token.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace fs = std::filesystem;

namespace {

std::vector<std::string> seed_texts() {
    std::vector<std::string> out;
    for (const char* dir : {"tests/qs", "robots", "tests/golden", "tools/fuzz/corpus"}) {
        std::error_code ec;
        if (!fs::is_directory(dir, ec)) continue;
        std::vector<fs::path> files;
        for (const auto& e : fs::recursive_directory_iterator(dir, ec))
            if (e.is_regular_file()) files.push_back(e.path());
        std::sort(files.begin(), files.end());  // a fixed order: the fuzz below must be repeatable
        for (const fs::path& f : files) {
            std::ifstream in(f, std::ios::binary);
            out.emplace_back((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        }
    }
    return out;
}

struct Parsed {
    qs::dsl::DiagSink sink;
    qs::dsl::Tree tree;
};

Parsed parse(std::string_view text) {
    Parsed p;
    const auto toks = qs::dsl::lex(text, 0, p.sink);
    p.tree = qs::dsl::parse(text, 0, toks, p.sink);
    return p;
}

// splitmix64: tiny, and the same sequence on every platform.
struct Rng {
    std::uint64_t s;
    std::uint64_t next() {
        std::uint64_t z = (s += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }
    std::size_t below(std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(next() % n); }
};

}  // namespace

TEST_CASE("round trip: parse(print(parse(x))) == parse(x) for every .qs in the repository") {
    const auto texts = seed_texts();
    REQUIRE(texts.size() >= 40);
    std::size_t checked = 0;
    for (const std::string& text : texts) {
        const Parsed a = parse(text);
        if (!a.sink.empty()) continue;  // golden files with parse errors
        const std::string printed = qs::dsl::print(a.tree);
        const Parsed b = parse(printed);
        CAPTURE(printed);
        CHECK(b.sink.empty());
        CHECK(qs::dsl::same_tree(a.tree, b.tree));
        CHECK(qs::dsl::print(b.tree) == printed);
        ++checked;
    }
    CHECK(checked >= 30);
}

TEST_CASE("the printer is canonical: layout and spelling do not matter") {
    const Parsed a = parse("let a = (1+2) *3 deg;let b=-a\nworld plane{bounds (0,0)(1,1)}");
    const Parsed b = parse("let a = (1 + 2) * 3 deg\nlet b = -a\nworld plane {\n  bounds (0, 0) (1, 1)\n}\n");
    REQUIRE(a.sink.empty());
    REQUIRE(b.sink.empty());
    CHECK(qs::dsl::same_tree(a.tree, b.tree));
    CHECK(qs::dsl::print(a.tree) == "let a = (1 + 2) * 3 deg\nlet b = -a\nworld plane {\n  bounds (0, 0) (1, 1)\n}\n");
    const Parsed c = parse("let a = 1 + 2 * 3");
    const Parsed d = parse("let a = (1 + 2) * 3");
    CHECK_FALSE(qs::dsl::same_tree(c.tree, d.tree));
}

TEST_CASE("mutation fuzz: fixed seed, bounded count, through the fuzz target") {
    const auto seeds = seed_texts();
    REQUIRE(!seeds.empty());
    static const std::array<std::string_view, 24> dict = {
        "(", ")", "{", "}", ",", "-", "..", " deg", "1e308", "\n", "let x = ", "include \"a.qs\"\n",
        "for i in 0 .. 3 { ", "keep ", "position disk 0.1", " 0 ", "/", "*", "#", "\"", "repeat 3 link q { joint fixed }",
        "sqrt(", "nan", "1e-400"};
    Rng rng{20261214};
    const int count = 60000;
    // What the mutations made: inputs unlike their seed, and of those how many still parse, so
    // that a mutator that changes nothing (or only breaks the syntax) fails here.
    int mutated = 0, parsing = 0, not_parsing = 0;
    for (int k = 0; k < count; ++k) {
        const std::string& seed = seeds[rng.below(seeds.size())];
        std::string s = seed;
        const std::size_t edits = 1 + rng.below(6);
        for (std::size_t e = 0; e < edits; ++e) {
            const std::size_t at = rng.below(s.size() + 1);
            switch (rng.below(6)) {
                case 0: if (!s.empty() && at < s.size()) s[at] = static_cast<char>(rng.next()); break;
                case 1: s.insert(at, dict[rng.below(dict.size())]); break;
                case 2: s.erase(at, rng.below(16)); break;
                case 3: s.insert(at, s.substr(rng.below(s.size() + 1), rng.below(64))); break;
                case 4: {
                    const std::string& o = seeds[rng.below(seeds.size())];
                    s = s.substr(0, at) + o.substr(std::min(o.size(), at));
                    break;
                }
                default: if (at < s.size() && s[at] >= '0' && s[at] <= '9') s.insert(at, "9999999"); break;
            }
        }
        if (s != seed) {
            ++mutated;
            ++(parse(s).sink.empty() ? parsing : not_parsing);
        }
        // The target aborts, failing the test, if an invariant breaks.
        LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
    }
    MESSAGE(mutated, " of ", count, " inputs mutated: ", parsing, " parse, ", not_parsing, " do not");
    CHECK(mutated > count * 9 / 10);
    CHECK(parsing > count / 20);
    CHECK(not_parsing > count / 20);
}
