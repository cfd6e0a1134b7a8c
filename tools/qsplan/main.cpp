#include <cstdio>
#include <string_view>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <vector>

#include "tools/qsplan/commands.hpp"

namespace {

constexpr const char* kUsage =
    "usage: qsplan FILE.qs [--out PATH.json] [--trees TREES.json [--trees-max N]] [--seed N] [--time SECONDS]\n"
    "                      [--iterations N] [--sequence NAME|auto]\n"
    "                      [--checker native|fcl] [--fiber-base vertex|edge] [--extend whole|partial]\n"
    "                      [--no-simplify] [--set NAME=VALUE] [--restart none|luby:UNIT] [--threads N]\n"
    "                      [--range-scope level|full] [--resolution-scope level|full]\n"
    "       qsplan check FILE.qs [--set NAME=VALUE]\n"
    "       qsplan verify FILE.qs PATH.json\n"
    "       qsplan render FILE.qs [--path PATH.json] [--trees TREES.json] -o SCENE.svg|SCENE.html\n"
    "       qsplan bench FILE.qs [options]   (qsplan bench --help)\n";

}  // namespace

int main(int argc, char** argv) {
#if defined(__GLIBC__)
    // The trees and the nearest index grow by doubling their arrays. glibc serves big blocks with
    // mmap, but once such a block is freed it raises its mmap threshold to that block's size, so
    // every later, bigger generation of an array comes from the heap, and the generations it
    // replaced stay resident: peak memory grew by ~149 bytes per R^8 node instead of ~123
    // (BENCHMARKS.md, memory per node). A fixed threshold keeps big arrays mmapped and returns
    // each replaced one to the system.
    mallopt(M_MMAP_THRESHOLD, 128 * 1024);
#endif
    std::vector<std::string_view> args(argv + 1, argv + argc);
    if (args.empty() || args[0] == "--help" || args[0] == "-h") {
        std::fputs(kUsage, args.empty() ? stderr : stdout);
        return args.empty() ? 2 : 0;
    }
    const std::string_view sub = args[0];
    const qs::cli::Args rest(args.data() + 1, args.size() - 1);
    if (sub == "check") return qs::cli::check(rest);
    if (sub == "verify") return qs::cli::verify(rest);
    if (sub == "render") return qs::cli::render(rest);
    if (sub == "bench") return qs::cli::bench(rest);
    return qs::cli::plan(args);
}
