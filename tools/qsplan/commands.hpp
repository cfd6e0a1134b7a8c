#pragma once
// The qsplan command's subcommands. Each takes the arguments after its name and returns the
// process exit status: 0 success, 1 not solved / verification failed, 2 bad input,
// 130 interrupted.
#include <span>
#include <string_view>

namespace qs::cli {

using Args = std::span<const std::string_view>;

int check(Args args);   // qsplan check FILE.qs
int plan(Args args);    // qsplan FILE.qs [--out PATH.json] ...
int verify(Args args);  // qsplan verify FILE.qs PATH.json
int render(Args args);  // qsplan render FILE.qs [--path PATH.json] -o scene.svg | scene.html
int bench(Args args);   // qsplan bench FILE.qs ...

}  // namespace qs::cli
