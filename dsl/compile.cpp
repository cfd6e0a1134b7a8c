// Syntax trees -> checked Model. The checker walks each statement with a cursor over its items,
// reports the first problem of a statement and moves on to the next one, so that one run shows
// many errors. Later phases run only on valid inputs from earlier ones (no cascades).
#include "dsl/compile.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "dsl/source.hpp"
#include "dsl/syntax.hpp"
#include "dsl/token.hpp"

namespace qs::dsl {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxInteger = 9007199254740992.0;  // 2^53: integers a double holds exactly

std::string fmt(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

std::string join_words(const std::vector<std::string_view>& words) {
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

// Builds an orthonormal frame whose x axis is `x` (unit).
Mat3 frame_with_x(Vec3 x) {
    const Vec3 helper = std::abs(x.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    Vec3 y = cross({0, 0, 1}, x);
    if (norm(y) < 1e-9) y = cross(helper, x);
    y = (1.0 / norm(y)) * y;
    const Vec3 z = cross(x, y);
    return {{x.x, y.x, z.x, x.y, y.y, z.y, x.z, y.z, z.z}};
}

double distance_to_segment(Vec3 p, Vec3 a, Vec3 b) {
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

    Expected<Model, Diagnostics> run(std::string_view path, std::string_view text) {
        model_.source_path = std::string(path);
        override_used_.assign(options_.overrides.size(), false);
        if (text.size() > kMaxFileBytes) {
            files_.push_back({std::string(path), std::string()});
            sink_.error({0, 0, 0}, "file is larger than 16 MiB (" + std::to_string(text.size()) + " bytes)");
            return fail(resolve(files_, sink_));
        }
        total_bytes_ = text.size();
        const Tree* tree = add_file(std::string(path), std::string(text));
        include_stack_.push_back(normal(std::string(path)));
        process_file(*tree, 0);
        include_stack_.pop_back();
        for (std::size_t i = 0; i < options_.overrides.size(); ++i) {
            if (override_used_[i]) continue;
            std::vector<std::string_view> names;
            for (const Let& l : lets_) names.push_back(l.name);
            const std::string& n = options_.overrides[i].name;
            std::string help = did_you_mean(n, names);
            if (help.empty()) help = lets_.empty() ? "the file has no `let`" : "--set replaces the value of a top-level `let`";
            sink_.error({kCommandLine, 0, 0}, "--set " + n + ": the file has no constant " + quote(n), help);
        }
        if (!sink_.full()) check_all();
        if (!sink_.empty()) return fail(resolve(files_, sink_));
        model_.problem.start_at = locate(start_at_);
        model_.problem.goal_at = locate(goal_at_);
        for (const Let& l : lets_) model_.constants.push_back({std::string(l.name), l.value});
        return std::move(model_);
    }

private:
    const CompileOptions& options_;
    const Loader& loader_;
    // The limits in force (dsl::Limits; the documented ones unless the fuzzer lowers them).
    const std::size_t max_links_, max_obstacles_;
    DiagSink sink_;
    Span start_at_, goal_at_;  // the problem's `start` and `goal` statements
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
    std::unordered_set<std::string> obstacle_names_;
    bool obstacles_capped_ = false;

    // ---------------------------------------------------------------- files and includes

    static std::string normal(const std::string& p) {
        return std::filesystem::path(p).lexically_normal().generic_string();
    }

    const Tree* add_file(std::string path, std::string text) {
        const auto id = static_cast<std::uint32_t>(files_.size());
        files_.push_back({std::move(path), std::move(text)});
        const std::string_view src = files_.back().text;
        const Tokens toks = lex(src, id, sink_);
        trees_.push_back(parse(src, id, toks, sink_));
        return &trees_.back();
    }

    int line_of(Span s) const {
        if (s.file >= files_.size()) return 0;
        const std::string& t = files_[s.file].text;
        return 1 + static_cast<int>(std::count(t.begin(), t.begin() + std::min<std::size_t>(s.begin, t.size()), '\n'));
    }
    std::string where(Span s) const {
        std::string out = "line " + std::to_string(line_of(s));
        if (s.file < files_.size() && !files_.empty() && s.file != 0) out += " of " + files_[s.file].path;
        return out;
    }

    void process_file(const Tree& t, int depth) {
        for (const NodeId stmt : t.children(t.root)) {
            if (sink_.full()) return;
            Cursor c{&t, t.children(stmt), 0, stmt};
            if (c.done() || has_error(t, stmt)) continue;
            const NodeId first = c.peek();
            switch (t.word(first)) {
                case Kw::Let: c.next(); let(c); break;
                case Kw::Include: c.next(); include(c, depth); break;
                case Kw::World:
                    if (world_) {
                        error(t.span(first), "a second `world`; a problem has exactly one",
                              "the first world is at " + where(world_->tree->span(world_->stmt)));
                    } else {
                        world_ = Deferred{&t, stmt, lets_.size()};
                    }
                    break;
                case Kw::Robot: robots_.push_back({&t, stmt, lets_.size()}); break;
                case Kw::Quotients: quotients_.push_back({&t, stmt, lets_.size()}); break;
                case Kw::Problem: problems_.push_back({&t, stmt, lets_.size()}); break;
                default: {
                    static const std::vector<std::string_view> top = {"let", "include", "world", "robot", "quotients", "problem"};
                    std::string_view found = t.text_of(first);
                    error(t.span(first), "expected " + join_words(top) + " at the top level, found " + describe_item(t, first),
                          t.kind_of(first) == NodeKind::Name || t.kind_of(first) == NodeKind::Word ? did_you_mean(found, top) : std::string());
                    break;
                }
            }
        }
    }

    void include(Cursor& c, int depth) {
        const Tree& t = *c.t;
        const NodeId kw = c.items[0];
        if (c.peek_kind() != NodeKind::String) {
            error(item_span(c, kw), "expected a file name in double quotes after `include`",
                  "write `include \"scenes/wall.qs\"`");
            return;
        }
        const NodeId s = c.next();
        if (!end_of(c, "the include")) return;
        std::string_view lit = t.text_of(s);
        lit = lit.substr(1, lit.size() - 2);
        if (lit.empty()) {
            error(t.span(s), "empty file name");
            return;
        }
        if (depth + 1 > kMaxIncludeDepth) {
            error(t.span(s), "includes nest deeper than " + std::to_string(kMaxIncludeDepth));
            return;
        }
        const std::filesystem::path base = std::filesystem::path(files_[t.file].path).parent_path();
        const std::filesystem::path lit_path{std::string(lit)};
        const std::string full = normal(lit_path.is_absolute() ? lit_path.string() : (base / lit_path).string());
        if (std::find(include_stack_.begin(), include_stack_.end(), full) != include_stack_.end()) {
            std::string chain;
            for (const std::string& f : include_stack_) chain += f + " -> ";
            error(t.span(s), "include cycle: " + quote(full) + " is already being read",
                  "the chain is " + chain + full);
            return;
        }
        Expected<std::string, std::string> text = loader_(full);
        if (!text) {
            error(t.span(s), "cannot include " + quote(full) + ": " + text.error(),
                  "includes are resolved relative to the including file's directory");
            return;
        }
        if (text->size() > kMaxFileBytes) {
            error(t.span(s), quote(full) + " is larger than 16 MiB");
            return;
        }
        total_bytes_ += text->size();
        if (total_bytes_ > kMaxTotalBytes) {
            error(t.span(s), "the included files add up to more than 64 MiB");
            return;
        }
        const Tree* tree = add_file(full, std::move(*text));
        include_stack_.push_back(full);
        process_file(*tree, depth + 1);
        include_stack_.pop_back();
    }

    void let(Cursor& c) {
        const Tree& t = *c.t;
        const NodeId kw = c.items[0];
        if (c.peek_kind() != NodeKind::Name) {
            if (c.peek_kind() == NodeKind::Word)
                error(t.span(c.peek()), quote(t.text_of(c.peek())) + " is a reserved word and cannot name a constant",
                      "pick another name, e.g. `" + std::string(t.text_of(c.peek())) + "_`");
            else
                error(item_span(c, kw), "expected a name after `let`", "write `let width = 0.2`");
            return;
        }
        const NodeId name_node = c.next();
        const std::string_view name = t.text_of(name_node);
        if (c.peek_kind() != NodeKind::Punct || static_cast<Tok>(t.op_of(c.peek())) != Tok::Equals) {
            error(item_span(c, name_node), "expected `=` after `let " + std::string(name) + "`",
                  "write `let " + std::string(name) + " = VALUE`");
            return;
        }
        c.next();
        if (c.done()) {
            error(item_span(c, c.items[c.i - 1]), "expected a value after `=`");
            return;
        }
        visible_ = lets_.size();
        const std::optional<double> v = scalar(t, c.next());
        if (!v || !end_of(c, "the `let`")) return;
        if (function_named(name) != Fn::None) {
            error(t.span(name_node), quote(name) + " is a function and cannot name a constant");
            return;
        }
        if (const auto it = let_index_.find(name); it != let_index_.end()) {
            error(t.span(name_node), quote(name) + " is already defined",
                  "it was defined at " + where(lets_[it->second].span) + "; a constant cannot be rebound");
            return;
        }
        double value = *v;
        for (std::size_t i = 0; i < options_.overrides.size(); ++i)
            if (options_.overrides[i].name == name) {
                value = options_.overrides[i].value;
                override_used_[i] = true;
            }
        let_index_.emplace(name, static_cast<std::uint32_t>(lets_.size()));
        lets_.push_back({name, value, t.span(name_node)});
    }

    // ---------------------------------------------------------------- diagnostics helpers

    static bool has_error(const Tree& t, NodeId stmt) {
        for (const NodeId n : t.children(stmt))
            if (t.kind_of(n) == NodeKind::Error) return true;
        return false;
    }

    void error(Span s, std::string message, std::string help = {}) { sink_.error(s, std::move(message), std::move(help)); }

    SourceLocation locate(Span s) const {
        DiagSink one;
        one.error(s, {});
        Diagnostic d = resolve(files_, one).front();
        return {std::move(d.file), std::move(d.line_text), d.line, d.column, d.length};
    }

    // The span just after the item (for "expected X after Y").
    static Span item_span(const Cursor& c, NodeId n) {
        const Span s = c.t->span(n);
        return {s.file, s.end, s.end + 1};
    }

    static std::string describe_item(const Tree& t, NodeId n) {
        switch (t.kind_of(n)) {
            case NodeKind::Word:
            case NodeKind::Name:
            case NodeKind::Number: return quote(t.text_of(n));
            case NodeKind::String: return "the string " + quote(t.text_of(n));
            case NodeKind::Punct: return quote(t.text_of(n));
            case NodeKind::Vector: return "a vector";
            case NodeKind::Block: return "a block `{ ... }`";
            default: return "an expression";
        }
    }

    // The statement must end here.
    bool end_of(Cursor& c, std::string_view what) {
        if (c.done()) return true;
        const NodeId n = c.peek();
        error(c.t->span(n), "unexpected " + describe_item(*c.t, n) + " after " + std::string(what),
              c.t->kind_of(n) == NodeKind::Block ? "this statement takes no block" : "one statement per line, or separate them with `;`");
        return false;
    }

    // ---------------------------------------------------------------- expressions

    std::optional<double> lookup(const Tree& t, NodeId n) {
        const std::string_view name = t.text_of(n);
        for (auto it = locals_.rbegin(); it != locals_.rend(); ++it)
            if (it->first == name) return it->second;
        if (const auto it = let_index_.find(name); it != let_index_.end()) {
            if (it->second < visible_) return lets_[it->second].value;
            error(t.span(n), "constant " + quote(name) + " is used before its `let`",
                  "it is defined at " + where(lets_[it->second].span) + "; move the `let` up");
            return std::nullopt;
        }
        std::vector<std::string_view> names;
        for (std::size_t i = 0; i < visible_ && i < lets_.size(); ++i) names.push_back(lets_[i].name);
        for (const auto& l : locals_) names.push_back(l.first);
        std::string help = did_you_mean(name, names);
        if (help.empty() && (name == "x" || name == "y" || name == "z")) help = "an axis name is allowed only after `revolute` or `continuous`";
        error(t.span(n), "unknown constant " + quote(name), help);
        return std::nullopt;
    }

    std::optional<double> finite(const Tree& t, NodeId n, double v) {
        if (std::isfinite(v)) return v;
        error(t.span(n), "the value of this expression is not finite", "check for overflow");
        return std::nullopt;
    }

    // Expressions are at most kMaxNesting deep (the parser enforces it), so recursion is bounded.
    std::optional<double> scalar(const Tree& t, NodeId n) {
        const auto kids = t.children(n);
        switch (t.kind_of(n)) {
            case NodeKind::Number: return t.number_of(n);
            case NodeKind::Pi: return kPi;
            case NodeKind::Name: return lookup(t, n);
            case NodeKind::Paren: return scalar(t, kids[0]);
            case NodeKind::Unary: {
                const auto v = scalar(t, kids[0]);
                if (!v) return v;
                return -*v;
            }
            case NodeKind::Unit: {
                const auto v = scalar(t, kids[0]);
                if (!v) return v;
                return static_cast<Kw>(t.op_of(n)) == Kw::Deg ? finite(t, n, *v * (kPi / 180.0)) : v;
            }
            case NodeKind::Binary: {
                const auto a = scalar(t, kids[0]);
                if (!a) return a;
                const auto b = scalar(t, kids[1]);
                if (!b) return b;
                switch (static_cast<char>(t.op_of(n))) {
                    case '+': return finite(t, n, *a + *b);
                    case '-': return finite(t, n, *a - *b);
                    case '*': return finite(t, n, *a * *b);
                    default:
                        if (*b == 0) {
                            error(t.span(kids[1]), "division by zero");
                            return std::nullopt;
                        }
                        return finite(t, n, *a / *b);
                }
            }
            case NodeKind::Call: return call(t, n);
            case NodeKind::Vector:
                error(t.span(n), "expected a number, found a vector of " + std::to_string(kids.size()) + " values");
                return std::nullopt;
            case NodeKind::Error: return std::nullopt;
            default:
                error(t.span(n), "expected a number, found " + describe_item(t, n));
                return std::nullopt;
        }
    }

    std::optional<double> call(const Tree& t, NodeId n) {
        const Fn f = static_cast<Fn>(t.op_of(n));
        const auto kids = t.children(n);
        const bool two = f == Fn::Min || f == Fn::Max;
        if (two ? kids.size() < 2 : kids.size() != 1) {
            error(t.span(n), "`" + std::string(text(f)) + "` takes " + (two ? "two or more arguments" : "one argument") +
                                 ", found " + std::to_string(kids.size()));
            return std::nullopt;
        }
        std::vector<double> args;
        for (const NodeId k : kids) {
            const auto v = scalar(t, k);
            if (!v) return v;
            args.push_back(*v);
        }
        const double x = args[0];
        switch (f) {
            case Fn::Sqrt:
                if (x < 0) {
                    error(t.span(kids[0]), "sqrt of a negative number (" + fmt(x) + ")");
                    return std::nullopt;
                }
                return std::sqrt(x);
            case Fn::Sin: return std::sin(x);
            case Fn::Cos: return std::cos(x);
            case Fn::Tan: {
                const double v = std::tan(x);
                if (std::abs(std::cos(x)) < 1e-12) {
                    error(t.span(n), "tan is undefined at " + fmt(x));
                    return std::nullopt;
                }
                return finite(t, n, v);
            }
            case Fn::Abs: return std::abs(x);
            case Fn::Min: return *std::min_element(args.begin(), args.end());
            case Fn::Max: return *std::max_element(args.begin(), args.end());
            case Fn::None: break;
        }
        return std::nullopt;
    }

    // A number item; `what` names it in messages ("the radius").
    std::optional<double> number(Cursor& c, NodeId after, std::string_view what) {
        if (c.done() || c.peek_kind() == NodeKind::Word || c.peek_kind() == NodeKind::Block ||
            c.peek_kind() == NodeKind::Punct || c.peek_kind() == NodeKind::String) {
            if (c.done())
                error(item_span(c, after), "expected " + std::string(what) + " after " + quote(c.t->text_of(after)));
            else
                error(c.t->span(c.peek()), "expected " + std::string(what) + ", found " + describe_item(*c.t, c.peek()));
            return std::nullopt;
        }
        return scalar(*c.t, c.next());
    }

    std::optional<double> positive(Cursor& c, NodeId after, std::string_view what, bool allow_zero = false) {
        const NodeId n = c.peek();
        const auto v = number(c, after, what);
        if (!v) return v;
        if (*v < 0 || (!allow_zero && *v == 0)) {
            error(c.t->span(n), std::string(what) + " must be " + (allow_zero ? "zero or positive" : "positive") +
                                    ", found " + fmt(*v));
            return std::nullopt;
        }
        return v;
    }

    std::optional<std::int64_t> integer(Cursor& c, NodeId after, std::string_view what, double lo, double hi) {
        const NodeId n = c.peek();
        const auto v = number(c, after, what);
        if (!v) return std::nullopt;
        if (*v != std::floor(*v) || *v < lo || *v > hi) {
            const auto whole = [](double x) {
                char buf[32];
                std::snprintf(buf, sizeof buf, "%.0f", x);
                return std::string(buf);
            };
            error(c.t->span(n), std::string(what) + " must be a whole number from " + whole(lo) + " to " + whole(hi) +
                                    ", found " + fmt(*v));
            return std::nullopt;
        }
        return static_cast<std::int64_t>(*v);
    }

    // A vector item of exactly `dims` values (0: any count of at least 1; a bare number is a
    // vector of one).
    std::optional<std::vector<double>> values(Cursor& c, NodeId after, std::string_view what, std::size_t dims,
                                              std::vector<Span>* spans = nullptr) {
        if (c.done()) {
            error(item_span(c, after), "expected " + std::string(what) + " after " + quote(c.t->text_of(after)));
            return std::nullopt;
        }
        const Tree& t = *c.t;
        const NodeId n = c.peek();
        std::vector<double> out;
        if (t.kind_of(n) == NodeKind::Vector) {
            c.next();
            for (const NodeId k : t.children(n)) {
                const auto v = scalar(t, k);
                if (!v) return std::nullopt;
                out.push_back(*v);
                if (spans) spans->push_back(t.span(k));
            }
        } else if (dims == 0 && t.kind_of(n) != NodeKind::Word && t.kind_of(n) != NodeKind::Block &&
                   t.kind_of(n) != NodeKind::Punct && t.kind_of(n) != NodeKind::String) {
            c.next();
            const auto v = scalar(t, n);
            if (!v) return std::nullopt;
            out.push_back(*v);
            if (spans) spans->push_back(t.span(n));
        } else {
            error(t.span(n), "expected " + std::string(what) + ", found " + describe_item(t, n),
                  dims == 2 ? "in the plane a vector is `(x, y)`" : dims == 3 ? "in space a vector is `(x, y, z)`" : "");
            return std::nullopt;
        }
        if (dims != 0 && out.size() != dims) {
            error(t.span(n), "expected " + std::string(what) + " with " + std::to_string(dims) + " values, found " +
                                 std::to_string(out.size()),
                  plane_ ? (dims == 2 ? "the world is a plane: write `(x, y)`" : "")
                         : (dims == 3 ? "the world is space: write `(x, y, z)`" : ""));
            return std::nullopt;
        }
        return out;
    }

    std::optional<Vec3> point(Cursor& c, NodeId after, std::string_view what) {
        const auto v = values(c, after, what, plane_ ? 2 : 3);
        if (!v) return std::nullopt;
        return Vec3{(*v)[0], (*v)[1], plane_ ? 0.0 : (*v)[2]};
    }

    // `rot A` (plane) or `rpy (R, P, Y)` (space); the word is already consumed.
    std::optional<Mat3> rotation(Cursor& c, NodeId word) {
        const Kw w = c.t->word(word);
        if (w == Kw::Rot) {
            if (!plane_) {
                error(c.t->span(word), "`rot` turns about z in the plane; in space write `rpy (roll, pitch, yaw)`");
                return std::nullopt;
            }
            const auto a = number(c, word, "an angle");
            if (!a) return std::nullopt;
            return rot_z(*a);
        }
        if (plane_) {
            error(c.t->span(word), "`rpy` is for space; in the plane write `rot ANGLE`");
            return std::nullopt;
        }
        const auto v = values(c, word, "(roll, pitch, yaw)", 3);
        if (!v) return std::nullopt;
        return rpy((*v)[0], (*v)[1], (*v)[2]);
    }

    std::optional<std::string_view> name(Cursor& c, NodeId after, std::string_view what) {
        if (c.peek_kind() == NodeKind::Name) return c.t->text_of(c.next());
        if (c.done() || c.peek_kind() == NodeKind::Block)
            error(c.done() ? item_span(c, after) : c.t->span(c.peek()), "expected " + std::string(what) + " after " + quote(c.t->text_of(after)));
        else if (c.peek_kind() == NodeKind::Word)
            error(c.t->span(c.peek()), quote(c.t->text_of(c.peek())) + " is a reserved word and cannot be " + std::string(what));
        else
            error(c.t->span(c.peek()), "expected " + std::string(what) + ", found " + describe_item(*c.t, c.peek()));
        return std::nullopt;
    }

    // The statement's trailing block, which must come next.
    std::optional<NodeId> block(Cursor& c, NodeId after, std::string_view what) {
        if (c.peek_kind() == NodeKind::Block) return c.next();
        error(c.done() ? item_span(c, after) : c.t->span(c.peek()),
              "expected `{` to open " + std::string(what) + (c.done() ? "" : ", found " + describe_item(*c.t, c.peek())));
        return std::nullopt;
    }

    // Runs `clause(cursor, word node)` for each clause of each statement of a block; a clause
    // starts with one of `allowed`. The first error of a statement skips the rest of it.
    // Returns false when a statement was skipped because the parser had already reported it (the
    // caller then says nothing about parts that may be missing only because of that).
    template <class F>
    bool clauses(const Tree& t, NodeId blk, std::string_view where_, const std::vector<Kw>& allowed, F&& clause) {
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
                    error(t.span(first), "expected " + join_words(words) + " in " + std::string(where_) + ", found " +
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

    void check_all() {
        const bool quiet = !sink_.empty();  // a broken statement may be the missing part
        if (!world_) {
            if (quiet) return;
            error({0, 0, 0}, "the file has no `world`", "add `world plane { bounds (-1, -1) (1, 1) }`");
            return;
        }
        if (!world()) return;
        if (robots_.empty()) {
            if (!quiet) error({0, 0, 0}, "the file has no `robot`");
            return;
        }
        if (problems_.empty()) {
            if (!quiet) error({0, 0, 0}, "the file has no `problem`", "add `problem { start (...) goal (...) }`");
        } else if (problems_.size() > 1) {
            error(problems_[1].tree->span(problems_[1].stmt), "a second `problem`; a file has exactly one");
        }
        const Deferred* chosen = choose_robot();
        std::vector<std::string_view> robot_names;
        for (const Deferred& r : robots_) {
            Cursor c{r.tree, r.tree->children(r.stmt), 1, r.stmt};
            if (c.peek_kind() == NodeKind::Name) robot_names.push_back(r.tree->text_of(c.peek()));
        }
        for (std::size_t i = 0; i < robot_names.size(); ++i)
            for (std::size_t j = 0; j < i; ++j)
                if (robot_names[i] == robot_names[j]) error(robots_[i].tree->span(robots_[i].stmt), "a second robot named " + quote(robot_names[i]));
        for (const Deferred& q : quotients_) {
            Cursor c{q.tree, q.tree->children(q.stmt), 1, q.stmt};
            if (c.peek_kind() == NodeKind::Name) {
                const std::string_view n = q.tree->text_of(c.peek());
                if (std::find(robot_names.begin(), robot_names.end(), n) == robot_names.end())
                    error(q.tree->span(c.peek()), "`quotients` of unknown robot " + quote(n), did_you_mean(n, robot_names));
            }
        }
        if (!chosen || sink_.full()) return;
        if (!robot(*chosen)) return;
        if (!quotients()) return;
        if (!problems_.empty()) problem(problems_[0]);
    }

    const Deferred* choose_robot() {
        std::optional<std::string_view> wanted;
        Span at{};
        if (!problems_.empty()) {
            const Deferred& p = problems_[0];
            Cursor c{p.tree, p.tree->children(p.stmt), 1, p.stmt};
            if (c.peek_kind() == NodeKind::Block)
                for (const NodeId s : p.tree->children(c.peek())) {
                    const auto items = p.tree->children(s);
                    if (items.size() >= 2 && p.tree->word(items[0]) == Kw::Robot && p.tree->kind_of(items[1]) == NodeKind::Name) {
                        wanted = p.tree->text_of(items[1]);
                        at = p.tree->span(items[1]);
                    }
                }
        }
        std::vector<std::string_view> names;
        for (const Deferred& r : robots_) {
            const auto items = r.tree->children(r.stmt);
            const std::string_view n = items.size() >= 2 && r.tree->kind_of(items[1]) == NodeKind::Name ? r.tree->text_of(items[1]) : "";
            names.push_back(n);
            if (wanted && n == *wanted) return &r;
        }
        if (wanted) {
            error(at, "unknown robot " + quote(*wanted), did_you_mean(*wanted, names));
            return nullptr;
        }
        if (robots_.size() == 1) return &robots_[0];
        error(problems_.empty() ? Span{} : problems_[0].tree->span(problems_[0].stmt),
              "the file has " + std::to_string(robots_.size()) + " robots; say which one to plan for",
              "add `robot " + std::string(names[0]) + "` to the problem");
        return nullptr;
    }

    bool world() {
        const Deferred& d = *world_;
        const Tree& t = *d.tree;
        visible_ = d.visible;
        Cursor c{&t, t.children(d.stmt), 1, d.stmt};
        const NodeId kw = c.items[0];
        const Kw kind = c.peek_word();
        if (kind != Kw::Plane && kind != Kw::Space) {
            error(c.done() ? item_span(c, kw) : t.span(c.peek()), "expected `plane` or `space` after `world`",
                  "write `world plane { ... }` (2D) or `world space { ... }` (3D)");
            return false;
        }
        const NodeId kind_node = c.next();
        plane_ = kind == Kw::Plane;
        model_.world = plane_ ? WorldKind::Plane : WorldKind::Space;
        const auto blk = block(c, kind_node, "the world");
        if (!blk || !end_of(c, "the world's block")) return false;
        bool have_bounds = false;
        world_block(t, *blk, have_bounds, 0);
        if (!have_bounds && !bounds_failed_) {
            error(t.span(kind_node), "the world has no `bounds`",
                  plane_ ? "add `bounds (-3, -3) (3, 3)`" : "add `bounds (-3, -3, -3) (3, 3, 3)`");
        }
        // Bad obstacles do not stop the robot's checks; missing bounds do (they are its defaults).
        return have_bounds;
    }
    bool bounds_failed_ = false;

    bool bounds(Cursor& c, NodeId word, Vec3& lower, Vec3& upper) {
        const NodeId lo_node = c.peek();
        const auto lo = point(c, word, "the lower corner");
        if (!lo) return false;
        const auto hi = point(c, lo_node, "the upper corner");
        if (!hi) return false;
        const char* axis[] = {"x", "y", "z"};
        const double l[] = {lo->x, lo->y, lo->z}, u[] = {hi->x, hi->y, hi->z};
        for (int i = 0; i < (plane_ ? 2 : 3); ++i) {
            if (!(l[i] < u[i])) {
                error(c.t->span(c.stmt), std::string(l[i] == u[i] ? "zero-length" : "inverted") + " bounds: the lower " +
                                             axis[i] + " (" + fmt(l[i]) + ") must be below the upper " + axis[i] + " (" + fmt(u[i]) + ")",
                      "write `bounds LOWER UPPER` with every component of LOWER below UPPER");
                return false;
            }
            // Finite corners can still be too far apart: every level's extent, range and edge
            // step derive from upper - lower.
            if (!std::isfinite(u[i] - l[i])) {
                error(c.t->span(c.stmt), std::string("the bounds are too large: the extent in ") + axis[i] + " (" + fmt(u[i]) + " - " +
                                             fmt(l[i]) + ") is not a finite number");
                return false;
            }
        }
        lower = *lo;
        upper = *hi;
        return true;
    }

    std::string suffix_;  // "_3_1" inside loops

    void world_block(const Tree& t, NodeId blk, bool& have_bounds, int depth) {
        const std::vector<Kw> allowed = plane_ ? std::vector<Kw>{Kw::Bounds, Kw::Box, Kw::Disk, Kw::Capsule, Kw::For}
                                               : std::vector<Kw>{Kw::Bounds, Kw::Box, Kw::Sphere, Kw::Capsule, Kw::For};
        if (!clauses(t, blk, plane_ ? "a plane world" : "a space world", allowed, [&](Cursor& c, NodeId word) {
            switch (t.word(word)) {
                case Kw::Bounds:
                    if (depth > 0) {
                        error(t.span(word), "`bounds` inside a `for` loop");
                        return false;
                    }
                    if (have_bounds) {
                        error(t.span(word), "the world's `bounds` are given twice");
                        return false;
                    }
                    if (!bounds(c, word, model_.world_lower, model_.world_upper)) {
                        bounds_failed_ = true;
                        return false;
                    }
                    have_bounds = true;
                    return end_of(c, "the bounds");
                case Kw::For: return loop(c, word, have_bounds, depth);
                default: return obstacle(c, word);
            }
        }))
            bounds_failed_ = true;  // a broken statement may have held the bounds
    }

    bool loop(Cursor& c, NodeId word, bool& have_bounds, int depth) {
        const Tree& t = *c.t;
        const auto var = name(c, word, "a loop variable");
        if (!var) return false;
        const NodeId var_node = c.items[c.i - 1];
        if (c.peek_word() != Kw::In) {
            error(c.done() ? item_span(c, var_node) : t.span(c.peek()), "expected `in` after the loop variable",
                  "write `for i in 0 .. 10 { ... }`");
            return false;
        }
        const NodeId in = c.next();
        const NodeId a_node = c.peek();
        const auto a = number(c, in, "the first value");
        if (!a) return false;
        if (c.peek_kind() != NodeKind::Punct || static_cast<Tok>(t.op_of(c.peek())) != Tok::DotDot) {
            error(c.done() ? item_span(c, a_node) : t.span(c.peek()), "expected `..` in the loop's range",
                  "write `for i in 0 .. 10 { ... }`");
            return false;
        }
        const NodeId dots = c.next();
        const auto b = number(c, dots, "the end value");
        if (!b) return false;
        const auto blk = block(c, dots, "the loop's body");
        if (!blk) return false;
        if (std::abs(*a) > 1e9 || std::abs(*b) > 1e9) {
            error(t.span(a_node), "loop bounds must lie within -1e9 .. 1e9");
            return false;
        }
        if (let_index_.count(*var) != 0) {
            error(t.span(var_node), "the loop variable " + quote(*var) + " hides a constant of the same name");
            return false;
        }
        const auto first = static_cast<std::int64_t>(std::floor(*a)), last = static_cast<std::int64_t>(std::floor(*b));
        const std::size_t count = last > first ? static_cast<std::size_t>(last - first) : 0;
        if (count > max_obstacles_ || loop_iterations_ + count > max_obstacles_) {
            error(t.span(word), "the loops repeat more than " + std::to_string(max_obstacles_) + " times in all",
                  "a problem has at most " + std::to_string(max_obstacles_) + " obstacles");
            return false;
        }
        loop_iterations_ += count;
        const std::size_t suffix_len = suffix_.size();
        for (std::int64_t i = first; i < last && !sink_.full() && !obstacles_capped_; ++i) {
            locals_.emplace_back(*var, static_cast<double>(i));
            suffix_ += '_';
            suffix_ += std::to_string(i);
            const std::size_t before = sink_.count();
            world_block(t, *blk, have_bounds, depth + 1);
            suffix_.resize(suffix_len);
            locals_.pop_back();
            if (sink_.count() != before) break;  // the same error each time: say it once
        }
        return end_of(c, "the loop");
    }

    bool obstacle(Cursor& c, NodeId word) {
        const Tree& t = *c.t;
        const Kw kind = t.word(word);
        const auto nm = name(c, word, "an obstacle name");
        if (!nm) return false;
        const NodeId name_node = c.items[c.i - 1];
        const auto blk = block(c, name_node, "the obstacle");
        if (!blk) return false;
        std::optional<Vec3> at, size, from, to;
        std::optional<double> radius;
        Mat3 rot;
        bool have_rot = false;
        std::vector<Kw> allowed;
        std::string what = std::string(text(kind)) + " " + quote(*nm);
        if (kind == Kw::Box) allowed = {Kw::At, Kw::Size, plane_ ? Kw::Rot : Kw::Rpy};
        else if (kind == Kw::Capsule) allowed = {Kw::From, Kw::To, Kw::Radius};
        else allowed = {Kw::At, Kw::Radius};
        const std::size_t errors = sink_.count();
        const bool intact = clauses(t, *blk, what, allowed, [&](Cursor& p, NodeId w) {
            auto once = [&](bool given) {
                if (given) error(t.span(w), quote(t.text_of(w)) + " is given twice in " + what);
                return !given;
            };
            switch (t.word(w)) {
                case Kw::At: if (!once(at.has_value())) return false; at = point(p, w, "a position"); return at.has_value();
                case Kw::From: if (!once(from.has_value())) return false; from = point(p, w, "a point"); return from.has_value();
                case Kw::To: if (!once(to.has_value())) return false; to = point(p, w, "a point"); return to.has_value();
                case Kw::Size: {
                    if (!once(size.has_value())) return false;
                    const NodeId sn = p.peek();
                    size = point(p, w, "a size");
                    if (!size) return false;
                    if (size->x <= 0 || size->y <= 0 || (!plane_ && size->z <= 0)) {
                        error(t.span(sn), "a box's size must be positive in every axis",
                              "`size` is the full width of each side");
                        size.reset();
                        return false;
                    }
                    return true;
                }
                case Kw::Radius:
                    if (!once(radius.has_value())) return false;
                    radius = positive(p, w, "the radius", kind == Kw::Capsule);
                    return radius.has_value();
                default: {
                    if (!once(have_rot)) return false;
                    const auto r = rotation(p, w);
                    if (!r) return false;
                    rot = *r;
                    have_rot = true;
                    return true;
                }
            }
        });
        if (sink_.count() != errors || !intact) return true;  // reported; the statement's rest is fine
        auto missing = [&](bool ok, std::string_view part) {
            if (!ok) error(t.span(name_node), what + " has no `" + std::string(part) + "`");
            return ok;
        };
        std::string full_name = std::string(*nm) + suffix_;
        if (kind == Kw::Box) {
            if (!missing(at.has_value(), "at") || !missing(size.has_value(), "size")) return true;
        } else if (kind == Kw::Capsule) {
            if (!missing(from.has_value(), "from") || !missing(to.has_value(), "to") || !missing(radius.has_value(), "radius")) return true;
            if (norm(*to - *from) == 0 && *radius == 0) {
                error(t.span(name_node), what + " has length 0 and radius 0: it has no extent", "give it a length or a radius");
                return true;
            }
        } else if (!missing(at.has_value(), "at") || !missing(radius.has_value(), "radius")) {
            return true;
        }
        if (model_.obstacles.size() >= max_obstacles_) {
            error(t.span(name_node), "more than " + std::to_string(max_obstacles_) + " obstacles");
            obstacles_capped_ = true;
            return false;
        }
        if (!obstacle_names_.insert(full_name).second) {
            error(t.span(name_node), "a second obstacle named " + quote(full_name),
                  suffix_.empty() ? "obstacle names are unique" : "inside a loop the name gets the loop value appended");
            return true;
        }
        Obstacles& o = model_.obstacles;
        if (kind == Kw::Box) {
            o.box_pose.push_back({rot, *at});
            o.box_half.push_back({size->x / 2, size->y / 2, plane_ ? 0.5 : size->z / 2});
            o.box_name.push_back(std::move(full_name));
        } else if (kind == Kw::Capsule) {
            const Vec3 d = *to - *from;
            const double len = norm(d);
            Mat3 r;
            if (len > 0) r = plane_ ? rot_z(std::atan2(d.y, d.x)) : frame_with_x((1.0 / len) * d);
            o.capsule_pose.push_back({r, 0.5 * (*from + *to)});
            o.capsule_half_length.push_back(len / 2);
            o.capsule_radius.push_back(*radius);
            o.capsule_name.push_back(std::move(full_name));
        } else {
            o.sphere_center.push_back(*at);
            o.sphere_radius.push_back(*radius);
            o.sphere_name.push_back(std::move(full_name));
        }
        return true;
    }

    // ---------------------------------------------------------------- the robot

    std::vector<LinkDesc> links_;
    std::vector<BodyDesc> base_bodies_;
    std::string robot_name_;
    Span robot_span_;

    // `body SHAPE`; the word `body` is consumed.
    bool body(Cursor& c, NodeId word, std::vector<BodyDesc>& out) {
        const Tree& t = *c.t;
        const Kw shape = c.peek_word();
        const Kw round = plane_ ? Kw::Disk : Kw::Sphere;
        if (shape != Kw::Capsule && shape != Kw::Box && shape != round) {
            const std::vector<std::string_view> words = {"capsule", "box", text(round)};
            std::string help = c.peek_kind() == NodeKind::Name ? did_you_mean(t.text_of(c.peek()), words) : "";
            if (!c.done() && (c.peek_word() == Kw::Disk || c.peek_word() == Kw::Sphere))
                help = plane_ ? "in the plane a round body is a `disk`" : "in space a round body is a `sphere`";
            error(c.done() ? item_span(c, word) : t.span(c.peek()),
                  "expected a body shape (" + join_words(words) + ")" + (c.done() ? "" : ", found " + describe_item(t, c.peek())), help);
            return false;
        }
        const NodeId shape_node = c.next();
        BodyDesc b;
        if (shape == Kw::Capsule) {
            Vec3 from, to;
            if (c.peek_word() == Kw::From) {
                const NodeId f = c.next();
                const auto p = point(c, f, "a point");
                if (!p) return false;
                if (c.peek_word() != Kw::To) {
                    error(c.done() ? item_span(c, f) : t.span(c.peek()), "expected `to` after the capsule's `from` point");
                    return false;
                }
                const NodeId tw = c.next();
                const auto q = point(c, tw, "a point");
                if (!q) return false;
                from = *p;
                to = *q;
            } else {
                const NodeId ln = c.peek();
                const auto len = number(c, shape_node, "the capsule's length (or `from P to Q`)");
                if (!len) return false;
                if (*len < 0) {
                    error(t.span(ln), "a capsule's length must be zero or positive, found " + fmt(*len));
                    return false;
                }
                to = {*len, 0, 0};
            }
            if (c.peek_word() != Kw::Radius) {
                error(c.done() ? item_span(c, c.items[c.i - 1]) : t.span(c.peek()), "expected `radius` in the capsule body",
                      "write `body capsule 0.5 radius 0.04`");
                return false;
            }
            const NodeId rw = c.next();
            const auto r = positive(c, rw, "the radius", true);
            if (!r) return false;
            const Vec3 d = to - from;
            const double len = norm(d);
            if (len == 0 && *r == 0) {
                error(t.span(shape_node), "a capsule of length 0 and radius 0 has no extent: it can never collide",
                      "give it a length or a radius");
                return false;
            }
            b.kind = ShapeKind::Capsule;
            if (len > 0) b.local.rot = plane_ ? rot_z(std::atan2(d.y, d.x)) : frame_with_x((1.0 / len) * d);
            b.local.pos = 0.5 * (from + to);
            b.half = {len / 2, 0, 0};
            b.radius = *r;
        } else if (shape == Kw::Box) {
            if (c.peek_word() != Kw::Size) {
                error(c.done() ? item_span(c, shape_node) : t.span(c.peek()), "expected `size` after `box`", "write `body box size (0.4, 0.2)`");
                return false;
            }
            const NodeId sw = c.next();
            const NodeId sn = c.peek();
            const auto s = point(c, sw, "a size");
            if (!s) return false;
            if (s->x <= 0 || s->y <= 0 || (!plane_ && s->z <= 0)) {
                error(t.span(sn), "a box's size must be positive in every axis", "`size` is the full width of each side");
                return false;
            }
            b.kind = ShapeKind::Box;
            b.half = {s->x / 2, s->y / 2, plane_ ? 0.5 : s->z / 2};
        } else {
            const auto r = positive(c, shape_node, "the radius");
            if (!r) return false;
            b.kind = ShapeKind::Sphere;
            b.radius = *r;
        }
        // Optional placement, binding to this shape.
        bool have_at = false, have_rot = false;
        for (;;) {
            const Kw w = c.peek_word();
            if (w == Kw::At && !have_at && shape != Kw::Capsule) {
                const NodeId aw = c.next();
                const auto p = point(c, aw, "a position");
                if (!p) return false;
                b.local.pos = *p;
                have_at = true;
            } else if ((w == Kw::Rot || w == Kw::Rpy) && !have_rot && shape == Kw::Box) {
                const NodeId rw = c.next();
                const auto r = rotation(c, rw);
                if (!r) return false;
                b.local.rot = *r;
                have_rot = true;
            } else {
                break;
            }
        }
        out.push_back(b);
        return true;
    }

    // `next OFFSET [rot A | rpy V]`; the word is consumed.
    bool next_offset(Cursor& c, NodeId word, Pose& out) {
        const Tree& t = *c.t;
        if (c.peek_kind() == NodeKind::Vector) {
            const auto p = point(c, word, "an offset");
            if (!p) return false;
            out.pos = *p;
        } else {
            const auto l = number(c, word, "an offset (a length or a vector)");
            if (!l) return false;
            out.pos = {*l, 0, 0};
        }
        if (c.peek_word() == Kw::Rot || c.peek_word() == Kw::Rpy) {
            const NodeId rw = c.next();
            const auto r = rotation(c, rw);
            if (!r) return false;
            out.rot = *r;
        }
        (void)t;
        return true;
    }

    bool axis(Cursor& c, Vec3& out) {
        const Tree& t = *c.t;
        if (c.peek_kind() == NodeKind::Name) {
            const std::string_view a = t.text_of(c.peek());
            if (a == "x" || a == "y" || a == "z") {
                const NodeId n = c.next();
                if (plane_ && a != "z") {
                    error(t.span(n), "in the plane every joint turns about z", "drop the axis");
                    return false;
                }
                out = a == "x" ? Vec3{1, 0, 0} : a == "y" ? Vec3{0, 1, 0} : Vec3{0, 0, 1};
                return true;
            }
        }
        if (!plane_ && c.peek_kind() == NodeKind::Vector && t.children(c.peek()).size() == 3) {
            const NodeId n = c.peek();
            const auto v = values(c, n, "an axis", 3);
            if (!v) return false;
            const Vec3 a{(*v)[0], (*v)[1], (*v)[2]};
            if (norm(a) < 1e-9) {
                error(t.span(n), "a joint axis must not be zero");
                return false;
            }
            out = (1.0 / norm(a)) * a;
        }
        return true;
    }

    // `joint ...`; the word is consumed.
    bool joint(Cursor& c, NodeId word, LinkDesc& l) {
        const Tree& t = *c.t;
        const Kw k = c.peek_word();
        if (k != Kw::Revolute && k != Kw::Continuous && k != Kw::Fixed) {
            const std::vector<std::string_view> words = {"revolute", "continuous", "fixed"};
            error(c.done() ? item_span(c, word) : t.span(c.peek()),
                  "expected a joint kind (" + join_words(words) + ")" + (c.done() ? "" : ", found " + describe_item(t, c.peek())),
                  c.peek_kind() == NodeKind::Name ? did_you_mean(t.text_of(c.peek()), words) : "");
            return false;
        }
        const NodeId kn = c.next();
        l.joint = k == Kw::Revolute ? JointKind::Revolute : k == Kw::Continuous ? JointKind::Continuous : JointKind::Fixed;
        if (k == Kw::Fixed) return true;
        if (!axis(c, l.axis)) return false;
        if (k == Kw::Continuous) {
            l.lower = -kPi;
            l.upper = kPi;
            return true;
        }
        if (c.peek_kind() != NodeKind::Vector) {
            error(c.done() ? item_span(c, c.items[c.i - 1]) : t.span(c.peek()), "expected the joint's limits `(LOW, HIGH)`",
                  "write `joint revolute (-90 deg, 90 deg)`, or `joint continuous` for a joint without limits");
            return false;
        }
        const NodeId ln = c.peek();
        const auto lim = values(c, kn, "the limits (LOW, HIGH)", 2);
        if (!lim) return false;
        if ((*lim)[0] > (*lim)[1]) {
            error(t.span(ln), "joint limits (" + fmt((*lim)[0]) + ", " + fmt((*lim)[1]) + "): the lower limit is above the upper",
                  "swap them");
            return false;
        }
        if ((*lim)[0] == (*lim)[1]) {
            error(t.span(ln), "joint limits (" + fmt((*lim)[0]) + ", " + fmt((*lim)[1]) + ") leave no motion",
                  "use `joint fixed` for a joint that does not move");
            return false;
        }
        l.lower = (*lim)[0];
        l.upper = (*lim)[1];
        return true;
    }

    // A link's block; `l.name` and `l.span` are set by the caller.
    bool link_block(const Tree& t, NodeId blk, LinkDesc& l) {
        bool have_joint = false, have_next = false;
        const std::size_t errors = sink_.count();
        const bool intact = clauses(t, blk, "link " + quote(l.name), {Kw::Joint, Kw::Body, Kw::Next}, [&](Cursor& c, NodeId w) {
            switch (t.word(w)) {
                case Kw::Joint:
                    if (have_joint) {
                        error(t.span(w), "a second `joint` in link " + quote(l.name), "a link has one joint");
                        return false;
                    }
                    have_joint = true;
                    return joint(c, w, l);
                case Kw::Body: return body(c, w, l.bodies);
                default:
                    if (have_next) {
                        error(t.span(w), "a second `next` in link " + quote(l.name));
                        return false;
                    }
                    have_next = true;
                    return next_offset(c, w, l.next);
            }
        });
        if (sink_.count() != errors || !intact) return false;
        if (!have_joint) {
            error(l.span, "link " + quote(l.name) + " has no joint", "add `joint revolute (LOW, HIGH)`, `joint continuous` or `joint fixed`");
            return false;
        }
        return true;
    }

    bool add_link(LinkDesc l, Span span) {
        if (links_.size() >= max_links_) {
            error(span, "more than " + std::to_string(max_links_) + " links");
            return false;
        }
        for (const LinkDesc& o : links_)
            if (o.name == l.name) {
                error(span, "a second link named " + quote(l.name), "the first is at " + where(o.span));
                return false;
            }
        links_.push_back(std::move(l));
        return true;
    }

    bool robot(const Deferred& d) {
        const Tree& t = *d.tree;
        visible_ = d.visible;
        Cursor c{&t, t.children(d.stmt), 1, d.stmt};
        const auto nm = name(c, c.items[0], "a robot name");
        if (!nm) return false;
        robot_name_ = std::string(*nm);
        robot_span_ = t.span(c.items[1]);
        const auto blk = block(c, c.items[1], "the robot");
        if (!blk || !end_of(c, "the robot's block")) return false;
        const std::size_t errors = sink_.count();
        bool have_base = false, have_self = false;
        bool intact = true;
        Chain& ch = model_.chain;
        ch.position_lower = model_.world_lower;
        ch.position_upper = model_.world_upper;
        intact = clauses(t, *blk, "robot " + quote(robot_name_), {Kw::Base, Kw::Link, Kw::Repeat, Kw::SelfCollision}, [&](Cursor& p, NodeId w) {
            switch (t.word(w)) {
                case Kw::Base:
                    if (have_base) {
                        error(t.span(w), "a second `base` in robot " + quote(robot_name_));
                        return false;
                    }
                    have_base = true;
                    return base(p, w);
                case Kw::SelfCollision: {
                    const Kw v = p.peek_word();
                    if (v != Kw::On && v != Kw::Off) {
                        error(p.done() ? item_span(p, w) : t.span(p.peek()), "expected `on` or `off` after `self_collision`");
                        return false;
                    }
                    if (have_self) {
                        error(t.span(w), "`self_collision` is given twice");
                        return false;
                    }
                    have_self = true;
                    p.next();
                    ch.self_collision = v == Kw::On;
                    return true;
                }
                case Kw::Link: {
                    const auto ln = name(p, w, "a link name");
                    if (!ln) return false;
                    const NodeId ln_node = p.items[p.i - 1];
                    const auto lb = block(p, ln_node, "the link");
                    if (!lb) return false;
                    LinkDesc l;
                    l.name = std::string(*ln);
                    l.span = t.span(ln_node);
                    if (!link_block(t, *lb, l)) return true;
                    return add_link(std::move(l), t.span(ln_node));
                }
                default: {  // repeat N link PREFIX { ... }
                    const NodeId nn = p.peek();
                    const auto n = integer(p, w, "the repeat count", 1, static_cast<double>(max_links_));
                    if (!n) return false;
                    if (p.peek_word() != Kw::Link) {
                        error(p.done() ? item_span(p, nn) : t.span(p.peek()), "expected `link` after the repeat count",
                              "write `repeat 8 link l { ... }`");
                        return false;
                    }
                    const NodeId lw = p.next();
                    const auto prefix = name(p, lw, "a link name prefix");
                    if (!prefix) return false;
                    const NodeId pn = p.items[p.i - 1];
                    const auto lb = block(p, pn, "the link");
                    if (!lb) return false;
                    LinkDesc l;
                    l.name = std::string(*prefix) + "1";
                    l.span = t.span(pn);
                    if (!link_block(t, *lb, l)) return true;
                    if (links_.size() + static_cast<std::size_t>(*n) > max_links_) {
                        error(t.span(nn), "the robot would have more than " + std::to_string(max_links_) + " links");
                        return false;
                    }
                    for (std::int64_t i = 1; i <= *n; ++i) {
                        LinkDesc copy = l;
                        copy.name = std::string(*prefix) + std::to_string(i);
                        if (!add_link(std::move(copy), t.span(pn))) return false;
                    }
                    return true;
                }
            }
        });
        if (sink_.count() != errors || !intact) return false;
        if (!have_base) {
            error(robot_span_, "robot " + quote(robot_name_) + " has no `base`",
                  plane_ ? "add `base fixed { at (0, 0) }` or `base planar { body disk 0.1 }`" : "add `base fixed` or `base spatial { ... }`");
            return false;
        }
        return build_chain();
    }

    bool base(Cursor& c, NodeId word) {
        const Tree& t = *c.t;
        const Kw k = c.peek_word();
        if (k != Kw::Fixed && k != Kw::Planar && k != Kw::Spatial) {
            const std::vector<std::string_view> words = {"fixed", "planar", "spatial"};
            error(c.done() ? item_span(c, word) : t.span(c.peek()),
                  "expected a base kind (" + join_words(words) + ")" + (c.done() ? "" : ", found " + describe_item(t, c.peek())),
                  c.peek_kind() == NodeKind::Name ? did_you_mean(t.text_of(c.peek()), words) : "");
            return false;
        }
        const NodeId kn = c.next();
        if (k == Kw::Planar && !plane_) {
            error(t.span(kn), "a `planar` base moves in the plane, but the world is space", "use `base spatial`");
            return false;
        }
        if (k == Kw::Spatial && plane_) {
            error(t.span(kn), "a `spatial` base moves in space, but the world is a plane", "use `base planar`");
            return false;
        }
        Chain& ch = model_.chain;
        ch.base = k == Kw::Fixed ? BaseKind::Fixed : k == Kw::Planar ? BaseKind::Planar : BaseKind::Spatial;
        if (c.done()) return true;  // `base fixed` alone: at the origin, no bodies
        const auto blk = block(c, kn, "the base");
        if (!blk) return false;
        std::vector<Kw> allowed = {Kw::Body, Kw::Next};
        if (k == Kw::Fixed) {
            allowed.push_back(Kw::At);
            allowed.push_back(plane_ ? Kw::Rot : Kw::Rpy);
        } else {
            allowed.push_back(Kw::Bounds);
        }
        bool have_at = false, have_rot = false, have_next = false, have_bounds = false;
        clauses(t, *blk, "the base", allowed, [&](Cursor& p, NodeId w) {
            auto once = [&](bool& given) {
                if (given) error(t.span(w), quote(t.text_of(w)) + " is given twice in the base");
                const bool ok = !given;
                given = true;
                return ok;
            };
            switch (t.word(w)) {
                case Kw::Body: return body(p, w, base_bodies_);
                case Kw::Next: return once(have_next) && next_offset(p, w, ch.base_next);
                case Kw::At: {
                    if (!once(have_at)) return false;
                    const auto pt = point(p, w, "a position");
                    if (!pt) return false;
                    ch.base_pose.pos = *pt;
                    return true;
                }
                case Kw::Bounds: return once(have_bounds) && bounds(p, w, ch.position_lower, ch.position_upper);
                default: {
                    if (!once(have_rot)) return false;
                    const auto r = rotation(p, w);
                    if (!r) return false;
                    ch.base_pose.rot = *r;
                    return true;
                }
            }
        });
        return true;
    }

    bool build_chain() {
        Chain& ch = model_.chain;
        Bodies& bodies = model_.bodies;
        auto add_body = [&](std::uint16_t frame, const BodyDesc& b, std::string nm) {
            bodies.frame.push_back(frame);
            bodies.kind.push_back(b.kind);
            bodies.local.push_back(b.local);
            bodies.half.push_back(b.half);
            bodies.radius.push_back(b.radius);
            bodies.name.push_back(std::move(nm));
        };
        for (std::size_t i = 0; i < base_bodies_.size(); ++i)
            add_body(0, base_bodies_[i], i == 0 ? "base" : "base." + std::to_string(i + 1));
        std::int16_t coord = 0;
        for (std::size_t j = 0; j < links_.size(); ++j) {
            const LinkDesc& l = links_[j];
            ch.joint_kind.push_back(l.joint);
            ch.joint_axis.push_back(l.axis);
            ch.joint_lower.push_back(l.lower);
            ch.joint_upper.push_back(l.upper);
            ch.joint_coordinate.push_back(l.joint == JointKind::Fixed ? std::int16_t{-1} : coord++);
            ch.next.push_back(l.next);
            ch.link_name.push_back(l.name);
            for (std::size_t i = 0; i < l.bodies.size(); ++i)
                add_body(static_cast<std::uint16_t>(j + 1), l.bodies[i], i == 0 ? l.name : l.name + "." + std::to_string(i + 1));
        }
        if (ch.base != BaseKind::Fixed) {
            const char* axis[] = {"x", "y", "z"};
            const double lo[] = {ch.position_lower.x, ch.position_lower.y, ch.position_lower.z};
            const double hi[] = {ch.position_upper.x, ch.position_upper.y, ch.position_upper.z};
            const double wl[] = {model_.world_lower.x, model_.world_lower.y, model_.world_lower.z};
            const double wu[] = {model_.world_upper.x, model_.world_upper.y, model_.world_upper.z};
            for (int i = 0; i < (plane_ ? 2 : 3); ++i)
                if (lo[i] < wl[i] || hi[i] > wu[i]) {
                    error(robot_span_, std::string("the base's bounds leave the world in ") + axis[i] + ": " + fmt(lo[i]) + " .. " +
                                           fmt(hi[i]) + " is not inside " + fmt(wl[i]) + " .. " + fmt(wu[i]));
                    return false;
                }
        }
        if (ch.base == BaseKind::Fixed && coord == 0) {
            error(robot_span_, "robot " + quote(robot_name_) + " cannot move: its base is fixed and it has no movable joint");
            return false;
        }
        if (bodies.size() == 0) {
            error(robot_span_, "robot " + quote(robot_name_) + " has no body: no part of it can collide",
                  "give its base or a link a `body`");
            return false;
        }
        return true;
    }

    // ---------------------------------------------------------------- quotient spaces

    std::vector<Quotient> quotient_list_;

    std::uint16_t movable_in_prefix(std::size_t k) const {
        std::uint16_t n = 0;
        for (std::size_t j = 0; j < k; ++j) n = static_cast<std::uint16_t>(n + (links_[j].joint != JointKind::Fixed));
        return n;
    }

    bool quotients() {
        const std::size_t errors = sink_.count();
        for (const Deferred& d : quotients_) {
            const Tree& t = *d.tree;
            const auto items = t.children(d.stmt);
            if (items.size() < 2 || t.kind_of(items[1]) != NodeKind::Name) {
                Cursor c{&t, items, 1, d.stmt};
                (void)name(c, items[0], "the robot's name");
                continue;
            }
            if (t.text_of(items[1]) != robot_name_) continue;  // another robot's (checked above)
            visible_ = d.visible;
            Cursor c{&t, items, 2, d.stmt};
            const auto blk = block(c, items[1], "the quotient spaces");
            if (!blk || !end_of(c, "the quotients' block")) continue;
            for (const NodeId stmt : t.children(*blk)) {
                if (sink_.full()) break;
                Cursor q{&t, t.children(stmt), 0, stmt};
                if (!has_error(t, stmt)) quotient(q);
            }
        }
        if (sink_.count() != errors) return false;
        return build_levels();
    }

    void quotient(Cursor& c) {
        const Tree& t = *c.t;
        const auto nm = c.peek_kind() == NodeKind::Name ? std::optional<std::string_view>(t.text_of(c.next())) : std::nullopt;
        if (!nm) {
            error(t.span(c.peek()), "expected a quotient definition `NAME = keep N links` or `NAME = position disk R`, found " +
                                        describe_item(t, c.peek()));
            return;
        }
        const NodeId nn = c.items[0];
        if (c.peek_kind() != NodeKind::Punct || static_cast<Tok>(t.op_of(c.peek())) != Tok::Equals) {
            error(c.done() ? item_span(c, nn) : t.span(c.peek()), "expected `=` after the quotient's name",
                  "write `" + std::string(*nm) + " = keep 2 links`");
            return;
        }
        const NodeId eq = c.next();
        Quotient q;
        q.name = std::string(*nm);
        q.span = t.span(nn);
        const Kw k = c.peek_word();
        if (k == Kw::Keep) {
            const NodeId kw = c.next();
            if (c.done()) {
                error(item_span(c, kw), "expected `N links` or link names after `keep`");
                return;
            }
            if (c.peek_kind() == NodeKind::Name) {
                std::vector<NodeId> named;
                while (c.peek_kind() == NodeKind::Name) named.push_back(c.next());
                if (!end_of(c, "the kept links")) return;
                if (!keep_names(t, named, q)) return;
            } else {
                const NodeId cn = c.peek();
                const auto n = integer(c, kw, "the number of kept links", 0, static_cast<double>(max_links_));
                if (!n) return;
                if (c.peek_word() != Kw::Links) {
                    error(c.done() ? item_span(c, cn) : t.span(c.peek()), "expected `links` after the number", "write `keep 2 links`");
                    return;
                }
                c.next();
                if (!end_of(c, "`keep N links`")) return;
                if (static_cast<std::size_t>(*n) > links_.size()) {
                    error(t.span(cn), "robot " + quote(robot_name_) + " has only " + std::to_string(links_.size()) + " links");
                    return;
                }
                q.links = static_cast<std::uint16_t>(*n);
            }
            if (q.links == links_.size()) {
                error(t.span(kw), "quotient " + quote(q.name) + " keeps every link: it is the full robot " + quote(robot_name_),
                      "the robot's own name is the full space; remove this line");
                return;
            }
            if (model_.chain.base == BaseKind::Fixed && movable_in_prefix(q.links) == 0) {
                error(t.span(kw), "quotient " + quote(q.name) + " has no degree of freedom (a fixed base and no movable joint)",
                      "keep at least one link with a movable joint");
                return;
            }
        } else if (k == Kw::Position) {
            const NodeId pw = c.next();
            const Kw shape = c.peek_word();
            const BaseKind b = model_.chain.base;
            if (b == BaseKind::Fixed) {
                error(t.span(pw), "`position` needs a free base; robot " + quote(robot_name_) + " has a fixed base");
                return;
            }
            const Kw want = b == BaseKind::Planar ? Kw::Disk : Kw::Sphere;
            if (shape != want) {
                error(c.done() ? item_span(c, pw) : t.span(c.peek()),
                      std::string("expected `") + std::string(text(want)) + "` after `position`",
                      b == BaseKind::Planar ? "write `position disk 0.1` (a planar base)" : "write `position sphere 0.1` (a spatial base)");
                return;
            }
            const NodeId sw = c.next();
            const auto r = positive(c, sw, "the radius");
            if (!r || !end_of(c, "the position quotient")) return;
            q.position = true;
            q.radius = *r;
        } else {
            const std::vector<std::string_view> words = {"keep", "position"};
            error(c.done() ? item_span(c, eq) : t.span(c.peek()),
                  "expected `keep` or `position` after `=`" + (c.done() ? std::string() : ", found " + describe_item(t, c.peek())),
                  c.peek_kind() == NodeKind::Name ? did_you_mean(t.text_of(c.peek()), words) : "");
            return;
        }
        if (q.name == robot_name_) {
            error(q.span, "quotient " + quote(q.name) + " has the robot's name", "the robot's own name means the full space");
            return;
        }
        for (const Quotient& o : quotient_list_) {
            if (o.name == q.name) {
                error(q.span, "a second quotient named " + quote(q.name), "the first is at " + where(o.span));
                return;
            }
            if (o.position == q.position && (q.position || o.links == q.links)) {
                error(q.span, "quotients " + quote(o.name) + " and " + quote(q.name) + " are the same space (the same base and links)",
                      "say it once");
                return;
            }
        }
        if (quotient_list_.size() >= kMaxQuotients) {
            error(q.span, "more than " + std::to_string(kMaxQuotients) + " quotient spaces");
            return;
        }
        quotient_list_.push_back(std::move(q));
    }

    bool keep_names(const Tree& t, const std::vector<NodeId>& named, Quotient& q) {
        std::vector<std::string_view> names;
        for (const LinkDesc& l : links_) names.push_back(l.name);
        std::vector<std::size_t> index;
        for (const NodeId n : named) {
            const std::string_view s = t.text_of(n);
            const auto it = std::find(names.begin(), names.end(), s);
            if (it == names.end()) {
                std::string help = did_you_mean(s, names);
                if (help.empty() && !names.empty()) help = "the links are " + std::string(names.front()) + " .. " + std::string(names.back());
                error(t.span(n), "unknown link " + quote(s) + " in robot " + quote(robot_name_), help);
                return false;
            }
            index.push_back(static_cast<std::size_t>(it - names.begin()));
        }
        const std::string canonical =
            "removing an intermediate link is admissible only in the canonical sense (every configuration of "
            "the removed link would have to be checked), not the efficient one qsplan plans with; keep a prefix "
            "of the chain";
        for (std::size_t i = 0; i < index.size(); ++i) {
            for (std::size_t j = 0; j < i; ++j)
                if (index[j] == index[i]) {
                    error(t.span(named[i]), "link " + quote(names[index[i]]) + " is named twice");
                    return false;
                }
            if (index[i] != i) {
                // Name the first link that is missing from the prefix.
                std::size_t missing = 0;
                while (std::find(index.begin(), index.end(), missing) != index.end()) ++missing;
                const bool out_of_order = missing >= index.size();
                error(t.span(named[i]),
                      out_of_order ? "links must be kept in chain order: " + quote(names[index[i]]) + " is link " +
                                         std::to_string(index[i] + 1) + ", not link " + std::to_string(i + 1)
                                   : "keeping " + quote(names[index[i]]) + " without " + quote(names[missing]) +
                                         " removes an intermediate link",
                      canonical);
                return false;
            }
        }
        q.links = static_cast<std::uint16_t>(index.size());
        return true;
    }

    // Largest radius of a disk/sphere at the base origin that lies inside a rigid body of the
    // base among bodies [0, end), in the base frame (the base's rotation turns the ball onto
    // itself, so this covers every base orientation). Negative: no body contains the origin.
    double fit_radius(std::uint32_t end) const {
        const Chain& ch = model_.chain;
        std::size_t rigid = 0;  // frames 1..rigid are fixed to the base
        while (rigid < links_.size() && links_[rigid].joint == JointKind::Fixed) ++rigid;
        std::vector<Pose> frame(rigid + 1);
        Pose cur = ch.base_next;
        for (std::size_t j = 1; j <= rigid; ++j) {
            frame[j] = cur;
            cur = cur * links_[j - 1].next;
        }
        const Bodies& b = model_.bodies;
        double best = -1;
        for (std::uint32_t i = 0; i < end; ++i) {
            if (b.frame[i] > rigid) break;
            const Pose pose = b.frame[i] == 0 ? b.local[i] : frame[b.frame[i]] * b.local[i];
            Vec3 c = inverse(pose) * Vec3{0, 0, 0};  // the base origin in the shape's frame
            if (plane_) c.z = 0;
            double fit = -1;
            switch (b.kind[i]) {
                case ShapeKind::Sphere: fit = b.radius[i] - norm(c); break;
                case ShapeKind::Box: {
                    fit = std::min(b.half[i].x - std::abs(c.x), b.half[i].y - std::abs(c.y));
                    if (!plane_) fit = std::min(fit, b.half[i].z - std::abs(c.z));
                    break;
                }
                case ShapeKind::Capsule:
                    fit = b.radius[i] - distance_to_segment(c, {-b.half[i].x, 0, 0}, {b.half[i].x, 0, 0});
                    break;
            }
            best = std::max(best, fit);
        }
        return best;
    }

    void fill_bounds(Level& l) const {
        const Chain& ch = model_.chain;
        auto push = [&](double lo, double hi) {
            l.lower.push_back(lo);
            l.upper.push_back(hi);
        };
        switch (l.base) {
            case BaseMode::None: break;
            case BaseMode::R2: push(ch.position_lower.x, ch.position_upper.x); push(ch.position_lower.y, ch.position_upper.y); break;
            case BaseMode::SE2:
                push(ch.position_lower.x, ch.position_upper.x);
                push(ch.position_lower.y, ch.position_upper.y);
                push(-kPi, kPi);
                break;
            case BaseMode::R3:
            case BaseMode::SE3:
                push(ch.position_lower.x, ch.position_upper.x);
                push(ch.position_lower.y, ch.position_upper.y);
                push(ch.position_lower.z, ch.position_upper.z);
                if (l.base == BaseMode::SE3)
                    for (int i = 0; i < 4; ++i) push(-1, 1);
                break;
        }
        for (std::size_t j = 0; j < l.links; ++j)
            if (ch.joint_kind[j] != JointKind::Fixed) push(ch.joint_lower[j], ch.joint_upper[j]);
    }

    bool build_levels() {
        const Chain& ch = model_.chain;
        const BaseMode full_base = ch.base == BaseKind::Fixed ? BaseMode::None : ch.base == BaseKind::Planar ? BaseMode::SE2 : BaseMode::SE3;
        const auto base_dim = [](BaseMode m) -> std::uint16_t {
            switch (m) {
                case BaseMode::None: return 0;
                case BaseMode::R2: return 2;
                case BaseMode::SE2: return 3;
                case BaseMode::R3: return 3;
                case BaseMode::SE3: return 6;
            }
            return 0;
        };
        const auto base_stride = [&](BaseMode m) -> std::uint16_t { return m == BaseMode::SE3 ? 7 : base_dim(m); };
        // Body ends per prefix: bodies are sorted by frame.
        const Bodies& b = model_.bodies;
        const auto full_bodies = static_cast<std::uint32_t>(b.size());  // before position balls are appended
        const auto body_end = [&](std::size_t links) {
            std::uint32_t e = 0;
            while (e < full_bodies && b.frame[e] <= links) ++e;
            return e;
        };
        struct Pending {
            Level level;
            const Quotient* q;
        };
        std::vector<Pending> levels;
        for (const Quotient& q : quotient_list_) {
            Level l;
            l.name = q.name;
            if (q.position) {
                l.base = ch.base == BaseKind::Planar ? BaseMode::R2 : BaseMode::R3;
                l.links = 0;
            } else {
                l.base = full_base;
                l.links = q.links;
            }
            l.joint_dofs = movable_in_prefix(l.links);
            l.dimension = static_cast<std::uint16_t>(base_dim(l.base) + l.joint_dofs);
            l.stride = static_cast<std::uint16_t>(base_stride(l.base) + l.joint_dofs);
            levels.push_back({std::move(l), &q});
        }
        {
            Level l;
            l.name = robot_name_;
            l.base = full_base;
            l.links = static_cast<std::uint16_t>(links_.size());
            l.joint_dofs = movable_in_prefix(links_.size());
            l.dimension = static_cast<std::uint16_t>(base_dim(l.base) + l.joint_dofs);
            l.stride = static_cast<std::uint16_t>(base_stride(l.base) + l.joint_dofs);
            l.full = true;
            levels.push_back({std::move(l), nullptr});
        }
        std::stable_sort(levels.begin(), levels.end(), [](const Pending& x, const Pending& y) {
            if (x.level.full != y.level.full) return y.level.full;
            if (x.level.dimension != y.level.dimension) return x.level.dimension < y.level.dimension;
            return x.level.links < y.level.links;
        });
        bool ok = true;
        for (std::size_t i = 0; i + 1 < levels.size(); ++i) {
            const Level& a = levels[i].level;
            const Level& n = levels[i + 1].level;
            if (a.dimension == n.dimension) {
                const Quotient* q = levels[i].q ? levels[i].q : levels[i + 1].q;
                error(q->span, "quotients " + quote(a.name) + " and " + quote(n.name) + " have the same dimension " + std::to_string(a.dimension),
                      n.full ? "the links it removes have only fixed joints; a quotient must remove a degree of freedom"
                             : "the links between them have only fixed joints; keep one of the two");
                ok = false;
            }
        }
        if (!ok) return false;
        // Bodies: keep-levels use a prefix; position levels get their own ball appended.
        for (Pending& p : levels) {
            Level& l = p.level;
            if (l.base == BaseMode::R2 || l.base == BaseMode::R3) {
                const Quotient& q = *p.q;
                for (const Pending& other : levels) {
                    if (&other == &p || other.level.base == BaseMode::R2 || other.level.base == BaseMode::R3) continue;
                    const double fit = fit_radius(body_end(other.level.links));
                    if (q.radius > fit) {
                        const char* ball = plane_ ? "disk" : "sphere";
                        error(q.span, "`" + q.name + " = position " + ball + " " + fmt(q.radius) + "` is not a simplification of " +
                                          quote(other.level.name) + ": the " + ball + " at the base origin does not fit inside a body of the base",
                              fit > 0 ? "a collision of the smaller robot must imply one of the larger (admissible nesting); a " +
                                            std::string(ball) + " of radius at most " + fmt(fit) + " fits"
                                      : "a collision of the smaller robot must imply one of the larger (admissible nesting); "
                                        "no body of the base contains the base origin: give the base a `body` around its origin");
                        ok = false;
                        break;
                    }
                }
                Bodies& bb = model_.bodies;
                l.body_begin = static_cast<std::uint32_t>(bb.size());
                bb.frame.push_back(0);
                bb.kind.push_back(ShapeKind::Sphere);
                bb.local.push_back({});
                bb.half.push_back({});
                bb.radius.push_back(q.radius);
                bb.name.push_back(q.name + (plane_ ? ".disk" : ".sphere"));
                l.body_end = l.body_begin + 1;
            } else {
                l.body_begin = 0;
                l.body_end = body_end(l.links);
            }
            fill_bounds(l);
        }
        if (!ok) return false;
        // Self pairs ordered by their later body, so that each keep-level's pairs are a prefix.
        // Adjacency counts only frames that carry bodies: two links joined through bodiless
        // links (stacked joints, as in a spherical wrist) meet at their common joint by
        // construction, so checking them would put every configuration in collision.
        std::vector<int> bodied_rank(ch.links() + 1, -1);
        int bodied = 0;
        for (std::uint32_t i = 0; i < full_bodies; ++i)
            if (bodied_rank[b.frame[i]] < 0) bodied_rank[b.frame[i]] = bodied++;
        SelfPairs& sp = model_.self_pairs;
        if (ch.self_collision)
            for (std::uint32_t j = 0; j < full_bodies; ++j)
                for (std::uint32_t i = 0; i < j; ++i)
                    if (bodied_rank[b.frame[j]] > bodied_rank[b.frame[i]] + 1) {
                        sp.a.push_back(i);
                        sp.b.push_back(j);
                    }
        for (Pending& p : levels) {
            Level& l = p.level;
            if (l.base == BaseMode::R2 || l.base == BaseMode::R3) continue;
            l.pair_begin = 0;
            l.pair_end = static_cast<std::uint32_t>(std::lower_bound(sp.b.begin(), sp.b.end(), l.body_end) - sp.b.begin());
        }
        for (Pending& p : levels) model_.levels.push_back(std::move(p.level));
        model_.robot_name = robot_name_;
        return true;
    }

    // ---------------------------------------------------------------- the problem

    bool configuration(Cursor& c, NodeId word, std::vector<double>& out) {
        const Tree& t = *c.t;
        const Chain& ch = model_.chain;
        const Level& full = model_.full_level();
        std::vector<std::string> names;
        if (ch.base == BaseKind::Planar) names = {"x", "y", "theta"};
        if (ch.base == BaseKind::Spatial) names = {"x", "y", "z", "roll", "pitch", "yaw"};
        for (std::size_t j = 0; j < ch.links(); ++j)
            if (ch.joint_kind[j] != JointKind::Fixed) names.push_back(ch.link_name[j]);
        const NodeId vn = c.peek();
        std::vector<Span> spans;
        const auto v = values(c, word, "a configuration", 0, &spans);
        if (!v) return false;
        const std::string what(t.text_of(word));
        if (v->size() != names.size()) {
            std::string list;
            for (std::size_t i = 0; i < names.size(); ++i) list += (i ? ", " : "") + names[i];
            error(t.span(vn), what + " has " + std::to_string(v->size()) + " values; robot " + quote(robot_name_) + " needs " +
                                  std::to_string(names.size()),
                  "the order is (" + list + ")" + (ch.links() > full.joint_dofs ? "; fixed joints take no value" : ""));
            return false;
        }
        const std::size_t nb = ch.base == BaseKind::Planar ? 3 : ch.base == BaseKind::Spatial ? 6 : 0;
        const double plo[] = {ch.position_lower.x, ch.position_lower.y, ch.position_lower.z};
        const double phi[] = {ch.position_upper.x, ch.position_upper.y, ch.position_upper.z};
        const std::size_t npos = ch.base == BaseKind::Planar ? 2 : ch.base == BaseKind::Spatial ? 3 : 0;
        auto outside = [&](std::size_t i, double lo, double hi, const char* kind) {
            const double x = (*v)[i];
            if (x >= lo - 1e-9 && x <= hi + 1e-9) return false;
            error(spans[i], what + " is outside the " + kind + ": " + names[i] + " = " + fmt(x) + " is not in [" + fmt(lo) + ", " + fmt(hi) + "]",
                  std::string(kind) == "bounds" ? "the base's bounds default to the world's" : "");
            return true;
        };
        for (std::size_t i = 0; i < npos; ++i)
            if (outside(i, plo[i], phi[i], "bounds")) return false;
        out.clear();
        if (ch.base == BaseKind::Planar) {
            out = {(*v)[0], (*v)[1], std::remainder((*v)[2], 2 * kPi)};
        } else if (ch.base == BaseKind::Spatial) {
            const Quat q = quat_from_rpy((*v)[3], (*v)[4], (*v)[5]);
            out = {(*v)[0], (*v)[1], (*v)[2], q.x, q.y, q.z, q.w};
        }
        std::size_t i = nb;
        for (std::size_t j = 0; j < ch.links(); ++j) {
            if (ch.joint_kind[j] == JointKind::Fixed) continue;
            double x = (*v)[i];
            if (ch.joint_kind[j] == JointKind::Continuous) x = std::remainder(x, 2 * kPi);
            else if (outside(i, ch.joint_lower[j], ch.joint_upper[j], "joint limits")) return false;
            else x = std::clamp(x, ch.joint_lower[j], ch.joint_upper[j]);
            out.push_back(x);
            ++i;
        }
        return true;
    }

    void problem(const Deferred& d) {
        const Tree& t = *d.tree;
        visible_ = d.visible;
        Cursor c{&t, t.children(d.stmt), 1, d.stmt};
        const auto blk = block(c, c.items[0], "the problem");
        if (!blk || !end_of(c, "the problem's block")) return;
        Problem& pr = model_.problem;
        Settings& s = pr.settings;
        bool have_start = false, have_goal = false;
        Span goal_span;
        std::vector<Kw> seen;
        std::vector<std::string_view> level_names;
        for (const Level& l : model_.levels) level_names.push_back(l.name);
        const std::vector<Kw> allowed = {Kw::Robot, Kw::Start, Kw::Goal, Kw::Sequence, Kw::Range, Kw::GoalBias,
                                         Kw::Resolution, Kw::Time, Kw::Iterations, Kw::Seed, Kw::Simplify};
        const bool intact = clauses(t, *blk, "the problem", allowed, [&](Cursor& p, NodeId w) {
            const Kw k = t.word(w);
            if (k != Kw::Sequence) {
                if (std::find(seen.begin(), seen.end(), k) != seen.end()) {
                    error(t.span(w), quote(text(k)) + " is given twice in the problem");
                    return false;
                }
                seen.push_back(k);
            }
            switch (k) {
                case Kw::Robot:
                    if (p.peek_kind() == NodeKind::Name) {
                        p.next();  // chosen earlier
                        return true;
                    }
                    return name(p, w, "a robot name").has_value();
                case Kw::Start:
                    have_start = configuration(p, w, pr.start);
                    start_at_ = {t.span(w).file, t.span(w).begin, t.span(p.items[p.i - 1]).end};
                    return have_start;
                case Kw::Goal:
                    goal_span = p.done() ? item_span(p, w) : t.span(p.peek());
                    have_goal = configuration(p, w, pr.goal);
                    goal_at_ = {t.span(w).file, t.span(w).begin, t.span(p.items[p.i - 1]).end};
                    return have_goal;
                case Kw::Sequence: return sequence(p, w, level_names);
                case Kw::Range: {
                    const auto v = positive(p, w, "the range", true);
                    if (v) s.range = *v;
                    return v.has_value();
                }
                case Kw::GoalBias: {
                    const NodeId n = p.peek();
                    const auto v = number(p, w, "the goal bias");
                    if (!v) return false;
                    if (*v < 0 || *v > 1) {
                        error(t.span(n), "the goal bias is a probability from 0 to 1, found " + fmt(*v));
                        return false;
                    }
                    s.goal_bias = *v;
                    return true;
                }
                case Kw::Resolution: {
                    const NodeId n = p.peek();
                    const auto v = number(p, w, "the resolution");
                    if (!v) return false;
                    if (*v <= 0 || *v > 1) {
                        error(t.span(n), "the resolution is a fraction of the level's extent, above 0 and at most 1, found " + fmt(*v),
                              "OMPL's default is 0.01");
                        return false;
                    }
                    s.resolution = *v;
                    return true;
                }
                case Kw::Time: {
                    const auto v = positive(p, w, "the time limit");
                    if (!v) return false;
                    double scale = 1;
                    if (p.peek_word() == Kw::Ms) scale = 1e-3;
                    if (p.peek_word() == Kw::Ms || p.peek_word() == Kw::S) p.next();
                    s.time_limit = *v * scale;
                    return true;
                }
                case Kw::Iterations: {
                    const auto v = integer(p, w, "the iteration limit", 0, kMaxInteger);
                    if (v) s.iteration_limit = static_cast<std::uint64_t>(*v);
                    return v.has_value();
                }
                case Kw::Seed: {
                    const auto v = integer(p, w, "the seed", 0, kMaxInteger);
                    if (v) s.seed = static_cast<std::uint64_t>(*v);
                    return v.has_value();
                }
                default: {
                    const Kw v = p.peek_word();
                    if (v != Kw::On && v != Kw::Off) {
                        error(p.done() ? item_span(p, w) : t.span(p.peek()), "expected `on` or `off` after `simplify`");
                        return false;
                    }
                    p.next();
                    s.simplify = v == Kw::On;
                    return true;
                }
            }
        });
        if (!intact) return;
        if (have_start && have_goal && pr.start == pr.goal)
            error(goal_span, "the goal equals the start: there is nothing to plan");
        if (!have_start && std::find(seen.begin(), seen.end(), Kw::Start) == seen.end())
            error(t.span(c.items[0]), "the problem has no `start`");
        if (!have_goal && std::find(seen.begin(), seen.end(), Kw::Goal) == seen.end())
            error(t.span(c.items[0]), "the problem has no `goal`");
        if (pr.sequences.empty()) {
            Sequence q;
            q.levels = {static_cast<std::uint16_t>(model_.levels.size() - 1)};
            q.name = "QRRT_(" + std::to_string(model_.full_level().dimension) + ")";
            pr.sequences.push_back(std::move(q));
        }
    }

    bool sequence(Cursor& c, NodeId word, const std::vector<std::string_view>& level_names) {
        const Tree& t = *c.t;
        Sequence q;
        const auto items = c.items;
        // `sequence NAME = L...` or `sequence L...`
        if (c.i + 1 < items.size() && t.kind_of(items[c.i + 1]) == NodeKind::Punct &&
            static_cast<Tok>(t.op_of(items[c.i + 1])) == Tok::Equals) {
            const auto nm = name(c, word, "a sequence name");
            if (!nm) return false;
            q.name = std::string(*nm);
            c.next();
        }
        if (c.done()) {
            error(item_span(c, c.items[c.i - 1]), "expected the sequence's levels, ending with " + quote(robot_name_));
            return false;
        }
        std::vector<NodeId> nodes;
        while (!c.done()) {
            const NodeId n = c.peek();
            if (t.kind_of(n) != NodeKind::Name) {
                error(t.span(n), "expected a level name, found " + describe_item(t, n),
                      "the levels are " + [&] {
                          std::string s;
                          for (std::size_t i = 0; i < level_names.size(); ++i) s += (i ? " " : "") + std::string(level_names[i]);
                          return s;
                      }());
                return false;
            }
            c.next();
            const std::string_view s = t.text_of(n);
            const auto it = std::find(level_names.begin(), level_names.end(), s);
            if (it == level_names.end()) {
                error(t.span(n), "unknown level " + quote(s), did_you_mean(s, level_names));
                return false;
            }
            const auto li = static_cast<std::uint16_t>(it - level_names.begin());
            if (!q.levels.empty() && li <= q.levels.back()) {
                const Level& prev = model_.levels[q.levels.back()];
                const Level& cur = model_.levels[li];
                error(t.span(n), li == q.levels.back() ? "level " + quote(s) + " is listed twice"
                                                        : quote(s) + " (dimension " + std::to_string(cur.dimension) + ") cannot follow " +
                                                              quote(prev.name) + " (dimension " + std::to_string(prev.dimension) + ")",
                      "a sequence lists simplifications from the smallest up, each nested in the next");
                return false;
            }
            q.levels.push_back(li);
            nodes.push_back(n);
        }
        if (q.levels.back() + 1u != model_.levels.size()) {
            error(t.span(nodes.back()), "a sequence must end with the full robot " + quote(robot_name_),
                  "append `" + robot_name_ + "`");
            return false;
        }
        if (q.name.empty()) {
            q.name = "QRRT_(";
            for (std::size_t i = 0; i < q.levels.size(); ++i)
                q.name += (i ? "," : "") + std::to_string(model_.levels[q.levels[i]].dimension);
            q.name += ")";
        }
        for (const Sequence& o : model_.problem.sequences)
            if (o.name == q.name) {
                error(t.span(word), "a second sequence named " + quote(q.name),
                      o.levels == q.levels ? "it lists the same levels; say it once" : "name it: `sequence NAME = ...`");
                return false;
            }
        model_.problem.sequences.push_back(std::move(q));
        return true;
    }
};

}  // namespace

Loader disk_loader() {
    return [](const std::string& path) -> Expected<std::string, std::string> {
        std::error_code ec;
        if (!std::filesystem::is_regular_file(path, ec)) return fail<std::string>(std::filesystem::exists(path, ec) ? "not a regular file" : "no such file");
        const auto size = std::filesystem::file_size(path, ec);
        if (ec) return fail<std::string>("cannot read it");
        if (size > kMaxFileBytes) return fail<std::string>("larger than 16 MiB");
        std::ifstream in(path, std::ios::binary);
        if (!in) return fail<std::string>("cannot open it");
        std::string text(static_cast<std::size_t>(size), '\0');
        in.read(text.data(), static_cast<std::streamsize>(size));
        if (!in) return fail<std::string>("cannot read it");
        return text;
    };
}

Expected<Model, Diagnostics> compile(std::string_view path, std::string_view text, const CompileOptions& options,
                                     const Loader& loader, const Limits& limits) {
    Checker checker(options, loader, limits);
    return checker.run(path, text);
}

}  // namespace qs::dsl
