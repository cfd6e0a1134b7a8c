// Placeholder until the bench subcommand lands; replaced by its implementation in this same series.
#include <cstdio>

#include "tools/qsplan/commands.hpp"

namespace qs::cli {

int bench(Args) {
    std::fputs("qsplan: 'bench' is not built yet\n", stderr);
    return 2;
}

}  // namespace qs::cli
