#pragma once
// Whole-or-nothing file output: the text goes to a temporary file beside PATH, is flushed to disk,
// then renamed over PATH, so a reader sees the old file or the complete new one, never a part.
// A character device or a FIFO at PATH (/dev/null, /dev/stdout, a pipe) has nothing to replace:
// the text is written straight into it. A directory or any other kind of file is refused.
#include <string>
#include <string_view>

#include "engine/core/expected.hpp"

namespace qs {

// The error names PATH, never the temporary file ("cannot write out.json: No space left on device").
[[nodiscard]] Expected<void, std::string> write_file_atomically(const std::string& path, std::string_view contents);

}  // namespace qs
