// Every ```qs block of docs/qs-language.md parses without an error; the complete ones (a world, a
// robot and a problem) also compile. Snippets (a world alone, a quotients block, an include) are parsed
// only: they refer to robots and files defined elsewhere.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "dsl/frontend.hpp"
#include "dsl/source.hpp"
#include "dsl/syntax.hpp"
#include "dsl/token.hpp"

namespace {

struct Block {
    int line = 0;
    std::string text;
};

std::vector<Block> qs_blocks(const std::string& path) {
    std::ifstream in(path);
    std::vector<Block> out;
    std::string line;
    int n = 0;
    bool inside = false;
    while (std::getline(in, line)) {
        ++n;
        if (!inside && line == "```qs") {
            inside = true;
            out.push_back({n + 1, {}});
        } else if (inside && line == "```") {
            inside = false;
        } else if (inside) {
            out.back().text += line + "\n";
        }
    }
    return out;
}

}  // namespace

TEST_CASE("docs/qs-language.md: every qs example parses; complete files compile") {
    const auto blocks = qs_blocks("docs/qs-language.md");
    REQUIRE(blocks.size() >= 8);
    int complete = 0;
    for (const Block& b : blocks) {
        CAPTURE(b.line);
        CAPTURE(b.text);
        qs::dsl::DiagSink sink;
        const auto toks = qs::dsl::lex(b.text, 0, sink);
        const qs::dsl::Tree tree = qs::dsl::parse(b.text, 0, toks, sink);
        CHECK_MESSAGE(sink.empty(), qs::render(qs::dsl::resolve({{"docs/qs-language.md", b.text}}, sink)));
        bool world = false, robot = false, problem = false;
        for (const qs::dsl::NodeId s : tree.children(tree.root)) {
            const auto items = tree.children(s);
            if (items.empty()) continue;
            world |= tree.word(items[0]) == qs::dsl::Kw::World;
            robot |= tree.word(items[0]) == qs::dsl::Kw::Robot;
            problem |= tree.word(items[0]) == qs::dsl::Kw::Problem;
        }
        if (!(world && robot && problem)) continue;
        ++complete;
        const auto model = qs::compile_source("docs/qs-language.md", b.text);
        CHECK_MESSAGE(model.has_value(), (model ? std::string() : qs::render(model.error())));
    }
    CHECK(complete >= 2);
}

TEST_CASE("robots/: every top-level .qs compiles; every included scene parses") {
    namespace fs = std::filesystem;
    std::error_code ec;
    std::vector<fs::path> files;
    for (const auto& e : fs::recursive_directory_iterator("robots", ec))
        if (e.is_regular_file() && e.path().extension() == ".qs") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    CHECK(!files.empty());
    for (const fs::path& f : files) {
        CAPTURE(f.string());
        if (f.parent_path() == fs::path("robots")) {
            const auto model = qs::compile_file(f.generic_string());
            CHECK_MESSAGE(model.has_value(), (model ? std::string() : qs::render(model.error())));
            continue;
        }
        std::ifstream in(f, std::ios::binary);
        std::stringstream text;
        text << in.rdbuf();
        const std::string src = text.str();
        qs::dsl::DiagSink sink;
        const auto toks = qs::dsl::lex(src, 0, sink);
        (void)qs::dsl::parse(src, 0, toks, sink);
        CHECK_MESSAGE(sink.empty(), qs::render(qs::dsl::resolve({{f.generic_string(), src}}, sink)));
    }
}
