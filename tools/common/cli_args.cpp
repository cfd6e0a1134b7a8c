#include "tools/common/cli_args.hpp"

#include <cstdio>

namespace qs::cmdline {

std::vector<std::string_view> arguments(int argc, char** argv) {
    std::vector<std::string_view> out;
    for (int i = 1; i < argc; ++i) out.emplace_back(argv[i]);
    return out;
}

int usage_error(std::string_view prefix, std::string_view message, std::string_view usage) {
    std::fprintf(stderr, "%.*s: %.*s\n%.*s", static_cast<int>(prefix.size()), prefix.data(), static_cast<int>(message.size()),
                 message.data(), static_cast<int>(usage.size()), usage.data());
    return 2;
}

}  // namespace qs::cmdline
