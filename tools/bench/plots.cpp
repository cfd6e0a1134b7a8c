#include "tools/bench/plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace qs::bench {

namespace {

constexpr double kW = 640, kH = 420, kLeft = 70, kRight = 170, kTop = 40, kBottom = 55;
constexpr const char* kPalette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                    "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", v);
    return buf;
}

std::string label(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

std::string esc(const std::string& s) {
    std::string o;
    for (const char c : s) {
        if (c == '<') o += "&lt;";
        else if (c == '>') o += "&gt;";
        else if (c == '&') o += "&amp;";
        else if (c == '"') o += "&quot;";
        else o += c;
    }
    return o;
}

// A value axis: linear, or log10 when the data span more than a factor 30.
struct Axis {
    double lo = 0, hi = 1;
    bool log = false;
    double pix0 = 0, pix1 = 1;  // screen coordinates of lo and hi

    void fit(double mn, double mx, bool allow_log, bool from_zero) {
        if (!(mx > mn)) {
            const double pad = mn != 0 ? std::fabs(mn) * 0.5 : 1.0;
            mn -= pad;
            mx += pad;
            if (from_zero && mn < 0) mn = 0;
        }
        log = allow_log && mn > 0 && mx / mn > 30;
        if (log) {
            lo = std::pow(10, std::floor(std::log10(mn)));
            hi = std::pow(10, std::ceil(std::log10(mx)));
        } else {
            const double pad = 0.05 * (mx - mn);
            lo = from_zero ? std::min(0.0, mn) : mn - pad;
            hi = mx + pad;
        }
    }
    [[nodiscard]] double map(double v) const {
        double t = log ? (std::log10(std::max(v, lo)) - std::log10(lo)) / (std::log10(hi) - std::log10(lo)) : (v - lo) / (hi - lo);
        return pix0 + t * (pix1 - pix0);
    }
    [[nodiscard]] std::vector<double> ticks() const {
        std::vector<double> t;
        if (log) {
            for (double v = lo; v <= hi * 1.0001; v *= 10) t.push_back(v);
            return t;
        }
        const double raw = (hi - lo) / 6;
        const double mag = std::pow(10, std::floor(std::log10(raw)));
        double step = mag;
        for (const double m : {1.0, 2.0, 5.0, 10.0})
            if (raw <= m * mag) { step = m * mag; break; }
        for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) t.push_back(std::fabs(v) < 1e-12 * step ? 0.0 : v);
        return t;
    }
};

struct Canvas {
    std::string body;
    Axis x, y;

    Canvas() {
        x.pix0 = kLeft;
        x.pix1 = kW - kRight;
        y.pix0 = kH - kBottom;
        y.pix1 = kTop;
    }
    void frame(const std::string& title, const std::string& xlabel, const std::string& ylabel, bool xticks = true) {
        body += "<rect x=\"" + num(kLeft) + "\" y=\"" + num(kTop) + "\" width=\"" + num(kW - kLeft - kRight) + "\" height=\"" +
                num(kH - kTop - kBottom) + "\" fill=\"none\" stroke=\"#333\"/>\n";
        body += "<text x=\"" + num(kW / 2) + "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" + esc(title) + "</text>\n";
        body += "<text x=\"" + num((kLeft + kW - kRight) / 2) + "\" y=\"" + num(kH - 12) + "\" text-anchor=\"middle\">" + esc(xlabel) + "</text>\n";
        body += "<text x=\"16\" y=\"" + num((kTop + kH - kBottom) / 2) + "\" text-anchor=\"middle\" transform=\"rotate(-90 16 " +
                num((kTop + kH - kBottom) / 2) + ")\">" + esc(ylabel) + (y.log ? " (log)" : "") + "</text>\n";
        for (const double t : y.ticks()) {
            const double py = y.map(t);
            body += "<line x1=\"" + num(kLeft) + "\" y1=\"" + num(py) + "\" x2=\"" + num(kW - kRight) + "\" y2=\"" + num(py) +
                    "\" stroke=\"#ddd\"/>\n<text x=\"" + num(kLeft - 6) + "\" y=\"" + num(py + 4) + "\" text-anchor=\"end\">" + label(t) + "</text>\n";
        }
        if (xticks)
            for (const double t : x.ticks()) tick_x(t, label(t));
    }
    void tick_x(double v, const std::string& text) {
        const double px = x.map(v);
        body += "<line x1=\"" + num(px) + "\" y1=\"" + num(kH - kBottom) + "\" x2=\"" + num(px) + "\" y2=\"" + num(kH - kBottom + 5) +
                "\" stroke=\"#333\"/>\n<text x=\"" + num(px) + "\" y=\"" + num(kH - kBottom + 18) + "\" text-anchor=\"middle\">" + esc(text) + "</text>\n";
    }
    void marker(const std::string& shape, double px, double py, const std::string& color) {
        const double r = 5;
        if (shape == "square")
            body += "<rect x=\"" + num(px - r) + "\" y=\"" + num(py - r) + "\" width=\"" + num(2 * r) + "\" height=\"" + num(2 * r) +
                    "\" fill=\"" + color + "\"/>\n";
        else if (shape == "disk")
            body += "<circle cx=\"" + num(px) + "\" cy=\"" + num(py) + "\" r=\"" + num(r) + "\" fill=\"" + color + "\"/>\n";
        else if (shape == "triangle")
            body += "<polygon points=\"" + num(px) + "," + num(py - r) + " " + num(px - r) + "," + num(py + r) + " " + num(px + r) + "," +
                    num(py + r) + "\" fill=\"" + color + "\"/>\n";
        else
            body += "<path d=\"M" + num(px - r) + " " + num(py - r) + " L" + num(px + r) + " " + num(py + r) + " M" + num(px - r) + " " +
                    num(py + r) + " L" + num(px + r) + " " + num(py - r) + "\" stroke=\"" + color + "\" stroke-width=\"2.5\"/>\n";
    }
    void polyline(const std::vector<std::pair<double, double>>& pts, const std::string& color, double width) {
        if (pts.size() < 2) return;
        body += "<polyline fill=\"none\" stroke=\"" + color + "\" stroke-width=\"" + num(width) + "\" points=\"";
        for (const auto& [px, py] : pts) body += num(x.map(px)) + "," + num(y.map(py)) + " ";
        body += "\"/>\n";
    }
    void legend(std::size_t row, const std::string& shape, const std::string& color, const std::string& text, double width = 2) {
        const double lx = kW - kRight + 14, ly = kTop + 10 + 18 * static_cast<double>(row);
        if (shape == "line")
            body += "<line x1=\"" + num(lx - 6) + "\" y1=\"" + num(ly) + "\" x2=\"" + num(lx + 8) + "\" y2=\"" + num(ly) + "\" stroke=\"" + color +
                    "\" stroke-width=\"" + num(width) + "\"/>\n";
        else
            marker(shape, lx, ly, color);
        body += "<text x=\"" + num(lx + 14) + "\" y=\"" + num(ly + 4) + "\">" + esc(text) + "</text>\n";
    }
    [[nodiscard]] std::string svg() const {
        return "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(kW) + "\" height=\"" + num(kH) + "\" viewBox=\"0 0 " + num(kW) + " " +
               num(kH) + "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n" + body +
               "</svg>\n";
    }
};

std::string empty_plot(const std::string& title, const std::string& why) {
    Canvas c;
    c.body += "<text x=\"" + num(kW / 2) + "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" + esc(title) + "</text>\n";
    c.body += "<text x=\"" + num(kW / 2) + "\" y=\"" + num(kH / 2) + "\" text-anchor=\"middle\">" + esc(why) + "</text>\n";
    return c.svg();
}

}  // namespace

std::string plot_runtime_vs_dof(const Summary& s, const std::string& title) {
    std::vector<const GroupSummary*> gs;
    for (const auto& g : s.groups)
        if (g.paper.valid) gs.push_back(&g);
    if (gs.empty()) return empty_plot(title, "no finished qsplan runs");
    double tmin = 1e300, tmax = 0, dmin = 1e9, dmax = -1e9;
    for (const auto* g : gs) {
        tmin = std::min(tmin, g->paper.min);
        tmax = std::max(tmax, g->paper.max);
        dmin = std::min<double>(dmin, g->dof);
        dmax = std::max<double>(dmax, g->dof);
    }
    Canvas c;
    c.x.fit(dmin - 0.5, dmax + 0.5, false, false);
    c.y.fit(tmin, tmax, true, true);
    c.frame(title, "degrees of freedom", "runtime [s]", false);
    for (int d = static_cast<int>(dmin); d <= static_cast<int>(dmax); ++d) c.tick_x(d, std::to_string(d));
    // One line per statistic through the dofs' averages (several sweep points can share a dof).
    struct Series { const char* shape; const char* color; const char* name; double PaperStats::*field; };
    const Series series[] = {{"square", "#2ca02c", "min", &PaperStats::min},
                             {"disk", "#d62728", "max", &PaperStats::max},
                             {"triangle", "#1f77b4", "mean", &PaperStats::mean},
                             {"cross", "#000000", "trivial", &PaperStats::trivial}};
    std::size_t row = 0;
    for (const Series& se : series) {
        std::map<int, std::pair<double, int>> by_dof;
        for (const auto* g : gs) {
            if (se.field == &PaperStats::trivial && !g->paper.has_trivial) continue;
            const double v = g->paper.*se.field;
            c.marker(se.shape, c.x.map(g->dof), c.y.map(v), se.color);
            auto& [sum, n] = by_dof[g->dof];
            sum += v;
            ++n;
        }
        std::vector<std::pair<double, double>> pts;
        for (const auto& [d, sn] : by_dof) pts.emplace_back(d, sn.first / sn.second);
        c.polyline(pts, se.color, 1);
        c.legend(row++, se.shape, se.color, se.name);
    }
    return c.svg();
}

std::string plot_histogram(const Summary& s, const std::string& title) {
    const GroupSummary* g = nullptr;
    for (const auto& x : s.groups)
        if (x.paper.valid && (!g || x.dof >= g->dof)) g = &x;
    if (!g) return empty_plot(title, "no finished qsplan runs");
    const Histogram& h = g->histogram;
    std::size_t top = 1;
    for (const auto n : h.counts) top = std::max(top, n);
    Canvas c;
    c.x.fit(0, h.edges.back(), false, true);
    c.x.lo = 0;
    c.x.hi = h.edges.back();
    c.y.fit(0, static_cast<double>(top), false, true);
    c.frame(title + (g->assignment.empty() ? "" : " (" + g->assignment + ")") + ", " + std::to_string(g->dof) + " dof",
            "mean runtime [s]", "sequences");
    for (std::size_t b = 0; b < h.counts.size(); ++b) {
        const double x0 = c.x.map(h.edges[b]), x1 = c.x.map(h.edges[b + 1]);
        const double y0 = c.y.map(0), y1 = c.y.map(static_cast<double>(h.counts[b]));
        c.body += "<rect x=\"" + num(x0 + 1) + "\" y=\"" + num(y1) + "\" width=\"" + num(std::max(0.0, x1 - x0 - 2)) + "\" height=\"" +
                  num(y0 - y1) + "\" fill=\"#1f77b4\" fill-opacity=\"0.7\"/>\n";
    }
    std::size_t row = 0;
    c.legend(row++, "square", "#1f77b4", "sequences");
    if (g->paper.has_trivial) {
        c.marker("cross", c.x.map(g->paper.trivial), c.y.map(0) - 8, "#000000");
        c.legend(row++, "cross", "#000000", "trivial");
    }
    return c.svg();
}

std::string plot_runtime_vs_sweep(const Summary& s, const std::string& sweep, const std::string& title) {
    // sequence name -> (value, mean time), qsplan runs only.
    std::vector<std::string> order;
    std::map<std::string, std::vector<std::pair<double, double>>> lines;
    std::map<std::string, bool> trivial;
    double vmin = 1e300, vmax = -1e300, tmin = 1e300, tmax = 0;
    for (const auto& g : s.groups) {
        const auto it = std::find_if(g.sweep.begin(), g.sweep.end(), [&](const auto& p) { return p.first == sweep; });
        if (it == g.sweep.end()) continue;
        for (const auto& q : g.sequences) {
            if (q.tool != "qsplan" || q.runs == 0) continue;
            if (!lines.count(q.sequence)) order.push_back(q.sequence);
            lines[q.sequence].emplace_back(it->second, q.time.mean);
            trivial[q.sequence] = q.levels.size() == 1;
            vmin = std::min(vmin, it->second);
            vmax = std::max(vmax, it->second);
            tmin = std::min(tmin, q.time.mean);
            tmax = std::max(tmax, q.time.mean);
        }
    }
    if (order.empty()) return {};
    Canvas c;
    c.x.fit(vmin, vmax, false, false);
    c.y.fit(tmin, tmax, true, true);
    c.frame(title, sweep, "mean runtime [s]");
    std::size_t row = 0, color = 0;
    for (const auto& name : order) {
        auto& pts = lines[name];
        std::sort(pts.begin(), pts.end());
        const bool t = trivial[name];
        const std::string col = t ? "#000000" : kPalette[color++ % std::size(kPalette)];
        c.polyline(pts, col, t ? 3.5 : 1.5);
        for (const auto& [v, tm] : pts) c.marker("disk", c.x.map(v), c.y.map(tm), col);
        if (row < 20) c.legend(row++, "line", col, name, t ? 3.5 : 1.5);
    }
    return c.svg();
}

}  // namespace qs::bench
