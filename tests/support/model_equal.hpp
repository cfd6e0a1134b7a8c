#pragma once
// Field-by-field equality of two compiled models (doubles bitwise), for the printer round trip:
// print, parse and compile must give the model the original text gave.
#include <string>

#include "engine/core/model.hpp"

namespace qs::gen {

// Empty when equal (source paths and statement locations aside); else the first field that differs.
[[nodiscard]] std::string model_difference(const Model& a, const Model& b);

}  // namespace qs::gen
