#pragma once
// Reading the path back from a result file written by `qsplan FILE.qs --out PATH.json`.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/expected.hpp"
#include "engine/core/model.hpp"

namespace qs::cli {

// The "path" of a result file as full-space configurations back to back (the full level's stride
// each). The error names the file and says what is wrong (unreadable, not JSON, no path, a
// configuration of the wrong length or with non-finite values).
[[nodiscard]] Expected<std::vector<double>, std::string> load_path_json(const std::string& file, const Model& model);

// The levels of the sequence a result file was planned with (its "sequence" "levels" names),
// as indices into model.levels, smallest first; a file without them gets the model's default
// sequence. The error names the file and a level the model does not have.
[[nodiscard]] Expected<std::vector<std::uint16_t>, std::string> load_sequence_json(const std::string& file,
                                                                                   const Model& model);

}  // namespace qs::cli
