// qsplan bench: the append-only runs log and resuming after a torn last line.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tools/bench/jsonl.hpp"

using namespace qs::bench;

namespace {

std::string temp_path(const char* name) {
    return (std::filesystem::temp_directory_path() / (std::string("qs_bench_") + std::to_string(getpid()) + "_" + name)).string();
}

RunRecord make(std::uint64_t index, bool solved) {
    RunRecord r;
    r.index = index;
    r.assignment = "alpha=0.115";
    r.sweep = {{"alpha", 0.115}};
    r.sequence = "QRRT_(2,4)";
    r.levels = {"R2", "disk_link"};
    r.dims = {2, 4};
    r.dof = 4;
    r.run = static_cast<std::uint32_t>(index);
    r.seed = 1 + index;
    r.time_limit_s = 60;
    r.solved = solved;
    r.stop = solved ? "solved" : "time";
    r.time_s = 0.25 * static_cast<double>(index);
    r.recheck_time_s = 0.125 * static_cast<double>(index);
    r.iterations = 1000 + index;
    r.collision_checks = 5000 + index;
    r.simplify_checks = 700 + index;
    r.nodes = {10, 20};
    r.path_length = solved ? 4.5 : 0;
    return r;
}

}  // namespace

TEST_CASE("records round-trip through JSON") {
    const RunRecord r = make(3, true);
    auto back = record_from_json(to_json(r));
    REQUIRE(back);
    CHECK(back->key() == r.key());
    CHECK(back->key() == run_key("alpha=0.115", Tool::Qsplan, "QRRT_(2,4)", 3));
    CHECK(back->iterations == r.iterations);
    CHECK(back->time_s == r.time_s);
    CHECK(back->recheck_time_s == r.recheck_time_s);
    CHECK(back->collision_checks == r.collision_checks);
    CHECK(back->simplify_checks == r.simplify_checks);
    CHECK(back->nodes == r.nodes);
    CHECK(back->sweep == r.sweep);
    CHECK(!record_from_json(nlohmann::json::array()));
    nlohmann::json bad = to_json(r);
    bad["solved"] = "yes";
    CHECK(!record_from_json(bad));
    bad = to_json(r);
    bad.erase("sequence");
    CHECK(!record_from_json(bad));
}

TEST_CASE("append, kill mid-line, resume: the torn line is ignored and cut, no run is lost") {
    const std::string path = temp_path("runs.jsonl");
    std::filesystem::remove(path);
    {
        auto missing = read_log(path);
        REQUIRE(missing);
        CHECK(missing->runs.empty());
    }
    {
        auto w = LogWriter::open(path, 0, true);
        REQUIRE(w);
        for (int i = 0; i < 3; ++i) REQUIRE(w->append(make(static_cast<std::uint64_t>(i), i % 2 == 0)));
    }
    // A kill during a write leaves part of a line.
    {
        std::ofstream out(path, std::ios::app | std::ios::binary);
        out << R"({"index":3,"tool":"qsplan","assign)";
    }
    auto log = read_log(path);
    REQUIRE(log);
    CHECK(log->runs.size() == 3);
    CHECK(log->torn_tail);
    CHECK(log->warnings.empty());
    CHECK(log->runs[2].index == 2);
    {
        auto w = LogWriter::open(path, log->valid_bytes, false);
        REQUIRE(w);
        REQUIRE(w->append(make(3, false)));
        REQUIRE(w->append(make(4, true)));
    }
    auto again = read_log(path);
    REQUIRE(again);
    CHECK(!again->torn_tail);
    CHECK(again->warnings.empty());
    REQUIRE(again->runs.size() == 5);
    for (std::size_t i = 0; i < 5; ++i) CHECK(again->runs[i].index == i);
    CHECK(again->runs[3].solved == false);

    // A garbled whole line (not something qsplan writes) is skipped with a warning.
    {
        std::ofstream out(path, std::ios::app | std::ios::binary);
        out << "not json\n";
    }
    auto garbled = read_log(path);
    REQUIRE(garbled);
    CHECK(garbled->runs.size() == 5);
    CHECK(garbled->warnings.size() == 1);
    // `fresh` starts over.
    {
        auto w = LogWriter::open(path, 0, true);
        REQUIRE(w);
    }
    auto fresh = read_log(path);
    REQUIRE(fresh);
    CHECK(fresh->runs.empty());
    std::filesystem::remove(path);
}
