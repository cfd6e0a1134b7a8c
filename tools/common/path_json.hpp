#pragma once
// Reading the path back from a result file written by `qsplan FILE.qs --out PATH.json`.
#include <string>
#include <vector>

#include "engine/core/expected.hpp"
#include "engine/core/model.hpp"

namespace qs::cli {

// The "path" of a result file as full-space configurations back to back (the full level's stride
// each). The error names the file and says what is wrong (unreadable, not JSON, no path, a
// configuration of the wrong length or with non-finite values).
[[nodiscard]] Expected<std::vector<double>, std::string> load_path_json(const std::string& file, const Model& model);

}  // namespace qs::cli
