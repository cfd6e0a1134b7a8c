#include "tools/bench/sweep.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <cmath>

#include "tools/common/cli_args.hpp"

namespace qs::bench {

namespace {

bool parse_double(std::string_view text, double& v) {
    const auto n = cmdline::parse_number<double>(text);
    if (!n || !std::isfinite(*n)) return false;
    v = *n;
    return true;
}

bool valid_name(std::string_view name) {
    if (name.empty() || !(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_')) return false;
    for (const char c : name)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
    return true;
}

}  // namespace

std::string format_number(double v) {
    char buf[64];
    const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
    return ec == std::errc() ? std::string(buf, end) : std::string("nan");
}

Expected<Sweep, std::string> parse_sweep(std::string_view text) {
    const std::size_t eq = text.find('=');
    if (eq == std::string_view::npos) return fail("--sweep: expected NAME=v1,v2,... or NAME=start:stop:step, not '" + std::string(text) + "'");
    Sweep s;
    s.name = std::string(text.substr(0, eq));
    if (!valid_name(s.name)) return fail("--sweep: '" + s.name + "' is not a constant's name");
    const std::string_view rest = text.substr(eq + 1);
    const auto bad = [&](std::string_view what) {
        return fail("--sweep " + s.name + ": not a finite number: '" + std::string(what) + "'");
    };
    if (rest.find(':') != std::string_view::npos) {
        const std::size_t c1 = rest.find(':');
        const std::size_t c2 = rest.find(':', c1 + 1);
        if (c2 == std::string_view::npos || rest.find(':', c2 + 1) != std::string_view::npos)
            return fail("--sweep " + s.name + ": a range is start:stop:step, not '" + std::string(rest) + "'");
        double a = 0, b = 0, step = 0;
        if (!parse_double(rest.substr(0, c1), a)) return bad(rest.substr(0, c1));
        if (!parse_double(rest.substr(c1 + 1, c2 - c1 - 1), b)) return bad(rest.substr(c1 + 1, c2 - c1 - 1));
        if (!parse_double(rest.substr(c2 + 1), step)) return bad(rest.substr(c2 + 1));
        if (step == 0 || (b - a) * step < 0)
            return fail("--sweep " + s.name + ": the step " + format_number(step) + " does not lead from " +
                        format_number(a) + " to " + format_number(b));
        const double n = std::floor((b - a) / step + 1e-9);
        if (n > 100000) return fail("--sweep " + s.name + ": more than 100000 values");
        for (int i = 0; i <= static_cast<int>(n); ++i) {
            // Round to 12 significant digits so that 0.34 - 3 x 0.03 prints as 0.25, not 0.25000000000000006.
            const double v = a + i * step;
            char buf[64];
            std::snprintf(buf, sizeof buf, "%.12g", v);
            double r = v;
            parse_double(buf, r);
            s.values.push_back(r);
        }
    } else {
        std::size_t begin = 0;
        while (begin <= rest.size()) {
            const std::size_t end = std::min(rest.find(',', begin), rest.size());
            double v = 0;
            if (!parse_double(rest.substr(begin, end - begin), v)) return bad(rest.substr(begin, end - begin));
            s.values.push_back(v);
            begin = end + 1;
        }
    }
    for (std::size_t i = 0; i < s.values.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
            if (s.values[i] == s.values[j]) return fail("--sweep " + s.name + ": " + format_number(s.values[i]) + " is listed twice");
    return s;
}

std::vector<Assignment> assignments(const std::vector<Sweep>& sweeps) {
    std::vector<Assignment> out(1);
    for (const Sweep& s : sweeps) {
        std::vector<Assignment> next;
        for (const Assignment& a : out)
            for (const double v : s.values) {
                Assignment b = a;
                b.values.push_back({s.name, v});
                b.label += (b.label.empty() ? "" : ",") + s.name + "=" + format_number(v);
                next.push_back(std::move(b));
            }
        out = std::move(next);
    }
    return out;
}

}  // namespace qs::bench
