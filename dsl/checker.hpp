#pragma once
// The checker (syntax trees -> checked Model), shared by the files that hold its phases:
// check_files.cpp (the top level, includes, lets), check_values.cpp (expressions, vectors and the
// items of a statement), check_world.cpp, check_robot.cpp, check_quotients.cpp (quotient spaces
// and their admissibility) and check_problem.cpp. Internal to dsl/: include it only there.
//
// The checker walks each statement with a cursor over its items, reports the first problem of a
// statement and moves on to the next one, so that one run shows many errors. Later phases run
// only on valid inputs from earlier ones (no cascades).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <deque>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "dsl/compile.hpp"
#include "dsl/source.hpp"
#include "dsl/syntax.hpp"
#include "dsl/token.hpp"

namespace qs::dsl::check {

constexpr double kMaxInteger = 9007199254740992.0;  // 2^53: integers a double holds exactly

inline std::string fmt(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

inline std::string join_words(const std::vector<std::string_view>& words) {
    std::string out;
    for (std::size_t i = 0; i < words.size(); ++i) {
        if (i) out += i + 1 == words.size() ? " or " : ", ";
        out += '`';
        out += words[i];
        out += '`';
    }
    return out;
}

// One statement's items, read left to right.
struct Cursor {
    const Tree* t = nullptr;
    std::span<const NodeId> items;
    std::size_t i = 0;
    NodeId stmt = kNoNode;

    [[nodiscard]] bool done() const { return i >= items.size(); }
    [[nodiscard]] NodeId peek() const { return done() ? kNoNode : items[i]; }
    [[nodiscard]] NodeKind peek_kind() const { return done() ? NodeKind::Error : t->kind_of(items[i]); }
    [[nodiscard]] Kw peek_word() const { return done() ? Kw::None : t->word(items[i]); }
    NodeId next() { return items[i++]; }
};

struct Let {
    std::string_view name;
    double value = 0;
    Span span;
};

// A top-level block seen in pass one and checked once the world is known.
struct Deferred {
    const Tree* tree = nullptr;
    NodeId stmt = kNoNode;
    std::size_t visible = 0;  // lets visible to it
};

struct BodyDesc {
    ShapeKind kind = ShapeKind::Sphere;
    Pose local;
    Vec3 half;
    double radius = 0;
};

struct LinkDesc {
    std::string name;
    Span span;
    JointKind joint = JointKind::Fixed;
    Vec3 axis{0, 0, 1};
    double lower = 0, upper = 0;
    Pose next;
    std::vector<BodyDesc> bodies;
};

struct Quotient {
    std::string name;
    Span span;
    bool position = false;
    std::uint16_t links = 0;
    double radius = 0;
};

// A set of names for duplicate checks: open addressing over views whose text outlives the set.
class NameSet {
public:
    // Returns false when `name` is already in the set.
    bool insert(std::string_view name) {
        if (2 * (count_ + 1) > slots_.size()) grow(slots_.empty() ? 64 : 2 * slots_.size());
        const std::size_t mask = slots_.size() - 1;
        for (std::size_t i = hash(name) & mask;; i = (i + 1) & mask) {
            if (slots_[i].data() == nullptr) {
                slots_[i] = name;
                ++count_;
                return true;
            }
            if (slots_[i] == name) return false;
        }
    }
    void reserve(std::size_t n) {
        std::size_t size = 64;
        while (size < 2 * n) size *= 2;
        if (size > slots_.size()) grow(size);
    }

private:
    static std::size_t hash(std::string_view s) {
        std::uint64_t h = 14695981039346656037ull;  // FNV-1a
        for (const char c : s) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
        return static_cast<std::size_t>(h ^ (h >> 29));
    }
    void grow(std::size_t size) {
        std::vector<std::string_view> old(size);
        old.swap(slots_);
        count_ = 0;
        for (const std::string_view n : old)
            if (n.data() != nullptr) insert(n);
    }

    std::vector<std::string_view> slots_;  // a null data() marks a free slot
    std::size_t count_ = 0;
};

// Builds an orthonormal frame whose x axis is `x` (unit).
inline Mat3 frame_with_x(Vec3 x) {
    const Vec3 helper = std::abs(x.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    Vec3 y = cross({0, 0, 1}, x);
    if (norm(y) < 1e-9) y = cross(helper, x);
    y = (1.0 / norm(y)) * y;
    const Vec3 z = cross(x, y);
    return {{x.x, y.x, z.x, x.y, y.y, z.y, x.z, y.z, z.z}};
}

inline double distance_to_segment(Vec3 p, Vec3 a, Vec3 b) {
    const Vec3 ab = b - a;
    const double len2 = dot(ab, ab);
    double t = len2 > 0 ? dot(p - a, ab) / len2 : 0;
    t = std::clamp(t, 0.0, 1.0);
    return norm(p - (a + t * ab));
}

class Checker {
public:
    Checker(const CompileOptions& options, const Loader& loader, const Limits& limits)
        : options_(options), loader_(loader), max_links_(limits.links), max_obstacles_(limits.obstacles) {}

    Expected<Model, Diagnostics> run(std::string_view path, std::string_view text);

private:
    const CompileOptions& options_;
    const Loader& loader_;
    // The limits in force (dsl::Limits; the documented ones unless the fuzzer lowers them).
    const std::size_t max_links_, max_obstacles_;
    DiagSink sink_;
    Span start_at_, goal_at_;  // the problem's `start` and `goal` statements
    Span clearance_at_;         // its `clearance`, when given
    std::deque<SourceFile> files_;
    std::deque<Tree> trees_;
    std::size_t total_bytes_ = 0;
    std::vector<std::string> include_stack_;
    std::vector<bool> override_used_;

    std::vector<Let> lets_;
    std::unordered_map<std::string_view, std::uint32_t> let_index_;
    std::vector<std::pair<std::string_view, double>> locals_;  // loop variables, innermost last
    std::size_t visible_ = 0;                                   // lets visible to the current block

    std::optional<Deferred> world_;
    std::vector<Deferred> robots_, quotients_, problems_;

    Model model_;
    bool plane_ = true;
    std::size_t loop_iterations_ = 0;
    NameSet obstacle_names_;
    std::deque<std::string> loop_names_;  // names made in loops, kept for obstacle_names_
    bool obstacles_capped_ = false;

    // ---------------------------------------------------------------- files and includes

    // Starts on a top-level statement kept for later: the lets before it become visible, and the
    // cursor stands after its keyword.
    Cursor enter(const Deferred& d) {
        visible_ = d.visible;
        return Cursor{d.tree, d.tree->children(d.stmt), 1, d.stmt};
    }

    static std::string normal(const std::string& p);

    const Tree* add_file(std::string path, std::string text);

    int line_of(Span s) const;
    std::string where(Span s) const;

    void process_file(const Tree& t, int depth);

    void include(Cursor& c, int depth);

    void let(Cursor& c);

    // ---------------------------------------------------------------- diagnostics helpers

    static bool has_error(const Tree& t, NodeId stmt);

    void error(Span s, std::string message, std::string help = {}) { sink_.error(s, std::move(message), std::move(help)); }
    void warning(Span s, std::string message, std::string help = {}) { sink_.warning(s, std::move(message), std::move(help)); }

    // Where a span is written, for diagnostics raised after compilation (a start in collision).
    SourceLocation locate(Span s) const {
        DiagSink one;
        one.error(s, {});
        Diagnostic d = resolve(files_, one).front();
        return {std::move(d.file), std::move(d.line_text), d.line, d.column, d.length};
    }

    // The span just after the item (for "expected X after Y").
    static Span item_span(const Cursor& c, NodeId n);

    static std::string describe_item(const Tree& t, NodeId n);

    // "expected WHAT (a, b or c), found X" at the next item, or just after `word` when the
    // statement ends there; the help, when none is given, suggests the nearest of `words` to a
    // misspelt name.
    void expected_one_of(const Cursor& c, NodeId word, std::string_view what,
                         const std::vector<std::string_view>& words, std::string help = {});

    // The statement must end here.
    bool end_of(Cursor& c, std::string_view what);

    // ---------------------------------------------------------------- expressions

    std::optional<double> lookup(const Tree& t, NodeId n);

    std::optional<double> finite(const Tree& t, NodeId n, double v);

    // The common literals `1.5` and `-1.5` here, without the general evaluator's frame.
    std::optional<double> scalar(const Tree& t, NodeId n) {
        const Node& x = t.node(n);
        if (x.kind == NodeKind::Number) return t.numbers[x.kids_begin];
        if (x.kind == NodeKind::Unary) {
            const Node& k = t.node(t.kids[x.kids_begin]);
            if (k.kind == NodeKind::Number) return -t.numbers[k.kids_begin];
        }
        return evaluate(t, n);
    }

    // Expressions are at most kMaxNesting deep (the parser enforces it), so recursion is bounded.
    std::optional<double> evaluate(const Tree& t, NodeId n);

    std::optional<double> call(const Tree& t, NodeId n);

    // A number item; `what` names it in messages ("the radius").
    std::optional<double> number(Cursor& c, NodeId after, std::string_view what);

    std::optional<double> positive(Cursor& c, NodeId after, std::string_view what, bool allow_zero = false);

    std::optional<std::int64_t> integer(Cursor& c, NodeId after, std::string_view what, double lo, double hi);

    // A vector item of exactly `dims` values (0: any count of at least 1; a bare number is a
    // vector of one).
    std::optional<std::vector<double>> values(Cursor& c, NodeId after, std::string_view what, std::size_t dims,
                                              std::vector<Span>* spans = nullptr);

    // `values` for a count of at most 3 without a heap vector: a vector of the right size is read
    // here, anything else goes through `values` for its checks and messages.
    std::optional<std::array<double, 3>> fixed_values(Cursor& c, NodeId after, std::string_view what, std::size_t dims);

    std::optional<Vec3> point(Cursor& c, NodeId after, std::string_view what);

    // `rot A` (plane) or `rpy (R, P, Y)` (space); the word is already consumed.
    std::optional<Mat3> rotation(Cursor& c, NodeId word);

    std::optional<std::string_view> name(Cursor& c, NodeId after, std::string_view what);

    // The statement's trailing block, which must come next.
    std::optional<NodeId> block(Cursor& c, NodeId after, std::string_view what);

    // Runs `clause(cursor, word node)` for each clause of each statement of a block; a clause
    // starts with one of `allowed`. The first error of a statement skips the rest of it.
    // Returns false when a statement was skipped because the parser had already reported it (the
    // caller then says nothing about parts that may be missing only because of that).
    // `where_()` names the block in messages; it is called only when there is an error.
    template <class W, class F>
    bool clauses(const Tree& t, NodeId blk, W&& where_, std::span<const Kw> allowed, F&& clause) {
        bool intact = true;
        for (const NodeId stmt : t.children(blk)) {
            if (sink_.full()) return false;
            Cursor c{&t, t.children(stmt), 0, stmt};
            if (has_error(t, stmt)) {  // the parser has said what is wrong
                intact = false;
                continue;
            }
            while (!c.done()) {
                const NodeId first = c.peek();
                const Kw w = t.word(first);
                if (w == Kw::None || std::find(allowed.begin(), allowed.end(), w) == allowed.end()) {
                    std::vector<std::string_view> words;
                    for (const Kw k : allowed) words.push_back(text(k));
                    const NodeKind k = t.kind_of(first);
                    std::string help = k == NodeKind::Name || k == NodeKind::Word ? did_you_mean(t.text_of(first), words) : "";
                    const auto has = [&](Kw x) { return std::find(allowed.begin(), allowed.end(), x) != allowed.end(); };
                    if (w == Kw::Rpy && has(Kw::Rot)) help = "`rpy` is for space; in the plane write `rot ANGLE`";
                    if (w == Kw::Rot && has(Kw::Rpy)) help = "`rot` is for the plane; in space write `rpy (roll, pitch, yaw)`";
                    if (w == Kw::Sphere && has(Kw::Disk)) help = "in the plane a round obstacle is a `disk`";
                    if (w == Kw::Disk && has(Kw::Sphere)) help = "in space a round obstacle is a `sphere`";
                    error(t.span(first), "expected " + join_words(words) + " in " + std::string(where_()) + ", found " +
                                             describe_item(t, first), help);
                    break;
                }
                c.next();
                if (!clause(c, first)) break;
            }
        }
        return intact;
    }

    // ---------------------------------------------------------------- the world

    void check_all();

    const Deferred* choose_robot();

    bool world();
    bool bounds_failed_ = false;

    // Sizes the obstacle arrays for the obstacles written out in the world block (loops may add
    // more), so that a large scene does not grow them step by step.
    void reserve_obstacles(const Tree& t, NodeId blk);

    bool bounds(Cursor& c, NodeId word, Vec3& lower, Vec3& upper);

    std::string suffix_;  // "_3_1" inside loops

    // `for VAR in A .. B { ... }`: the variable takes A, A+1, ..., B-1 (A and B rounded down).
    struct LoopRange {
        std::string_view var;
        NodeId blk{};
        std::int64_t first = 0, last = 0;
        [[nodiscard]] std::size_t count() const { return last > first ? static_cast<std::size_t>(last - first) : 0; }
    };

    // Reads `VAR in A .. B { ... }` after the word `for`.
    std::optional<LoopRange> loop_range(Cursor& c, NodeId word);

    // Runs `body` once per value of the loop, with the variable bound and the name suffix extended;
    // stops after a value that reported an error (the same error each time: say it once) or when
    // `body` returns false.
    template <class F>
    void for_each_value(const LoopRange& r, F&& body) {
        const std::size_t suffix_len = suffix_.size();
        for (std::int64_t i = r.first; i < r.last && !sink_.full(); ++i) {
            locals_.emplace_back(r.var, static_cast<double>(i));
            suffix_ += '_';
            suffix_ += std::to_string(i);
            const std::size_t before = sink_.count();
            const bool go_on = body();
            suffix_.resize(suffix_len);
            locals_.pop_back();
            if (!go_on || sink_.count() != before) break;
        }
    }

    void world_block(const Tree& t, NodeId blk, bool& have_bounds, int depth);

    bool loop(Cursor& c, NodeId word, bool& have_bounds, int depth);

    bool obstacle(Cursor& c, NodeId word);

    // ---------------------------------------------------------------- the robot

    std::vector<LinkDesc> links_;
    std::vector<BodyDesc> base_bodies_;
    std::string robot_name_;
    Span robot_span_;

    // `body SHAPE`; the word `body` is consumed.
    bool body(Cursor& c, NodeId word, std::vector<BodyDesc>& out);

    // `next OFFSET [rot A | rpy V]`; the word is consumed.
    bool next_offset(Cursor& c, NodeId word, Pose& out);

    bool axis(Cursor& c, Vec3& out);

    // `joint ...`; the word is consumed.
    bool joint(Cursor& c, NodeId word, LinkDesc& l);

    // A link's block; `l.name` and `l.span` are set by the caller.
    bool link_block(const Tree& t, NodeId blk, LinkDesc& l);

    bool add_link(LinkDesc l, Span span);

    bool robot(const Deferred& d);

    bool base(Cursor& c, NodeId word);

    bool build_chain();

    // ---------------------------------------------------------------- quotient spaces

    std::vector<Quotient> quotient_list_;

    std::uint16_t movable_in_prefix(std::size_t k) const;

    bool quotients();

    // Definitions, and `for k in A .. B { ... }` over definitions.
    void quotient_block(const Tree& t, NodeId blk);

    void quotient(Cursor& c);

    bool keep_names(const Tree& t, const std::vector<NodeId>& named, Quotient& q);

    // Largest radius of a disk/sphere at the base origin that lies inside a rigid body of the
    // base among bodies [0, end), in the base frame (the base's rotation turns the ball onto
    // itself, so this covers every base orientation). Negative: no body contains the origin.
    double fit_radius(std::uint32_t end) const;

    void fill_bounds(Level& l) const;

    bool build_levels();

    // ---------------------------------------------------------------- the problem

    bool configuration(Cursor& c, NodeId word, std::vector<double>& out);

    void problem(const Deferred& d);

    bool sequence(Cursor& c, NodeId word, const std::vector<std::string_view>& level_names);
};

}  // namespace qs::dsl::check
