#pragma once
// The names of the planner settings' values as `.qs` files and the command line spell them.
// Header-only: the front end (and its fuzz build, which links no engine code) parses them.
#include <optional>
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

}  // namespace qs
