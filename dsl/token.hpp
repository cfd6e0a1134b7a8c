#pragma once
// Tokens: the lexer's output, one structure of arrays. Every token keeps its byte span so that
// each later stage can point a diagnostic at the exact text.
#include <array>
#include <cstdint>
#include <memory>
#include <new>
#include <utility>
#include <string_view>
#include <vector>

#include "dsl/source.hpp"

namespace qs::dsl {

enum class Tok : std::uint8_t {
    Eof, Newline, Ident, Keyword, Number, String,
    LParen, RParen, LBrace, RBrace, Comma, Semi, Plus, Minus, Star, Slash, Equals, DotDot,
    Error,  // already reported by the lexer
};

// Reserved words, sorted so that the enum value is the index found by binary search.
enum class Kw : std::uint8_t {
    At,
    Base,
    Body,
    Bounds,
    Box,
    Capsule,
    Clearance,
    Continuous,
    Deg,
    Disk,
    Extend,
    FiberBase,
    Fixed,
    For,
    From,
    Goal,
    GoalBias,
    In,
    Include,
    Iterations,
    Joint,
    Keep,
    Let,
    Link,
    Links,
    Motion,
    Ms,
    Next,
    Off,
    On,
    Pi,
    Planar,
    Plane,
    Position,
    Problem,
    Quotients,
    Rad,
    Radius,
    Range,
    Repeat,
    Resolution,
    Rest,
    Restart,
    Revolute,
    Robot,
    Rot,
    Rpy,
    S,
    Seed,
    SelfCollision,
    Sequence,
    Simplify,
    Size,
    Space,
    Spatial,
    Sphere,
    Start,
    Time,
    To,
    World,
    None,
};

inline constexpr std::array<std::string_view, static_cast<std::size_t>(Kw::None)> kKeywords = {
    "at",
    "base",
    "body",
    "bounds",
    "box",
    "capsule",
    "clearance",
    "continuous",
    "deg",
    "disk",
    "extend",
    "fiber_base",
    "fixed",
    "for",
    "from",
    "goal",
    "goal_bias",
    "in",
    "include",
    "iterations",
    "joint",
    "keep",
    "let",
    "link",
    "links",
    "motion",
    "ms",
    "next",
    "off",
    "on",
    "pi",
    "planar",
    "plane",
    "position",
    "problem",
    "quotients",
    "rad",
    "radius",
    "range",
    "repeat",
    "resolution",
    "rest",
    "restart",
    "revolute",
    "robot",
    "rot",
    "rpy",
    "s",
    "seed",
    "self_collision",
    "sequence",
    "simplify",
    "size",
    "space",
    "spatial",
    "sphere",
    "start",
    "time",
    "to",
    "world",
};

[[nodiscard]] Kw keyword(std::string_view word);
[[nodiscard]] inline std::string_view text(Kw k) { return kKeywords[static_cast<std::size_t>(k)]; }
[[nodiscard]] std::string_view describe(Tok t);  // "`)`", "end of line", ...

// Leaves elements uninitialised on resize: the lexer sizes its arrays first and then writes
// every element it keeps.
template <class T>
struct UninitAllocator : std::allocator<T> {
    template <class U>
    struct rebind {
        using other = UninitAllocator<U>;
    };
    UninitAllocator() = default;
    template <class U>
    UninitAllocator(const UninitAllocator<U>&) noexcept {}
    template <class U>
    void construct(U* p) noexcept {
        ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... A>
    void construct(U* p, A&&... a) {
        ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
    }
};

struct Tokens {
    std::vector<Tok, UninitAllocator<Tok>> kind;
    std::vector<Kw, UninitAllocator<Kw>> kw;  // Kw::None unless kind == Keyword
    std::vector<std::uint32_t, UninitAllocator<std::uint32_t>> begin, end;

    [[nodiscard]] std::size_t size() const { return kind.size(); }
};

// Lexes one file; the result always ends with Eof. Bad characters and numbers become Error
// tokens with a diagnostic.
[[nodiscard]] Tokens lex(std::string_view text, std::uint32_t file, DiagSink& sink);

}  // namespace qs::dsl
