// Placeholder until the plan subcommand lands; replaced by its implementation in this same series.
#include <cstdio>

#include "tools/qsplan/commands.hpp"

namespace qs::cli {

int plan(Args) {
    std::fputs("qsplan: 'plan' is not built yet\n", stderr);
    return 2;
}

}  // namespace qs::cli
