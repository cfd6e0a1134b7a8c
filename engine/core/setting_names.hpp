#pragma once
// The names of the planner settings' values as `.qs` files and the command line spell them.
// Header-only: the front end (and its fuzz build, which links no engine code) parses them.
#include <charconv>
#include <optional>
#include <string>
#include <string_view>

#include "engine/core/model.hpp"

namespace qs {

[[nodiscard]] inline const char* to_string(FiberBase base) { return base == FiberBase::Edge ? "edge" : "vertex"; }
// "vertex" or "edge"; nullopt otherwise.
[[nodiscard]] inline std::optional<FiberBase> parse_fiber_base(std::string_view text) {
    if (text == "vertex") return FiberBase::Vertex;
    if (text == "edge") return FiberBase::Edge;
    return std::nullopt;
}

[[nodiscard]] inline const char* to_string(Extend extend) { return extend == Extend::Partial ? "partial" : "whole"; }
// "whole" or "partial"; nullopt otherwise.
[[nodiscard]] inline std::optional<Extend> parse_extend(std::string_view text) {
    if (text == "whole") return Extend::Whole;
    if (text == "partial") return Extend::Partial;
    return std::nullopt;
}

[[nodiscard]] inline const char* to_string(Motion motion) { return motion == Motion::Resolution ? "resolution" : "certified"; }
// "certified" or "resolution"; nullopt otherwise.
[[nodiscard]] inline std::optional<Motion> parse_motion(std::string_view text) {
    if (text == "certified") return Motion::Certified;
    if (text == "resolution") return Motion::Resolution;
    return std::nullopt;
}

[[nodiscard]] inline const char* to_string(Scope scope) { return scope == Scope::Full ? "full" : "level"; }
// "level" or "full"; nullopt otherwise.
[[nodiscard]] inline std::optional<Scope> parse_scope(std::string_view text) {
    if (text == "level") return Scope::Level;
    if (text == "full") return Scope::Full;
    return std::nullopt;
}

// The command line's restart policy: "none", or "luby:UNIT" with UNIT a positive iteration count.
struct RestartSpec {
    RestartKind kind = RestartKind::None;
    std::uint64_t unit = 0;
};
[[nodiscard]] inline std::optional<RestartSpec> parse_restart(std::string_view text) {
    if (text == "none") return RestartSpec{RestartKind::None, 0};
    constexpr std::string_view luby = "luby:";
    if (text.substr(0, luby.size()) != luby) return std::nullopt;
    const std::string_view n = text.substr(luby.size());
    std::uint64_t unit = 0;
    const auto [p, ec] = std::from_chars(n.data(), n.data() + n.size(), unit);
    if (n.empty() || ec != std::errc() || p != n.data() + n.size() || unit == 0) return std::nullopt;
    return RestartSpec{RestartKind::Luby, unit};
}
// "none", "luby UNIT" (as the file spells it) or "" when unset.
[[nodiscard]] inline std::string restart_text(RestartKind kind, std::uint64_t unit) {
    if (kind == RestartKind::Luby) return "luby " + std::to_string(unit);
    return kind == RestartKind::None ? "none" : "";
}

}  // namespace qs
