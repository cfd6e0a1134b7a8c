// qsplan render FILE.qs [--path PATH.json] [--trees TREES.json] [--set NAME=VALUE]...
//               -o SCENE.svg | SCENE.html
//
// An output ending in .html gets the interactive 3D viewer (render_html.hpp); any other the SVG
// picture (render_svg.hpp). Both draw the path of a result file and the trees of a trees file
// (tools/common/trees_json.hpp); a bad file is exit 2 with its name and what is wrong.
#include <cstdio>
#include <string>
#include <vector>

#include "dsl/frontend.hpp"
#include "tools/common/atomic_file.hpp"
#include "tools/common/path_json.hpp"
#include "tools/common/trees_json.hpp"
#include "tools/qsplan/commands.hpp"
#include "tools/qsplan/render_html.hpp"
#include "tools/qsplan/render_svg.hpp"

namespace qs::cli {

namespace {

// Whole or untouched (tools/common/atomic_file.hpp), for both kinds of picture.
int write_output(const std::string& file, const std::string& text) {
    auto written = write_file_atomically(file, text);
    if (!written) {
        std::fprintf(stderr, "qsplan render: %s\n", written.error().c_str());
        return 2;
    }
    std::printf("wrote %s\n", file.c_str());
    return 0;
}

// Takes a loaded file's contents, or prints its error (the caller exits 2).
template <class T>
bool take(Expected<T, std::string> loaded, T& into) {
    if (!loaded) {
        std::fprintf(stderr, "qsplan render: %s\n", loaded.error().c_str());
        return false;
    }
    into = std::move(*loaded);
    return true;
}

int usage(const char* why) {
    std::fprintf(stderr, "qsplan render: %s\nusage: qsplan render FILE.qs [--path PATH.json] [--trees TREES.json] [--set NAME=VALUE] "
                 "-o SCENE.svg|SCENE.html\n",
                 why);
    return 2;
}

}  // namespace

int render(Args args) {
    std::string file, path_file, trees_file, out_file;
    CompileOptions options;
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string_view a = args[i];
        const bool has_value = i + 1 < args.size();
        if ((a == "-o" || a == "--out") && has_value) {
            out_file = args[++i];
        } else if (a == "--path" && has_value) {
            path_file = args[++i];
        } else if (a == "--trees" && has_value) {
            trees_file = args[++i];
        } else if (a == "--set" && has_value) {
            auto o = parse_override(args[++i]);
            if (!o) return usage(o.error().c_str());
            options.overrides.push_back(*o);
        } else if (!a.empty() && a[0] == '-') {
            return usage(("unknown or incomplete option `" + std::string(a) + "`").c_str());
        } else if (file.empty()) {
            file = a;
        } else {
            return usage(("unexpected argument `" + std::string(a) + "`").c_str());
        }
    }
    if (file.empty()) return usage("no .qs file given");
    if (out_file.empty()) return usage("no output given (-o SCENE.svg or -o SCENE.html)");

    auto compiled = compile_file(file, options);
    if (!compiled) {
        std::fputs(qs::render(compiled.error()).c_str(), stderr);
        return 2;
    }
    const Model& m = *compiled;
    std::vector<double> path;
    if (!path_file.empty() && !take(load_path_json(path_file, m), path)) return 2;
    std::vector<TreeDrawing> trees;
    if (!trees_file.empty() && !take(load_trees_json(trees_file, m), trees)) return 2;
    if (out_file.size() >= 5 && out_file.compare(out_file.size() - 5, 5, ".html") == 0) {
        std::vector<std::uint16_t> sequence = m.problem.sequences.front().levels;
        if (!path_file.empty() && !take(load_sequence_json(path_file, m), sequence)) return 2;
        auto page = render_html(m, path, sequence, trees);
        if (!page) {
            std::fprintf(stderr, "qsplan render: %s\n", page.error().c_str());
            return 2;
        }
        return write_output(out_file, *page);
    }

    return write_output(out_file, render_svg(m, path, trees));
}

}  // namespace qs::cli
