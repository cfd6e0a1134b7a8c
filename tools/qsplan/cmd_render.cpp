// Placeholder until the render subcommand lands; replaced by its implementation in this same series.
#include <cstdio>

#include "tools/qsplan/commands.hpp"

namespace qs::cli {

int render(Args) {
    std::fputs("qsplan: 'render' is not built yet\n", stderr);
    return 2;
}

}  // namespace qs::cli
