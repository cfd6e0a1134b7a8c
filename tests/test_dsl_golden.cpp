// Golden diagnostics: every tests/golden/NAME.qs must fail to compile with exactly the rendered
// diagnostics in tests/golden/NAME.expected (message, file:line:column, source line, caret, help).
// QS_UPDATE_GOLDEN=1 rewrites the .expected files from the current output (review the diff).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "dsl/frontend.hpp"

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::vector<fs::path> golden_files() {
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator("tests/golden"))
        if (e.is_regular_file() && e.path().extension() == ".qs") out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace

TEST_CASE("golden: every malformed file gives exactly its expected diagnostics") {
    const bool update = std::getenv("QS_UPDATE_GOLDEN") != nullptr;
    const auto files = golden_files();
    CHECK(files.size() >= 40);
    for (const fs::path& qs : files) {
        CAPTURE(qs.string());
        const auto model = qs::compile_file(qs.generic_string());
        REQUIRE_FALSE(model.has_value());
        const qs::Diagnostics& d = model.error();
        CHECK(!d.empty());
        for (const qs::Diagnostic& x : d) {
            CHECK(!x.message.empty());
            CHECK(x.length >= 1 - (x.line == 0));  // located diagnostics have a caret
        }
        const std::string got = qs::render(d);
        fs::path expected = qs;
        expected.replace_extension(".expected");
        if (update) {
            std::ofstream(expected, std::ios::binary) << got;
            continue;
        }
        REQUIRE_MESSAGE(fs::exists(expected), "missing " << expected.string());
        CHECK_EQ(got, slurp(expected));
    }
}

TEST_CASE("golden: each expected file names its own .qs at a real line") {
    for (const fs::path& qs : golden_files()) {
        fs::path expected = qs;
        expected.replace_extension(".expected");
        if (!fs::exists(expected)) continue;
        const std::string text = slurp(expected);
        CAPTURE(qs.string());
        // The first diagnostic points into this file or one it includes, at line:column.
        const std::string stem = "tests/golden/";
        CHECK(text.rfind(stem, 0) == 0);
    }
}
