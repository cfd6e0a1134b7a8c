// `qsplan FILE.qs --trees T.json` and `qsplan render` end to end: the trees file's bounds and
// invariants, the plan it leaves unchanged, bad trees files refused with their name and the
// output untouched, and the SVG's views framed on the content.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/cli_run.hpp"

namespace {

using qs::test::read_json;
using qs::test::read_text;
using qs::test::Run;
using qs::test::scratch;
using qs::test::write;

Run run(const std::string& args) { return qs::test::run(QS_QSPLAN, args); }
std::string at(const std::string& name) { return scratch() + "/" + name; }

// A 3-link arm in a world much larger than its reach (the SVG must frame the arm, not the world).
const char* kArm = R"(
world plane {
  bounds (-10, -10) (10, 10)
  box block { at (0.9, 0.6) size (0.3, 0.3) }
  box far { at (8, 8) size (1, 1) }
}
robot arm {
  base fixed { at (0, 0) body disk 0.05 }
  repeat 3 link l {
    joint revolute (-150 deg, 150 deg)
    body capsule 0.4 radius 0.03
    next 0.4
  }
}
quotients arm {
  R1 = keep 1 links
  R2 = keep 2 links
}
problem {
  start (0, 0, 0)
  goal (90 deg, 0, 0)
  sequence R1 R2 arm
  time 30 s
  seed 2
}
)";

// A spatial 2-link arm beside a 10 m wall in a 20 m world: framing on the world or on every
// obstacle whole would leave the arm a speck in each view.
const char* kSpatialArm = R"(
world space {
  bounds (-10, -10, -10) (10, 10, 10)
  box wall { at (0, 0.8, 0) size (10, 0.1, 10) }
}
robot sarm {
  base fixed { body box size (0.2, 0.2, 0.1) at (0, 0, 0) }
  link a1 {
    joint revolute z (-170 deg, 170 deg)
    body capsule from (0, 0, 0) to (0, 0, 0.3) radius 0.05
    next (0, 0, 0.3)
  }
  link a2 {
    joint revolute y (-120 deg, 120 deg)
    body capsule from (0, 0, 0) to (0, 0, 0.4) radius 0.04
  }
}
quotients sarm {
  R1 = keep 1 links
}
problem {
  start (0, 60 deg)
  goal (160 deg, 60 deg)
  sequence R1 sarm
  time 30 s
}
)";

// A free disk with a link (the paper's narrow passage): its trees are drawn at the base.
const char* kDisk = R"(
world plane {
  bounds (-3, -3) (3, 3)
  box upper { at (0, 1.6) size (0.2, 2.9) }    # a gap of 0.3 for the 0.2 disk: 0.2 only grazes
  box lower { at (0, -1.6) size (0.2, 2.9) }
}
robot puck {
  base planar { body disk 0.1 next 0.1 }
  link l1 {
    joint revolute (-90 deg, 90 deg)
    body capsule 0.3 radius 0.05
  }
}
quotients puck {
  R2 = position disk 0.1
}
problem {
  start (-2, 0, 0, 0)
  goal (2, 0, 0, 0)
  time 30 s
}
)";

// Every invariant of a trees file (tools/common/trees_json.hpp) against its plan's result.
void check_trees(const nlohmann::json& t, const nlohmann::json& result, std::size_t max_nodes, double lo[2], double hi[2]) {
    CHECK(t["format"] == "qsplan-trees 1");
    CHECK(t["max_nodes"] == max_nodes);
    REQUIRE(t["levels"].size() == result["levels"].size());
    for (std::size_t k = 0; k < t["levels"].size(); ++k) {
        const auto& l = t["levels"][k];
        INFO("level " << l["name"]);
        CHECK(l["name"] == result["levels"][k]["name"]);
        CHECK(l["nodes"] == result["levels"][k]["nodes"]);
        const auto& parents = l["parents"];
        const auto& p = l["positions"];
        CHECK(l["kept"] == parents.size());
        CHECK(parents.size() <= max_nodes);
        CHECK(parents.size() == std::min<std::size_t>(max_nodes, l["nodes"].get<std::size_t>()));
        REQUIRE(p.size() == 3 * parents.size());
        REQUIRE(!parents.empty());
        CHECK(parents[0] == -1);
        for (std::size_t i = 1; i < parents.size(); ++i) {
            CHECK(parents[i].get<long>() >= 0);
            CHECK(parents[i].get<long>() < static_cast<long>(i));
        }
        for (std::size_t i = 0; i < parents.size(); ++i)
            for (int c = 0; c < 2; ++c) {
                CHECK(p[3 * i + c].get<double>() >= lo[c] - 1e-5);
                CHECK(p[3 * i + c].get<double>() <= hi[c] + 1e-5);
            }
    }
}

}  // namespace

TEST_CASE("--trees: each level's tree within the bound, parents valid, in the world; the plan unchanged") {
    const std::string qs = write("arm.qs", kArm);
    REQUIRE(run(qs + " --out " + at("plain.json")).status == 0);
    Run r = run(qs + " --out " + at("with.json") + " --trees " + at("trees.json") + " --trees-max 40");
    INFO(r.out);
    REQUIRE(r.status == 0);
    const auto plain = read_json(at("plain.json")), with = read_json(at("with.json")), trees = read_json(at("trees.json"));
    // Reading the trees leaves the plan bit for bit as it was.
    CHECK(plain["path"] == with["path"]);
    CHECK(plain["iterations"] == with["iterations"]);
    CHECK(plain["levels"] == with["levels"]);
    CHECK(trees["point"] == "last body");
    CHECK(trees["robot"] == "arm");
    double lo[2] = {-10, -10}, hi[2] = {10, 10};
    check_trees(trees, with, 40, lo, hi);
    // Some level was larger than the bound: sampling was exercised.
    bool sampled = false;
    for (const auto& l : trees["levels"]) sampled |= l["nodes"].get<std::size_t>() > 40;
    CHECK(sampled);
    // The last body of a 1.2 m arm is within its reach of the base.
    for (const auto& l : trees["levels"])
        for (std::size_t i = 0; i < l["kept"].get<std::size_t>(); ++i)
            CHECK(std::hypot(l["positions"][3 * i].get<double>(), l["positions"][3 * i + 1].get<double>()) <= 1.2 + 1e-6);

    // A large enough bound keeps every live node.
    REQUIRE(run(qs + " --out " + at("with.json") + " --trees " + at("whole.json") + " --trees-max 1000000").status == 0);
    check_trees(read_json(at("whole.json")), with, 1000000, lo, hi);

    // A free base: the trees are drawn at the base, inside its bounds.
    const std::string disk = write("disk.qs", kDisk);
    Run d = run(disk + " --out " + at("disk.json") + " --trees " + at("disk_trees.json"));
    INFO(d.out);
    REQUIRE(d.status == 0);
    const auto dt = read_json(at("disk_trees.json"));
    CHECK(dt["point"] == "base");
    double dlo[2] = {-3, -3}, dhi[2] = {3, 3};
    check_trees(dt, read_json(at("disk.json")), 2000, dlo, dhi);
    CHECK(dt["levels"][0]["positions"][0] == -2.0);  // the root: the start's base
}

TEST_CASE("--trees: bad options and an unwritable file exit 2 with a message") {
    const std::string qs = write("arm.qs", kArm);
    for (const char* bad : {"0", "-3", "many", "2000001"}) {
        Run r = run(qs + " --trees " + at("t.json") + " --trees-max " + bad);
        INFO(bad << ": " << r.out);
        CHECK(r.status == 2);
        CHECK(r.out.find("--trees-max takes a whole number") != std::string::npos);
    }
    Run alone = run(qs + " --trees-max 10");
    CHECK(alone.status == 2);
    CHECK(alone.out.find("--trees-max goes with --trees") != std::string::npos);
    Run missing_dir = run(qs + " --trees " + at("no/such/dir/t.json"));
    INFO(missing_dir.out);
    CHECK(missing_dir.status == 2);
    CHECK(missing_dir.out.find("no/such/dir/t.json") != std::string::npos);
}

TEST_CASE("render --trees: a bad trees file exits 2 naming it, never a crash, the output untouched") {
    const std::string qs = write("arm.qs", kArm);
    REQUIRE(run(qs + " --out " + at("r.json") + " --trees " + at("good.json")).status == 0);
    auto good = read_json(at("good.json"));
    auto wrong_robot = good, unknown_level = good, bad_parent = good, bad_root = good, short_positions = good,
         text_position = good, no_levels = good;
    wrong_robot["robot"] = "kuka";
    unknown_level["levels"][0]["name"] = "R9";
    bad_parent["levels"][1]["parents"][2] = 7;
    bad_root["levels"][0]["parents"][0] = 0;
    short_positions["levels"][0]["positions"].erase(0);
    text_position["levels"][0]["positions"][4] = "x";
    no_levels.erase("levels");
    const std::vector<std::pair<std::string, std::string>> cases = {
        {at("absent.json"), "cannot read"},
        {write("trunc.json", good.dump().substr(0, 80)), "not valid JSON"},
        {write("result.json", read_text(at("r.json"))), "not a trees file"},
        {write("robot.json", wrong_robot.dump()), "robot \"kuka\""},
        {write("level.json", unknown_level.dump()), "`R9`, which robot `arm` does not have"},
        {write("parent.json", bad_parent.dump()), "parent 7 is not an earlier node"},
        {write("root.json", bad_root.dump()), "should be -1 (the root)"},
        {write("short.json", short_positions.dump()), "there must be 3 per node"},
        {write("text.json", text_position.dump()), "not a finite number"},
        {write("nolevels.json", no_levels.dump()), "no \"levels\" array"},
    };
    for (const auto& [file, what] : cases) {
        for (const char* ext : {".svg", ".html"}) {
            const std::string out = write(std::string("keep") + ext, "OLD");
            Run r = run("render " + qs + " --path " + at("r.json") + " --trees " + file + " -o " + out);
            INFO(file << " " << ext << ": " << r.out);
            CHECK(r.status == 2);
            CHECK(r.out.find(file + ":") != std::string::npos);
            CHECK(r.out.find(what) != std::string::npos);
            CHECK(read_text(out) == "OLD");
        }
    }
}

namespace {

struct Rect {
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    void add(double x, double y, double grow = 0) {
        x0 = std::min(x0, x - grow), y0 = std::min(y0, y - grow);
        x1 = std::max(x1, x + grow), y1 = std::max(y1, y + grow);
    }
    [[nodiscard]] bool inside(const Rect& outer, double slack) const {
        return x0 >= outer.x0 - slack && y0 >= outer.y0 - slack && x1 <= outer.x1 + slack && y1 <= outer.y1 + slack;
    }
};

double attr(const std::string& element, const std::string& name) {
    std::smatch m;
    const std::regex re("\\s" + name + "=\"(-?[0-9.]+)\"");
    REQUIRE_MESSAGE(std::regex_search(element, m, re), element);
    return std::stod(m[1]);
}

// The drawn extent of the shapes (polygons, circles, capsule lines) in an SVG fragment.
Rect extent(const std::string& svg) {
    Rect r;
    const std::regex element("<(polygon|circle|line)[^>]*>");
    for (auto it = std::sregex_iterator(svg.begin(), svg.end(), element); it != std::sregex_iterator(); ++it) {
        const std::string e = it->str(), kind = (*it)[1];
        if (kind == "circle") {
            r.add(attr(e, "cx"), attr(e, "cy"), attr(e, "r"));
        } else if (kind == "line") {
            const double w = attr(e, "stroke-width") / 2;
            r.add(attr(e, "x1"), attr(e, "y1"), w);
            r.add(attr(e, "x2"), attr(e, "y2"), w);
        } else {
            std::smatch m;
            REQUIRE(std::regex_search(e, m, std::regex("points=\"([^\"]*)\"")));
            std::istringstream pts(m[1].str());
            std::string xy;
            while (pts >> xy) r.add(std::stod(xy.substr(0, xy.find(','))), std::stod(xy.substr(xy.find(',') + 1)));
        }
    }
    return r;
}

// The text of group `<g class="NAME"...>` within `view` (groups of this kind hold no nested <g>).
std::string group(const std::string& view, const std::string& name) {
    const std::size_t a = view.find("<g class=\"" + name + "\"");
    REQUIRE_MESSAGE(a != std::string::npos, name);
    return view.substr(a, view.find("</g>", a) - a);
}

// The main views of an SVG by id, each its text up to the next view or the level panels.
std::vector<std::pair<std::string, std::string>> views(const std::string& svg) {
    std::vector<std::pair<std::string, std::string>> out;
    const std::string mark = "<g class=\"view\" id=\"view-";
    for (std::size_t a = svg.find(mark); a != std::string::npos;) {
        const std::size_t next = svg.find(mark, a + 1), levels = svg.find("class=\"level\"", a);
        const std::size_t end = std::min(next, levels);
        const std::string text = svg.substr(a, end == std::string::npos ? std::string::npos : end - a);
        out.emplace_back(text.substr(mark.size(), text.find('"', mark.size()) - mark.size()), text);
        a = next;
    }
    return out;
}

// In every view, the path's poses and the start and goal lie inside the panel and fill most of
// it along one axis at least: the view is framed on them, not on the world.
void check_framed(const std::string& svg, std::size_t trees, double min_fill) {
    for (const auto& [id, view] : views(svg)) {
        INFO("view " << id);
        std::smatch m;
        REQUIRE(std::regex_search(view, m, std::regex("<rect[^>]*class=\"panel\"[^>]*>")));
        const std::string panel_el = m.str();
        Rect panel;
        panel.add(attr(panel_el, "x"), attr(panel_el, "y"));
        panel.add(attr(panel_el, "x") + attr(panel_el, "width"), attr(panel_el, "y") + attr(panel_el, "height"));
        Rect drawn = extent(group(view, "path-poses"));
        const Rect ends = extent(group(view, "ends"));
        drawn.add(ends.x0, ends.y0);
        drawn.add(ends.x1, ends.y1);
        CHECK(drawn.inside(panel, 0.02));
        const double fill = std::max((drawn.x1 - drawn.x0) / (panel.x1 - panel.x0), (drawn.y1 - drawn.y0) / (panel.y1 - panel.y0));
        CHECK(fill >= min_fill);
        // The trees, one group per level, come before (under) the path's poses.
        std::size_t count = 0;
        for (std::size_t a = view.find("<g class=\"tree\""); a != std::string::npos; a = view.find("<g class=\"tree\"", a + 1)) {
            ++count;
            CHECK(a < view.find("<g class=\"path-poses\""));
        }
        CHECK(count == trees);
    }
}

}  // namespace

// Plans `qs` (with `plan` options) writing NAME.json and NAME_trees.json, renders NAME.svg with
// both, and returns the picture.
static std::string plan_and_render(const std::string& qs, const std::string& name, const std::string& plan = "") {
    const std::string result = at(name + ".json"), trees = at(name + "_trees.json"), svg = at(name + ".svg");
    Run p = run(qs + " " + plan + " --out " + result + " --trees " + trees);
    INFO(p.out);
    REQUIRE(p.status == 0);
    Run r = run("render " + qs + " --path " + result + " --trees " + trees + " -o " + svg);
    INFO(r.out);
    REQUIRE(r.status == 0);
    return read_text(svg);
}

TEST_CASE("SVG: a planar world gets one top view framed on the robot, the trees under the path") {
    const std::string qs = write("arm.qs", kArm);
    const std::string svg = plan_and_render(qs, "arm");
    const auto v = views(svg);
    REQUIRE(v.size() == 1);
    CHECK(v[0].first == "top");
    check_framed(svg, 3, 0.6);
    // The legend names each level's tree; without --trees there are none.
    for (const char* name : {"tree R1", "tree R2", "tree arm"}) CHECK(svg.find(name) != std::string::npos);
    REQUIRE(run("render " + qs + " --path " + at("arm.json") + " -o " + at("bare.svg")).status == 0);
    check_framed(read_text(at("bare.svg")), 0, 0.6);
}

TEST_CASE("SVG: a spatial world gets three labelled orthographic views, each framed on the robot") {
    check_framed(plan_and_render(write("sarm.qs", kSpatialArm), "sarm"), 2, 0.6);

    // The bundled snake: its pipe's walls reach 4 m, its path 2 m.
    const std::string svg = plan_and_render(std::string(QS_SOURCE_DIR) + "/robots/spatial_snake.qs", "snake",
                                            "--seed 1 --iterations 40000");
    const auto v = views(svg);
    REQUIRE(v.size() == 3);
    CHECK(v[0].first == "top");
    CHECK(v[1].first == "front");
    CHECK(v[2].first == "side");
    for (const char* label : {"top (x right, y up)", "front (x right, z up)", "side (y right, z up)"})
        CHECK(svg.find(label) != std::string::npos);
    check_framed(svg, read_json(at("snake_trees.json"))["levels"].size(), 0.5);
}
