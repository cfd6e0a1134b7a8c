#pragma once
// Running the qsplan binary as a user does, for the command-line tests: a scratch directory per
// test process, a command's exit status and output, files written and read there.
#include <string>

#include <nlohmann/json.hpp>

namespace qs::test {

// The process's scratch directory (created once, under the system's temporary directory).
[[nodiscard]] const std::string& scratch();

struct Run {
    int status = -1;   // the exit status; -1 if killed by a signal
    std::string out;   // stdout and stderr
};

// `binary args` through the shell, its output captured.
[[nodiscard]] Run run(const std::string& binary, const std::string& args);

// Writes `text` to scratch()/name; returns the path.
std::string write(const std::string& name, const std::string& text);

[[nodiscard]] std::string read_text(const std::string& path);
[[nodiscard]] nlohmann::json read_json(const std::string& path);

}  // namespace qs::test
