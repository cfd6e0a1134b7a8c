// Placeholder until the check subcommand lands; replaced by its implementation in this same series.
#include <cstdio>

#include "tools/qsplan/commands.hpp"

namespace qs::cli {

int check(Args) {
    std::fputs("qsplan: 'check' is not built yet\n", stderr);
    return 2;
}

}  // namespace qs::cli
