#pragma once
// The checker's entry point with its file loader made explicit, so that tests and the fuzzer can
// serve includes from memory (or refuse them) instead of touching the disk.
#include <functional>
#include <string>

#include "dsl/frontend.hpp"

namespace qs::dsl {

// Returns the file's text, or a short reason it could not be read ("no such file").
using Loader = std::function<Expected<std::string, std::string>(const std::string& path)>;

[[nodiscard]] Loader disk_loader();

// The documented limits; the fuzz target lowers the counts so that each input stays fast.
struct Limits {
    std::size_t links = 4096;
    std::size_t obstacles = 1'000'000;  // also bounds the loops' total iterations
};

[[nodiscard]] Expected<Model, Diagnostics> compile(std::string_view path, std::string_view text,
                                                   const CompileOptions& options, const Loader& loader,
                                                   const Limits& limits = {});

}  // namespace qs::dsl
