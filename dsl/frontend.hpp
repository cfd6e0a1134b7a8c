#pragma once
// The .qs front end's public API: text in, a checked flat Model (engine/core/model.hpp) or a list of
// diagnostics out. Nothing here throws; every failure of the input is a Diagnostic.
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/expected.hpp"
#include "engine/core/model.hpp"

namespace qs {

// `--set NAME=VALUE`: replaces the value of a top-level `let NAME` before anything uses it.
struct Override {
    std::string name;
    double value = 0;
};

// One error or warning. `line` and `column` are 1-based (columns count bytes); `length` is the
// span's width on that line (at least 1). `help` may be empty. `line_text` is the source line
// without its '\n'.
struct Diagnostic {
    std::string file;
    int line = 0, column = 0, length = 0;
    std::string message, help, line_text;
    bool warning = false;  // a warning: the file compiles, but likely does not say what was meant
};
using Diagnostics = std::vector<Diagnostic>;

struct CompileOptions {
    std::vector<Override> overrides;
    // When set, receives the warnings of a compile that succeeds (replacing its contents).
    Diagnostics* warnings = nullptr;
};

[[nodiscard]] Expected<Model, Diagnostics> compile_file(const std::string& path,
                                                        const CompileOptions& options = {});
// `path` names the text in diagnostics; includes resolve relative to its directory.
[[nodiscard]] Expected<Model, Diagnostics> compile_source(std::string_view path,
                                                          std::string_view text,
                                                          const CompileOptions& options = {});

// "file:line:col: error: msg\n  the line\n  ^^^ caret under the span\n  help: ...\n" per diagnostic
// ("warning:" for a warning).
[[nodiscard]] std::string render(const Diagnostics& diagnostics);

// Parses "NAME=VALUE" (VALUE a finite number, e.g. "alpha=0.12"); the error says what is wrong.
[[nodiscard]] Expected<Override, std::string> parse_override(std::string_view text);

}  // namespace qs
