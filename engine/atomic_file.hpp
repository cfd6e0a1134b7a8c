#pragma once
// Whole-or-nothing file output: the text goes to PATH.tmp.<pid>, is flushed to disk, then
// renamed over PATH, so a reader sees the old file or the complete new one, never a part.
#include <string>
#include <string_view>

#include "engine/expected.hpp"

namespace qs {

struct Unit {};

// The error says what failed ("cannot write out.json: No space left on device").
[[nodiscard]] Expected<Unit, std::string> write_file_atomically(const std::string& path, std::string_view contents);

}  // namespace qs
