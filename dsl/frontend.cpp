// The public entry points: reading the top file, rendering diagnostics, parsing --set.
#include "dsl/frontend.hpp"

#include <charconv>
#include <cmath>

#include "dsl/compile.hpp"
#include "dsl/token.hpp"

namespace qs {

Expected<Model, Diagnostics> compile_file(const std::string& path, const CompileOptions& options) {
    const dsl::Loader loader = dsl::disk_loader();
    Expected<std::string, std::string> text = loader(path);
    if (!text) {
        Diagnostic d;
        d.file = path;
        d.message = "cannot read " + path + ": " + text.error();
        return fail(Diagnostics{d});
    }
    return dsl::compile(path, *text, options, loader);
}

Expected<Model, Diagnostics> compile_source(std::string_view path, std::string_view text, const CompileOptions& options) {
    return dsl::compile(path, text, options, dsl::disk_loader());
}

std::string render(const Diagnostics& diagnostics) {
    std::string out;
    for (const Diagnostic& d : diagnostics) {
        const char* what = d.warning ? ": warning: " : ": error: ";
        if (d.line > 0) {
            out += d.file + ":" + std::to_string(d.line) + ":" + std::to_string(d.column) + what + d.message + "\n";
            // Long lines show a window around the span.
            std::string_view line = d.line_text;
            std::size_t col = static_cast<std::size_t>(std::max(1, d.column) - 1);
            std::size_t len = static_cast<std::size_t>(std::max(1, d.length));
            std::string prefix;
            constexpr std::size_t kWindow = 100;
            if (line.size() > 2 * kWindow) {
                const std::size_t from = col > kWindow / 2 ? col - kWindow / 2 : 0;
                if (from > 0) prefix = "...";
                line = line.substr(from, 2 * kWindow);
                col = col - from + prefix.size();
                len = std::min(len, 2 * kWindow);
            }
            // Control bytes show as `?`, one for one, so that the caret still lines up.
            std::string shown = prefix + std::string(line);
            for (char& ch : shown)
                if ((static_cast<unsigned char>(ch) < 0x20 && ch != '\t') || ch == 0x7f) ch = '?';
            out += "  " + shown + "\n  ";
            // Copy tabs so that the caret lines up under tab-indented text.
            for (std::size_t i = 0; i < col && i < shown.size(); ++i) out += shown[i] == '\t' ? '\t' : ' ';
            out.append(len, '^');
            out += '\n';
        } else {
            out += (d.file.empty() ? std::string("qsplan") : d.file) + what + d.message + "\n";
        }
        if (!d.help.empty()) out += "  help: " + d.help + "\n";
    }
    return out;
}

namespace {

// Built with append: GCC 12 warns falsely (-Wrestrict) on `"literal" + std::string`.
std::string ticked(std::string_view name, std::string_view rest) {
    std::string out = "`";
    out.append(name);
    out += '`';
    out.append(rest);
    return out;
}

}  // namespace

Expected<Override, std::string> parse_override(std::string_view text) {
    const std::size_t eq = text.find('=');
    if (eq == std::string_view::npos) return fail<std::string>("expected NAME=VALUE, found `" + std::string(text) + "`");
    const std::string_view name = text.substr(0, eq), value = text.substr(eq + 1);
    if (name.empty()) return fail<std::string>("--set needs a constant's name before `=`");
    const auto alpha = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
    if (!alpha(name[0])) return fail<std::string>(ticked(name, " is not a constant's name"));
    for (const char c : name)
        if (!alpha(c) && !(c >= '0' && c <= '9')) return fail<std::string>(ticked(name, " is not a constant's name"));
    if (dsl::keyword(name) != dsl::Kw::None) return fail<std::string>(ticked(name, " is a reserved word, not a constant"));
    double v = 0;
    std::string_view digits = value;
    bool negative = false;
    if (!digits.empty() && (digits[0] == '-' || digits[0] == '+')) {
        negative = digits[0] == '-';
        digits.remove_prefix(1);
    }
    const auto r = std::from_chars(digits.data(), digits.data() + digits.size(), v);
    if (digits.empty() || digits[0] == '-' || r.ec != std::errc() || r.ptr != digits.data() + digits.size() || !std::isfinite(v))
        return fail<std::string>("--set " + std::string(name) + ": `" + std::string(value) + "` is not a finite number");
    return Override{std::string(name), negative ? -v : v};
}

}  // namespace qs
