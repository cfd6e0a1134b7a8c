// The .qs front end: what the compiled Model holds (engine/core/model.hpp's filling rules), and the
// limits, overrides and diagnostics that the golden tests do not pin one by one.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>

#include "dsl/frontend.hpp"
#include "dsl/source.hpp"
#include "dsl/syntax.hpp"
#include "dsl/token.hpp"
#include "engine/core/math.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;

const char* kSnake = R"(
let alpha = 0.115
world plane {
  bounds (-3, -3) (3, 3)
  box upper { at (0, (3 + alpha) / 2) size (0.6, 3 - alpha) }
  box lower { at (0, -(3 + alpha) / 2) size (0.6, 3 - alpha) rot 90 deg }
}
robot snake {
  base planar {
    body disk 0.1
    next 0.1
  }
  link l1 {
    joint revolute (-90 deg, 90 deg)
    body capsule 0.4 radius 0.04
  }
}
quotients snake {
  SE2 = keep 0 links
  R2  = position disk 0.1
}
problem {
  start (-2, 0, 0, 0)
  goal (2, 0, 3 * pi, 0)
  sequence R2 SE2 snake
  sequence direct = snake
}
)";

qs::Model must_compile(std::string_view text, const qs::CompileOptions& o = {}) {
    auto m = qs::compile_source("test.qs", text, o);
    if (!m) FAIL_CHECK(qs::render(m.error()));
    REQUIRE(m.has_value());
    return std::move(*m);
}

qs::Diagnostics must_fail(std::string_view text, const qs::CompileOptions& o = {}) {
    auto m = qs::compile_source("test.qs", text, o);
    REQUIRE_FALSE(m.has_value());
    return m.error();
}

std::string arm(int links, const std::string& extra = "") {
    std::string s = "world plane { bounds (-9, -9) (9, 9) }\nrobot arm {\n  base fixed { at (0, 0) body disk 0.05 }\n";
    s += "  repeat " + std::to_string(links) + " link l {\n    joint revolute (-1, 1)\n    body capsule 0.1 radius 0.01\n    next 0.1\n  }\n}\n";
    s += extra;
    // The goal turns the first joint only: a goal equal to the start is an error.
    std::string zeros;
    for (int i = 1; i < links; ++i) zeros += ", 0";
    s += "problem {\n  start (0" + zeros + ")\n  goal (0.5" + zeros + ")\n}\n";
    return s;
}

}  // namespace

TEST_CASE("lexer: numbers, ranges, keywords and spans") {
    qs::dsl::DiagSink sink;
    const std::string_view text = "let x = .5 + 1e-3 * 2.5E+2\nfor i in 0..10";
    const auto t = qs::dsl::lex(text, 0, sink);
    CHECK(sink.empty());
    using qs::dsl::Tok;
    REQUIRE(t.size() == 16);
    CHECK(t.kind[0] == Tok::Keyword);
    CHECK(t.kw[0] == qs::dsl::Kw::Let);
    CHECK(t.kind[1] == Tok::Ident);
    CHECK(t.kind[3] == Tok::Number);
    CHECK(text.substr(t.begin[3], t.end[3] - t.begin[3]) == ".5");
    CHECK(t.kind[8] == Tok::Newline);
    CHECK(t.kind[12] == Tok::Number);  // "0" of "0..10", not "0."
    CHECK(t.kind[13] == Tok::DotDot);
    CHECK(t.kind[15] == Tok::Eof);
}

TEST_CASE("keywords: exactly the reserved words, whatever shares their hash slot") {
    using qs::dsl::Kw;
    for (std::size_t k = 0; k < qs::dsl::kKeywords.size(); ++k) {
        const std::string_view w = qs::dsl::kKeywords[k];
        CHECK(qs::dsl::keyword(w) == static_cast<Kw>(k));
        // Every word one byte away from a keyword (same length) is a name.
        for (std::size_t i = 0; i < w.size(); ++i)
            for (char c = 'a'; c <= 'z'; ++c) {
                std::string v(w);
                v[i] = c;
                const Kw found = qs::dsl::keyword(v);
                CAPTURE(v);
                CHECK((found == Kw::None || qs::dsl::text(found) == v));
            }
    }
    // All lowercase words of up to three letters: "ok" and "bol" share slots with `at` and `rot`.
    std::string v;
    const auto check_word = [&] {
        const Kw found = qs::dsl::keyword(v);
        const bool reserved = std::find(qs::dsl::kKeywords.begin(), qs::dsl::kKeywords.end(), v) != qs::dsl::kKeywords.end();
        CAPTURE(v);
        REQUIRE((found != Kw::None) == reserved);
        if (reserved) REQUIRE(qs::dsl::text(found) == v);
    };
    for (char a = 'a'; a <= 'z'; ++a) {
        v.assign(1, a);
        check_word();
        for (char b = 'a'; b <= 'z'; ++b) {
            v.assign({a, b});
            check_word();
            for (char c = 'a'; c <= 'z'; ++c) {
                v.assign({a, b, c});
                check_word();
            }
        }
    }
    qs::dsl::DiagSink sink;
    const auto t = qs::dsl::lex("ok bol at rot", 0, sink);
    REQUIRE(t.size() == 5);
    CHECK(t.kind[0] == qs::dsl::Tok::Ident);
    CHECK(t.kind[1] == qs::dsl::Tok::Ident);
    CHECK(t.kw[2] == Kw::At);
    CHECK(t.kw[3] == Kw::Rot);
}

TEST_CASE("number literals are read correctly rounded (fast path and from_chars agree)") {
    std::uint64_t s = 12345;
    for (int i = 0; i < 20000; ++i) {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        const std::uint64_t m = (s >> 11) % 1000000000000000ull;
        const int k = static_cast<int>((s >> 3) % 16);
        std::string lit = std::to_string(m);
        if (k > 0) {
            while (lit.size() <= static_cast<std::size_t>(k)) lit.insert(lit.begin(), '0');
            lit.insert(lit.end() - k, '.');
        }
        double expected = 0;
        std::from_chars(lit.data(), lit.data() + lit.size(), expected);
        qs::dsl::DiagSink sink;
        const std::string text = "let a = " + lit;
        const auto toks = qs::dsl::lex(text, 0, sink);
        const auto tree = qs::dsl::parse(text, 0, toks, sink);
        REQUIRE(sink.empty());
        const auto stmt = tree.children(tree.root)[0];
        const auto num = tree.children(stmt)[3];
        CAPTURE(lit);
        REQUIRE(tree.number_of(num) == expected);
    }
}

TEST_CASE("narrow passage: levels, bodies, bounds and start in the documented layout") {
    const qs::Model m = must_compile(kSnake);
    CHECK(m.world == qs::WorldKind::Plane);
    CHECK(m.robot_name == "snake");
    REQUIRE(m.levels.size() == 3);
    // Sorted by dimension, the full robot last.
    CHECK(m.levels[0].name == "R2");
    CHECK(m.levels[0].base == qs::BaseMode::R2);
    CHECK(m.levels[0].dimension == 2);
    CHECK(m.levels[0].stride == 2);
    CHECK(m.levels[1].name == "SE2");
    CHECK(m.levels[1].base == qs::BaseMode::SE2);
    CHECK(m.levels[1].links == 0);
    CHECK(m.levels[1].dimension == 3);
    CHECK(m.levels[2].name == "snake");
    CHECK(m.levels[2].full);
    CHECK(m.levels[2].links == 1);
    CHECK(m.levels[2].dimension == 4);
    CHECK(m.levels[2].stride == 4);
    // Bodies: base disk (frame 0), link capsule (frame 1), then the R2 disk appended.
    REQUIRE(m.bodies.size() == 3);
    CHECK(m.bodies.frame[0] == 0);
    CHECK(m.bodies.name[0] == "base");
    CHECK(m.bodies.frame[1] == 1);
    CHECK(m.bodies.kind[1] == qs::ShapeKind::Capsule);
    CHECK(m.bodies.local[1].pos.x == doctest::Approx(0.2));
    CHECK(m.bodies.half[1].x == doctest::Approx(0.2));
    CHECK(m.bodies.radius[1] == doctest::Approx(0.04));
    CHECK(m.bodies.name[2] == "R2.disk");
    CHECK(m.bodies.kind[2] == qs::ShapeKind::Sphere);
    CHECK(m.bodies.radius[2] == doctest::Approx(0.1));
    CHECK(m.levels[0].body_begin == 2);
    CHECK(m.levels[0].body_end == 3);
    CHECK(m.levels[1].body_begin == 0);
    CHECK(m.levels[1].body_end == 1);
    CHECK(m.levels[2].body_end == 2);
    // Storage bounds: base position from the world, theta [-pi, pi], the joint's limits.
    REQUIRE(m.levels[2].lower.size() == 4);
    CHECK(m.levels[2].lower[0] == -3);
    CHECK(m.levels[2].upper[1] == 3);
    CHECK(m.levels[2].lower[2] == doctest::Approx(-kPi));
    CHECK(m.levels[2].upper[3] == doctest::Approx(kPi / 2));
    CHECK(m.levels[0].lower.size() == 2);
    CHECK(m.chain.base == qs::BaseKind::Planar);
    CHECK(m.chain.base_next.pos.x == doctest::Approx(0.1));
    CHECK(m.chain.joint_coordinate[0] == 0);
    // Start and goal in storage coordinates; theta wrapped into [-pi, pi].
    REQUIRE(m.problem.goal.size() == 4);
    CHECK(m.problem.start[0] == -2);
    CHECK(std::abs(m.problem.goal[2]) == doctest::Approx(kPi));
    // Sequences: unnamed ones are named by their dimensions.
    REQUIRE(m.problem.sequences.size() == 2);
    CHECK(m.problem.sequences[0].name == "QRRT_(2,3,4)");
    CHECK(m.problem.sequences[0].levels == std::vector<std::uint16_t>{0, 1, 2});
    CHECK(m.problem.sequences[1].name == "direct");
    // Obstacles: planar boxes get z half extent 0.5; `rot` turns about z.
    REQUIRE(m.obstacles.box_pose.size() == 2);
    CHECK(m.obstacles.box_half[0].x == doctest::Approx(0.3));
    CHECK(m.obstacles.box_half[0].z == 0.5);
    CHECK(m.obstacles.box_pose[0].pos.y == doctest::Approx((3 + 0.115) / 2));
    CHECK(m.obstacles.box_pose[1].rot.m[1] == doctest::Approx(-1));  // Rz(90 deg): x' = -y
    CHECK(m.obstacles.box_name[1] == "lower");
    // Settings defaults.
    CHECK(m.problem.settings.goal_bias == 0.05);
    CHECK(m.problem.settings.resolution == 0.01);
    CHECK(m.problem.settings.time_limit == 60);
    CHECK(m.problem.settings.seed == 1);
    CHECK(m.problem.settings.range == 0);
    CHECK(m.problem.settings.iteration_limit == 0);
    CHECK(m.problem.settings.simplify);
    CHECK(m.problem.settings.fiber_base == qs::FiberBase::Vertex);
    CHECK(m.problem.settings.extend == qs::Extend::Whole);
    REQUIRE(m.constants.size() == 1);
    CHECK(m.constants[0].name == "alpha");
}

TEST_CASE("--set replaces a top-level let before it is used") {
    qs::CompileOptions o;
    o.overrides.push_back({"alpha", 0.3});
    const qs::Model m = must_compile(kSnake, o);
    CHECK(m.constants[0].value == 0.3);
    CHECK(m.obstacles.box_pose[0].pos.y == doctest::Approx(3.3 / 2));

    qs::CompileOptions bad;
    bad.overrides.push_back({"alpah", 0.3});
    const auto d = must_fail(kSnake, bad);
    REQUIRE(d.size() == 1);
    CHECK(d[0].file == "<command line>");
    CHECK(d[0].help == "did you mean `alpha`?");
}

TEST_CASE("parse_override") {
    auto o = qs::parse_override("alpha=0.12");
    REQUIRE(o.has_value());
    CHECK(o->name == "alpha");
    CHECK(o->value == 0.12);
    CHECK(qs::parse_override("beta=-2")->value == -2);
    CHECK_FALSE(qs::parse_override("alpha").has_value());
    CHECK_FALSE(qs::parse_override("=1").has_value());
    CHECK_FALSE(qs::parse_override("alpha=x").has_value());
    CHECK_FALSE(qs::parse_override("alpha=1e999").has_value());
    CHECK_FALSE(qs::parse_override("size=1").has_value());
    CHECK_FALSE(qs::parse_override("1a=1").has_value());
}

TEST_CASE("render: file:line:col, the line, a caret under the span, help") {
    const auto d = must_fail("let a = 1\nlet b = a + c\n");
    const std::string r = qs::render(d);
    CHECK(r.find("test.qs:2:13: error: unknown constant `c`\n  let b = a + c\n              ^\n") != std::string::npos);
}

TEST_CASE("fixed arm: repeat names, joint coordinates, self-collision pairs per level") {
    const qs::Model m = must_compile(arm(4, "quotients arm {\n  R1 = keep 1 links\n  R2 = keep l1 l2\n}\n"));
    REQUIRE(m.chain.links() == 4);
    CHECK(m.chain.link_name[3] == "l4");
    CHECK(m.chain.joint_coordinate[3] == 3);
    CHECK(m.chain.base_pose.pos.x == 0);
    REQUIRE(m.levels.size() == 3);
    CHECK(m.levels[0].links == 1);
    CHECK(m.levels[1].links == 2);
    CHECK(m.levels[0].base == qs::BaseMode::None);
    // Bodies on frames 0..4; pairs need |frame difference| > 1.
    const auto& sp = m.self_pairs;
    std::size_t expected = 0;
    for (std::size_t j = 0; j < m.bodies.size(); ++j)
        for (std::size_t i = 0; i < j; ++i) expected += m.bodies.frame[j] > m.bodies.frame[i] + 1;
    CHECK(sp.a.size() == expected);
    CHECK(expected == 6);  // (0,2) (0,3) (0,4) (1,3) (1,4) (2,4)
    for (const qs::Level& l : m.levels) {
        for (std::uint32_t k = l.pair_begin; k < l.pair_end; ++k) {
            CHECK(sp.a[k] < l.body_end);
            CHECK(sp.b[k] < l.body_end);
        }
    }
    CHECK(m.levels[0].pair_end - m.levels[0].pair_begin == 0);
    CHECK(m.levels[1].pair_end - m.levels[1].pair_begin == 1);  // base vs l2
    CHECK(m.levels[2].pair_end - m.levels[2].pair_begin == 6);
    // Default trivial sequence.
    REQUIRE(m.problem.sequences.size() == 1);
    CHECK(m.problem.sequences[0].name == "QRRT_(4)");
}

TEST_CASE("self_collision off leaves no pairs") {
    std::string s = arm(3);
    s.replace(s.find("robot arm {\n") + 12, 0, "  self_collision off\n");
    const qs::Model m = must_compile(s);
    CHECK(m.self_pairs.a.empty());
    CHECK_FALSE(m.chain.self_collision);
}

namespace {

// The reference for a start's orientation, computed without engine/core/math.hpp: the rotation matrix
// Rz(yaw) Ry(pitch) Rx(roll) multiplied out from the three axis rotations, then its quaternion
// by Shepperd's method (the largest of w, x, y, z first, so that no division is by a small number).
using M3 = std::array<std::array<double, 3>, 3>;

M3 mul(const M3& a, const M3& b) {
    M3 c{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k) c[i][j] += a[i][k] * b[k][j];
    return c;
}

std::array<double, 4> reference_quaternion(double roll, double pitch, double yaw) {
    const double cr = std::cos(roll), sr = std::sin(roll), cp = std::cos(pitch), sp = std::sin(pitch);
    const double cy = std::cos(yaw), sy = std::sin(yaw);
    const M3 rx{{{1, 0, 0}, {0, cr, -sr}, {0, sr, cr}}};
    const M3 ry{{{cp, 0, sp}, {0, 1, 0}, {-sp, 0, cp}}};
    const M3 rz{{{cy, -sy, 0}, {sy, cy, 0}, {0, 0, 1}}};
    const M3 r = mul(rz, mul(ry, rx));
    const double t = r[0][0] + r[1][1] + r[2][2];
    double x, y, z, w;  // (x, y, z, w) as the model stores them
    if (t >= r[0][0] && t >= r[1][1] && t >= r[2][2]) {
        w = std::sqrt(1 + t) / 2;
        x = (r[2][1] - r[1][2]) / (4 * w);
        y = (r[0][2] - r[2][0]) / (4 * w);
        z = (r[1][0] - r[0][1]) / (4 * w);
    } else if (r[0][0] >= r[1][1] && r[0][0] >= r[2][2]) {
        x = std::sqrt(1 + 2 * r[0][0] - t) / 2;
        w = (r[2][1] - r[1][2]) / (4 * x);
        y = (r[0][1] + r[1][0]) / (4 * x);
        z = (r[0][2] + r[2][0]) / (4 * x);
    } else if (r[1][1] >= r[2][2]) {
        y = std::sqrt(1 + 2 * r[1][1] - t) / 2;
        w = (r[0][2] - r[2][0]) / (4 * y);
        x = (r[0][1] + r[1][0]) / (4 * y);
        z = (r[1][2] + r[2][1]) / (4 * y);
    } else {
        z = std::sqrt(1 + 2 * r[2][2] - t) / 2;
        w = (r[1][0] - r[0][1]) / (4 * z);
        x = (r[0][2] + r[2][0]) / (4 * z);
        y = (r[1][2] + r[2][1]) / (4 * z);
    }
    return {x, y, z, w};
}

// All four components of the compiled quaternion q (x, y, z, w) against the reference, up to the
// sign (q and -q are the same rotation).
void check_rpy_quaternion(const double* q, double roll, double pitch, double yaw) {
    const std::array<double, 4> e = reference_quaternion(roll, pitch, yaw);
    const double sign = q[0] * e[0] + q[1] * e[1] + q[2] * e[2] + q[3] * e[3] < 0 ? -1 : 1;
    CAPTURE(roll);
    CAPTURE(pitch);
    CAPTURE(yaw);
    for (int i = 0; i < 4; ++i) {
        CAPTURE(i);
        CHECK(std::fabs(sign * q[i] - e[i]) < 1e-12);
    }
}

}  // namespace

TEST_CASE("spatial base: quaternion start, stride 7, R3 sphere and settings") {
    const qs::Model m = must_compile(R"(
world space {
  bounds (-2, -2, -1) (2, 2, 1)
  capsule pole { from (-1, -1, -1) to (-1, -1, 1) radius 0.05 }
}
robot drone {
  base spatial {
    body sphere 0.15
  }
  link prop {
    joint continuous z
    body capsule from (-0.2, 0, 0) to (0.2, 0, 0) radius 0.01
  }
}
quotients drone {
  R3 = position sphere 0.1
}
problem {
  start (-1.5, 0, 0, 0.1, 0.2, 90 deg, 4)
  goal (1.5, 0, 0, 0, 0, 0, 0)
  time 250 ms
  goal_bias 0.1
  fiber_base edge
  extend partial
}
)");
    REQUIRE(m.levels.size() == 2);
    const qs::Level& full = m.levels[1];
    CHECK(full.base == qs::BaseMode::SE3);
    CHECK(full.dimension == 7);
    CHECK(full.stride == 8);
    CHECK(full.lower[3] == -1);
    CHECK(full.upper[6] == 1);
    CHECK(m.levels[0].base == qs::BaseMode::R3);
    CHECK(m.levels[0].stride == 3);
    REQUIRE(m.problem.start.size() == 8);
    check_rpy_quaternion(m.problem.start.data() + 3, 0.1, 0.2, kPi / 2);
    CHECK(m.problem.start[7] == doctest::Approx(4 - 2 * kPi));  // continuous joints wrap
    CHECK(m.problem.settings.time_limit == doctest::Approx(0.25));
    CHECK(m.problem.settings.goal_bias == 0.1);
    CHECK(m.problem.settings.fiber_base == qs::FiberBase::Edge);
    CHECK(m.problem.settings.extend == qs::Extend::Partial);
    // A capsule from P to Q: centred, local x along the segment.
    CHECK(m.obstacles.capsule_half_length[0] == doctest::Approx(1));
    CHECK(m.obstacles.capsule_pose[0].pos.z == doctest::Approx(0));
    const qs::Vec3 x = qs::column(m.obstacles.capsule_pose[0].rot, 0);
    CHECK(x.z == doctest::Approx(1));
    CHECK(m.bodies.name.back() == "R3.sphere");
}

TEST_CASE("spatial start orientations: rpy triples, pitch near +-90 deg, against a rotation matrix") {
    // (roll, pitch, yaw) in degrees, written into the start as "N deg".
    const double triples[][3] = {{0, 0, 0},       {30, 0, 0},      {0, 40, 0},       {0, 0, -120},
                                 {10, 20, 90},    {-170, 35, 60},  {45, 89.9, -30},  {45, 90, -30},
                                 {-60, -90, 100}, {5, -89.99, 179}, {179, 1, -179},   {120, 70, 200}};
    for (const auto& t : triples) {
        char start[160];
        std::snprintf(start, sizeof start, "start (0, 0, 0, %.17g deg, %.17g deg, %.17g deg, 0)", t[0], t[1], t[2]);
        std::string text = R"(
world space { bounds (-2, -2, -1) (2, 2, 1) }
robot drone {
  base spatial { body sphere 0.15 }
  link prop {
    joint continuous z
    body capsule from (-0.2, 0, 0) to (0.2, 0, 0) radius 0.01
  }
}
problem {
  START
  goal (1.5, 0, 0, 0, 0, 0, 0)
}
)";
        text.replace(text.find("START"), 5, start);
        CAPTURE(text);
        const qs::Model m = must_compile(text);
        REQUIRE(m.problem.start.size() == 8);
        const double d = kPi / 180;
        check_rpy_quaternion(m.problem.start.data() + 3, t[0] * d, t[1] * d, t[2] * d);
    }
}

TEST_CASE("for loops name their obstacles NAME_i") {
    const qs::Model m = must_compile(arm(1, "").replace(0, 38, "world plane { bounds (-9, -9) (9, 9)\n for i in 0 .. 3 {\n  for j in 1 .. 3 {\n   disk post { at (i, j) radius 0.1 }\n  }\n }\n}\n"));
    REQUIRE(m.obstacles.sphere_name.size() == 6);
    CHECK(m.obstacles.sphere_name[0] == "post_0_1");
    CHECK(m.obstacles.sphere_name[5] == "post_2_2");
    CHECK(m.obstacles.sphere_center[5].x == 2);
}

TEST_CASE("includes resolve relative to the including file") {
    auto m = qs::compile_file("tests/qs/with_include.qs");
    if (!m) FAIL_CHECK(qs::render(m.error()));
    REQUIRE(m.has_value());
    CHECK(m->obstacles.sphere_name.size() == 4);
    CHECK(m->obstacles.sphere_radius[0] == doctest::Approx(0.1));
}

TEST_CASE("did you mean: the nearest link name") {
    const auto d = must_fail(arm(8, "quotients arm {\n  R = keep l1 l2 l9\n}\n"));
    REQUIRE(d.size() == 1);
    CHECK(d[0].message == "unknown link `l9` in robot `arm`");
    CHECK(d[0].help == "did you mean `l8`?");
    CHECK(d[0].line == 11);
    CHECK(d[0].column == 18);
    CHECK(d[0].length == 2);
}

TEST_CASE("limits: links, quotients, file size, error cap") {
    CHECK(must_fail(arm(4097))[0].message.find("4096") != std::string::npos);
    std::string two = arm(1);
    two.replace(two.find("  repeat"), 0, "  repeat 4000 link a {\n    joint fixed\n  }\n  repeat 100 link b {\n    joint fixed\n  }\n");
    CHECK(must_fail(two)[0].message.find("more than 4096 links") != std::string::npos);
    std::string many = "quotients arm {\n";
    for (int k = 1; k <= 65; ++k) many += "  Q" + std::to_string(k) + " = keep " + std::to_string(k) + " links\n";
    CHECK(must_fail(arm(70, many + "}\n"))[0].message.find("more than 64 quotient") != std::string::npos);
    std::string big(qs::dsl::kMaxFileBytes + 1, ' ');
    const auto d = must_fail(big);
    CHECK(d[0].message.find("16 MiB") != std::string::npos);
    std::string errors;
    for (int i = 0; i < 30; ++i) errors += "let a" + std::to_string(i) + " = )\n";
    const auto e = must_fail(errors);
    CHECK(e.size() == qs::dsl::kMaxErrors + 1);
    CHECK(e.back().message.find("too many errors") != std::string::npos);
}

TEST_CASE("deep nesting is a diagnostic, not a stack overflow") {
    std::string deep = "let a = " + std::string(100000, '(') + "1";
    CHECK(must_fail(deep)[0].message.find("nests deeper") != std::string::npos);
    std::string chain = "let a = 1";
    for (int i = 0; i < 100000; ++i) chain += " + 1";
    CHECK(must_fail(chain)[0].message.find("nests deeper") != std::string::npos);
    std::string minus = "let a = " + std::string(100000, '-') + "1";
    CHECK(must_fail(minus)[0].message.find("nests deeper") != std::string::npos);
    std::string blocks = "world plane " + std::string(100000, '{');
    const auto bd = must_fail(blocks);
    CHECK(bd.size() <= 3);  // the depth, and what the outer blocks then lack
    CHECK(std::any_of(bd.begin(), bd.end(), [](const qs::Diagnostic& x) { return x.message == "blocks nest deeper than 256"; }));
}

TEST_CASE("the position disk must fit inside a base body at every orientation") {
    std::string base = kSnake;
    const auto at = base.find("R2  = position disk 0.1");
    base.replace(at, 23, "R2  = position disk 0.11");
    const auto d = must_fail(base);
    REQUIRE(d.size() >= 1);
    CHECK(d[0].message.find("is not a simplification of") != std::string::npos);
    CHECK(d[0].help.find("radius at most 0.1 fits") != std::string::npos);
}

TEST_CASE("an included file cannot include itself") {
    auto m = qs::compile_file("tests/golden/include_cycle.qs");
    REQUIRE_FALSE(m.has_value());
    CHECK(m.error()[0].message.find("include cycle") != std::string::npos);
}

TEST_CASE("a revolute joint spanning one whole turn compiles as written, with a warning and the fix") {
    const auto arm_with = [](const std::string& joint) {
        return "world plane { bounds (-9, -9) (9, 9) }\nrobot arm {\n  base fixed { at (0, 0) }\n"
               "  link l1 { joint " + joint + " body capsule 0.5 radius 0.05 next 0.5 }\n"
               "  link l2 { joint revolute (-1, 1) body capsule 0.5 radius 0.05 }\n}\n"
               "problem {\n  start (0, 0)\n  goal (1, 0)\n}\n";
    };
    qs::Diagnostics warnings;
    qs::CompileOptions o;
    o.warnings = &warnings;
    for (const char* limits : {"(-180 deg, 180 deg)", "(-3.141593 rad, 3.141593 rad)", "(0, 360 deg)"}) {
        INFO(limits);
        const qs::Model m = must_compile(arm_with(std::string("revolute ") + limits), o);
        CHECK(m.chain.joint_kind[0] == qs::JointKind::Revolute);
        CHECK(m.full_level().continuous == std::vector<std::uint8_t>{0, 0});
        REQUIRE(warnings.size() == 1);
        CHECK(warnings[0].warning);
        CHECK(warnings[0].line == 4);
        CHECK(warnings[0].column == 28);  // the limits
        CHECK(warnings[0].message.find("one whole turn") != std::string::npos);
        CHECK(warnings[0].help.find("joint continuous") != std::string::npos);
        const std::string shown = qs::render(warnings);
        CHECK(shown.find("test.qs:4:28: warning: revolute joint limits") == 0);
        CHECK(shown.find("^") != std::string::npos);
    }
    // A continuous joint wraps; two turns between stops are deliberate: no warning for either.
    for (const char* joint : {"continuous", "revolute (-360 deg, 360 deg)", "revolute (-179 deg, 179 deg)"}) {
        INFO(joint);
        const qs::Model m = must_compile(arm_with(joint), o);
        CHECK(warnings.empty());
        const bool continuous = std::string(joint) == "continuous";
        CHECK(m.full_level().continuous == std::vector<std::uint8_t>{static_cast<std::uint8_t>(continuous), 0});
    }
    // Warnings never fail a compile and never hide an error.
    const qs::Diagnostics errors = must_fail(arm_with("revolute (-180 deg, 180 deg)") + "bogus\n", o);
    CHECK_FALSE(errors.empty());
    CHECK_FALSE(errors[0].warning);
}

TEST_CASE("motion and clearance: certified by default, values and their errors") {
    const auto with = [](const std::string& settings) {
        std::string s = kSnake;
        s.replace(s.find("  sequence R2 SE2 snake"), 0, settings);
        return s;
    };
    const qs::Model plain = must_compile(kSnake);
    CHECK(plain.problem.settings.motion == qs::Motion::Certified);
    CHECK(plain.problem.settings.clearance == 0);
    const qs::Model res = must_compile(with("  motion resolution\n"));
    CHECK(res.problem.settings.motion == qs::Motion::Resolution);
    const qs::Model cert = must_compile(with("  motion certified\n  clearance 0.02\n"));
    CHECK(cert.problem.settings.motion == qs::Motion::Certified);
    CHECK(cert.problem.settings.clearance == doctest::Approx(0.02));

    const auto error_of = [&](const std::string& settings) {
        const qs::Diagnostics d = must_fail(with(settings));
        REQUIRE_FALSE(d.empty());
        return qs::render(d);
    };
    const std::string bad_mode = error_of("  motion sampled\n");
    CHECK(bad_mode.find("expected `certified` or `resolution` after `motion`") != std::string::npos);
    CHECK(bad_mode.find("test.qs:") != std::string::npos);
    CHECK(error_of("  clearance -0.1\n").find("clearance") != std::string::npos);
    const std::string both = error_of("  motion resolution\n  clearance 0.05\n");
    CHECK(both.find("a clearance needs `motion certified`") != std::string::npos);
    CHECK(both.find("help:") != std::string::npos);
    CHECK(error_of("  clearance 0.1\n  clearance 0.2\n").find("given twice") != std::string::npos);
}
