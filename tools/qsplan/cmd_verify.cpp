// Placeholder until the verify subcommand lands; replaced by its implementation in this same series.
#include <cstdio>

#include "tools/qsplan/commands.hpp"

namespace qs::cli {

int verify(Args) {
    std::fputs("qsplan: 'verify' is not built yet\n", stderr);
    return 2;
}

}  // namespace qs::cli
