#pragma once
// Reading a JSON file the tools wrote (a result, a trees file), with the file named in the error.
#include <string>

#include <nlohmann/json.hpp>

#include "engine/core/expected.hpp"

namespace qs::cli {

// The parsed document; the error is "FILE: cannot read the file" or "FILE: not valid JSON".
[[nodiscard]] Expected<nlohmann::json, std::string> read_json_file(const std::string& file);

}  // namespace qs::cli
