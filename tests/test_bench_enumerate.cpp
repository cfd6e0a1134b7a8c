// qsplan bench: sequence enumeration, sweeps and shards.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <set>

#include "engine/planner/qrrt.hpp"
#include "tools/scenes/toy_models.hpp"
#include "tools/bench/enumerate.hpp"
#include "tools/bench/plan.hpp"
#include "tools/bench/sweep.hpp"

using namespace qs;
using namespace qs::bench;

namespace {

void check_enumeration(const Model& m, std::size_t J) {
    const auto seqs = all_sequences(m);
    REQUIRE(seqs.size() == (std::size_t{1} << J));
    std::set<std::vector<std::uint16_t>> distinct;
    std::set<std::string> names;
    for (const BenchSequence& s : seqs) {
        distinct.insert(s.levels);
        names.insert(s.name);
        REQUIRE(!s.levels.empty());
        CHECK(s.levels.back() == m.levels.size() - 1);
        CHECK(m.levels[s.levels.back()].full);
        for (std::size_t i = 1; i < s.levels.size(); ++i) {
            CHECK(s.levels[i - 1] < s.levels[i]);
            CHECK(s.dims[i - 1] < s.dims[i]);  // strictly nested: each a strict simplification of the next
        }
        CHECK(check_sequence(m, s.as_sequence()).has_value());
        CHECK(s.level_names.size() == s.levels.size());
    }
    CHECK(distinct.size() == seqs.size());
    CHECK(names.size() == seqs.size());
    CHECK(seqs.front().trivial());
    CHECK(seqs.back().levels.size() == J + 1);
}

}  // namespace

TEST_CASE("all 2^J sequences of a planar arm, named as the paper does") {
    const Model m = toy::planar_arm(5, 0.3, 0.02, 2.9, {1, 2, 3, 4});
    check_enumeration(m, 4);
    const auto seqs = all_sequences(m);
    CHECK(seqs.front().name == "QRRT_(5)");
    CHECK(seqs[1].name == "QRRT_(1,5)");
    CHECK(seqs.back().name == "QRRT_(1,2,3,4,5)");
}

TEST_CASE("the narrow-passage snake: 2^3 sequences over R2, SE2, SE2 x R^1") {
    const Model m = toy::planar_snake(2, 0.3, {1});
    REQUIRE(m.levels.size() == 4);
    check_enumeration(m, 3);
    const auto seqs = all_sequences(m);
    bool found = false;
    for (const auto& s : seqs)
        if (s.name == "QRRT_(2,5)") {
            found = true;
            CHECK(s.level_names.front() == m.levels[0].name);
        }
    CHECK(found);
}

TEST_CASE("a spatial snake enumerates too") {
    const Model m = toy::spatial_snake(3, 0.3, {1, 2});
    check_enumeration(m, m.levels.size() - 1);
}

TEST_CASE("select_sequences: all, file, lists and unknown names") {
    Model m = toy::planar_arm(3, 0.3, 0.02, 2.9, {1, 2});
    m.problem.sequences = {{"best", {0, 2}}, {"plain", {2}}};
    auto all = select_sequences(m, "all");
    REQUIRE(all);
    CHECK(all->size() == 4);
    auto file = select_sequences(m, "file");
    REQUIRE(file);
    REQUIRE(file->size() == 2);
    CHECK((*file)[0].name == "best");
    CHECK((*file)[0].dims == std::vector<int>{1, 3});
    auto list = select_sequences(m, "plain,QRRT_(2,3)");
    REQUIRE(list);
    REQUIRE(list->size() == 2);
    CHECK((*list)[0].trivial());
    CHECK((*list)[1].levels == std::vector<std::uint16_t>{1, 2});
    CHECK(!select_sequences(m, "nope"));
    CHECK(!select_sequences(m, "best,best"));
    CHECK(!select_sequences(m, "best,"));
}

TEST_CASE("sweeps: lists, inclusive ranges both ways, products") {
    auto a = parse_sweep("alpha=0.34:0.25:-0.03");
    REQUIRE(a);
    CHECK(a->values == std::vector<double>{0.34, 0.31, 0.28, 0.25});
    auto b = parse_sweep("links=5:8:1");
    REQUIRE(b);
    CHECK(b->values == std::vector<double>{5, 6, 7, 8});
    auto c = parse_sweep("alpha=0.125,0.12,0.115");
    REQUIRE(c);
    CHECK(c->values.size() == 3);
    CHECK(!parse_sweep("alpha"));
    CHECK(!parse_sweep("alpha=1:2:-1"));
    CHECK(!parse_sweep("alpha=1:2:0"));
    CHECK(!parse_sweep("alpha=1,x"));
    CHECK(!parse_sweep("alpha=1,1"));
    CHECK(!parse_sweep("9x=1"));
    const auto points = assignments({*b, *c});
    REQUIRE(points.size() == 12);
    CHECK(points[0].label == "links=5,alpha=0.125");
    CHECK(points[11].label == "links=8,alpha=0.115");
    CHECK(assignments({}).size() == 1);
    CHECK(assignments({}).front().label.empty());
}

TEST_CASE("shards are disjoint, complete and 1-based") {
    CHECK(!parse_shard("0/3"));
    CHECK(!parse_shard("4/3"));
    CHECK(!parse_shard("1/0"));
    CHECK(!parse_shard("a/3"));
    CHECK(!parse_shard("1/3x"));
    std::vector<BenchPoint> points(2);
    for (auto& p : points) {
        p.model = toy::planar_arm(3, 0.3, 0.02, 2.9, {1, 2});
        p.sequences = all_sequences(p.model);
    }
    const auto runs = build_runs(points, 5, 100, "");
    REQUIRE(runs.size() == 2 * 5 * 4);
    for (std::size_t i = 0; i < runs.size(); ++i) {
        CHECK(runs[i].index == i);
        CHECK(runs[i].seed == 100 + runs[i].run);  // every sequence sees the same seeds
    }
    for (const std::uint32_t n : {1u, 3u, 7u}) {
        std::vector<int> owners(runs.size(), 0);
        for (std::uint32_t i = 1; i <= n; ++i) {
            auto s = parse_shard(std::to_string(i) + "/" + std::to_string(n));
            REQUIRE(s);
            for (const RunSpec& r : runs)
                if (s->contains(r.index)) ++owners[r.index];
        }
        for (const int o : owners) CHECK(o == 1);
    }
}
