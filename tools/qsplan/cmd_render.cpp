// qsplan render FILE.qs [--path PATH.json] [--set NAME=VALUE]... -o SCENE.svg | SCENE.html
//
// An output ending in .html gets the interactive 3D viewer (render_html.hpp); any other the SVG:
// Draws the scene as the paper's figures do: the obstacles, the robot at its start (green) and
// goal (red), the path as a sequence of robot poses, and below it one small panel per quotient
// space with that level's robot at the projected start and goal (figures 3, 5 and 9). Spatial
// scenes are drawn as an orthographic top view (x right, y up).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "dsl/frontend.hpp"
#include "tools/common/atomic_file.hpp"
#include "engine/planner/fiber.hpp"
#include "engine/core/kinematics.hpp"
#include "engine/core/space.hpp"
#include "tools/qsplan/commands.hpp"
#include "tools/common/path_json.hpp"
#include "tools/qsplan/render_html.hpp"

namespace qs::cli {

namespace {

struct Point {
    double x = 0, y = 0;
};

// World x-y to picture coordinates of one panel.
struct Frame {
    double ox = 0, oy = 0;   // panel origin in the picture
    double scale = 1;        // pixels per metre
    Vec3 lower, upper;       // world bounds shown

    [[nodiscard]] Point map(Vec3 p) const {
        return {ox + (p.x - lower.x) * scale, oy + (upper.y - p.y) * scale};
    }
};

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", v);
    return buf;
}

// Convex hull of a few points (monotone chain); used for boxes seen from above.
std::vector<Point> hull(std::vector<Point> pts) {
    std::sort(pts.begin(), pts.end(), [](Point a, Point b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    const auto turn = [](Point o, Point a, Point b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); };
    std::vector<Point> h(2 * pts.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
        while (k >= 2 && turn(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
        h[k++] = pts[i];
    }
    for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
        while (k >= t && turn(h[k - 2], h[k - 1], pts[i - 1]) <= 0) --k;
        h[k++] = pts[i - 1];
    }
    h.resize(k > 1 ? k - 1 : k);
    return h;
}

class Svg {
public:
    void box(const Frame& f, const Pose& pose, Vec3 half, const std::string& style) {
        std::vector<Point> corners;
        for (int i = 0; i < 8; ++i) {
            const Vec3 local{(i & 1 ? 1 : -1) * half.x, (i & 2 ? 1 : -1) * half.y, (i & 4 ? 1 : -1) * half.z};
            corners.push_back(f.map(pose * local));
        }
        out_ << "<polygon points=\"";
        for (Point p : hull(corners)) out_ << num(p.x) << ',' << num(p.y) << ' ';
        out_ << "\" " << style << "/>\n";
    }
    void disk(const Frame& f, Vec3 c, double r, const std::string& style) {
        const Point p = f.map(c);
        out_ << "<circle cx=\"" << num(p.x) << "\" cy=\"" << num(p.y) << "\" r=\"" << num(std::max(r * f.scale, 0.5))
             << "\" " << style << "/>\n";
    }
    // A capsule seen from above is its segment drawn with round caps, as wide as its diameter.
    void capsule(const Frame& f, const Pose& pose, double half_length, double r, const std::string& color,
                 double opacity) {
        const Point a = f.map(pose * Vec3{-half_length, 0, 0});
        const Point b = f.map(pose * Vec3{half_length, 0, 0});
        out_ << "<line x1=\"" << num(a.x) << "\" y1=\"" << num(a.y) << "\" x2=\"" << num(b.x) << "\" y2=\""
             << num(b.y) << "\" stroke=\"" << color << "\" stroke-opacity=\"" << opacity << "\" stroke-width=\""
             << num(std::max(2 * r * f.scale, 1.0)) << "\" stroke-linecap=\"round\"/>\n";
    }
    void text(double x, double y, const std::string& s, int size = 14) {
        out_ << "<text x=\"" << num(x) << "\" y=\"" << num(y) << "\" font-family=\"sans-serif\" font-size=\"" << size
             << "\">" << s << "</text>\n";
    }
    void rect(double x, double y, double w, double h, const std::string& style) {
        out_ << "<rect x=\"" << num(x) << "\" y=\"" << num(y) << "\" width=\"" << num(w) << "\" height=\"" << num(h)
             << "\" " << style << "/>\n";
    }
    void polyline(const std::vector<Point>& pts, const std::string& style) {
        out_ << "<polyline fill=\"none\" points=\"";
        for (Point p : pts) out_ << num(p.x) << ',' << num(p.y) << ' ';
        out_ << "\" " << style << "/>\n";
    }
    [[nodiscard]] std::string finish(double width, double height) const {
        std::ostringstream doc;
        doc << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(width) << "\" height=\"" << num(height)
            << "\" viewBox=\"0 0 " << num(width) << ' ' << num(height) << "\">\n"
            << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
            << out_.str() << "</svg>\n";
        return doc.str();
    }

private:
    std::ostringstream out_;
};

void draw_obstacles(Svg& svg, const Frame& f, const Obstacles& o) {
    const std::string fill = "fill=\"#8c8c8c\" stroke=\"#444\" stroke-width=\"0.5\"";
    for (std::size_t i = 0; i < o.box_pose.size(); ++i) svg.box(f, o.box_pose[i], o.box_half[i], fill);
    for (std::size_t i = 0; i < o.sphere_center.size(); ++i) svg.disk(f, o.sphere_center[i], o.sphere_radius[i], fill);
    for (std::size_t i = 0; i < o.capsule_pose.size(); ++i)
        svg.capsule(f, o.capsule_pose[i], o.capsule_half_length[i], o.capsule_radius[i], "#8c8c8c", 1.0);
}

void draw_robot(Svg& svg, const Frame& f, const Model& m, const Level& level, const double* q,
                const std::string& color, double opacity) {
    std::vector<Pose> frames(level.links + 1u), poses(level.body_end - level.body_begin);
    body_poses(m, level, q, frames.data(), poses.data());
    const std::string style = "fill=\"" + color + "\" fill-opacity=\"" + num(opacity) + "\" stroke=\"" + color +
                              "\" stroke-opacity=\"" + num(std::min(1.0, opacity + 0.3)) + "\" stroke-width=\"0.8\"";
    for (std::uint32_t b = level.body_begin; b < level.body_end; ++b) {
        const Pose& p = poses[b - level.body_begin];
        switch (m.bodies.kind[b]) {
            case ShapeKind::Box: svg.box(f, p, m.bodies.half[b], style); break;
            case ShapeKind::Sphere: svg.disk(f, p.pos, m.bodies.radius[b], style); break;
            case ShapeKind::Capsule:
                svg.capsule(f, p, m.bodies.half[b].x, m.bodies.radius[b], color, opacity);
                break;
        }
    }
}

// Configurations spread evenly along the path by metric length.
std::vector<double> resample(const Metric& metric, const std::vector<double>& path, std::size_t count) {
    const std::size_t stride = metric.stride(), n = path.size() / stride;
    std::vector<double> out;
    if (n == 0) return out;
    std::vector<double> cumulative(n, 0.0);
    for (std::size_t i = 1; i < n; ++i)
        cumulative[i] = cumulative[i - 1] + distance(metric, &path[(i - 1) * stride], &path[i * stride]);
    const double total = cumulative.back();
    std::vector<double> q(stride);
    for (std::size_t s = 0; s < count; ++s) {
        const double at = count == 1 ? 0 : total * double(s) / double(count - 1);
        std::size_t i = 1;
        while (i + 1 < n && cumulative[i] < at) ++i;
        if (n == 1) {
            out.insert(out.end(), path.begin(), path.begin() + static_cast<std::ptrdiff_t>(stride));
            continue;
        }
        const double span = cumulative[i] - cumulative[i - 1];
        const double t = span > 0 ? std::clamp((at - cumulative[i - 1]) / span, 0.0, 1.0) : 0.0;
        interpolate(metric, &path[(i - 1) * stride], &path[i * stride], t, q.data());
        out.insert(out.end(), q.begin(), q.end());
    }
    return out;
}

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

int usage(const char* why) {
    std::fprintf(stderr, "qsplan render: %s\nusage: qsplan render FILE.qs [--path PATH.json] [--set NAME=VALUE] -o SCENE.svg|SCENE.html\n",
                 why);
    return 2;
}

}  // namespace

int render(Args args) {
    std::string file, path_file, out_file;
    CompileOptions options;
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string_view a = args[i];
        const bool has_value = i + 1 < args.size();
        if ((a == "-o" || a == "--out") && has_value) {
            out_file = args[++i];
        } else if (a == "--path" && has_value) {
            path_file = args[++i];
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
    const Level& full = m.full_level();
    std::vector<double> path;
    if (!path_file.empty()) {
        auto loaded = load_path_json(path_file, m);
        if (!loaded) {
            std::fprintf(stderr, "qsplan render: %s\n", loaded.error().c_str());
            return 2;
        }
        path = std::move(*loaded);
    }
    if (out_file.size() >= 5 && out_file.compare(out_file.size() - 5, 5, ".html") == 0) {
        std::vector<std::uint16_t> sequence = m.problem.sequences.front().levels;
        if (!path_file.empty()) {
            auto levels = load_sequence_json(path_file, m);
            if (!levels) {
                std::fprintf(stderr, "qsplan render: %s\n", levels.error().c_str());
                return 2;
            }
            sequence = std::move(*levels);
        }
        auto page = render_html(m, path, sequence);
        if (!page) {
            std::fprintf(stderr, "qsplan render: %s\n", page.error().c_str());
            return 2;
        }
        return write_output(out_file, *page);
    }

    const double world_w = m.world_upper.x - m.world_lower.x, world_h = m.world_upper.y - m.world_lower.y;
    const double main_scale = 760.0 / std::max(world_w, world_h);
    const double margin = 20, title = 28;
    Frame main{margin, margin + title, main_scale, m.world_lower, m.world_upper};
    const double main_h = world_h * main_scale;

    const std::size_t panels = m.levels.size();
    const double panel_w = std::min(240.0, (760.0 - 10.0 * double(panels - 1)) / double(panels));
    const double panel_scale = panel_w / std::max(world_w, world_h);
    const double panel_top = main.oy + main_h + 20 + title;
    const double width = 2 * margin + world_w * main_scale;
    const double height = panel_top + world_h * panel_scale + margin;

    Svg svg;
    svg.text(margin, margin + 16,
             m.robot_name + ": " + space_name(full) + (m.world == WorldKind::Space ? " (top view)" : "") +
                 (path.empty() ? "" : ", path of " + std::to_string(path.size() / full.stride) + " states"));
    svg.rect(main.ox, main.oy, world_w * main_scale, main_h, "fill=\"none\" stroke=\"#000\" stroke-width=\"1\"");
    draw_obstacles(svg, main, m.obstacles);

    if (!path.empty()) {
        const Metric metric = metric_for(full);
        const std::vector<double> poses = resample(metric, path, 24);
        for (std::size_t i = 0; i + full.stride <= poses.size(); i += full.stride)
            draw_robot(svg, main, m, full, &poses[i], "#3070d0", 0.18);
        // The trace of the base, or of a fixed-base arm's tip, through every path state.
        std::vector<Point> trace;
        std::vector<Pose> frames(full.links + 1u);
        for (std::size_t i = 0; i + full.stride <= path.size(); i += full.stride) {
            link_frames(m.chain, full, &path[i], frames.data());
            const bool arm = m.chain.base == BaseKind::Fixed && full.links > 0;
            trace.push_back(main.map(arm ? frames.back() * m.chain.next[full.links - 1u].pos : frames.front().pos));
        }
        svg.polyline(trace, "stroke=\"#1040a0\" stroke-width=\"1.5\"");
    }
    draw_robot(svg, main, m, full, m.problem.start.data(), "#20a040", 0.55);
    draw_robot(svg, main, m, full, m.problem.goal.data(), "#d03030", 0.55);

    // One panel per quotient space with its robot at the projected start and goal.
    svg.text(margin, panel_top - 8, "quotient spaces: start (green) and goal (red) projected", 13);
    for (std::size_t k = 0; k < panels; ++k) {
        const Level& level = m.levels[k];
        Frame f{margin + double(k) * (panel_w + 10), panel_top, panel_scale, m.world_lower, m.world_upper};
        svg.rect(f.ox, f.oy, world_w * panel_scale, world_h * panel_scale, "fill=\"none\" stroke=\"#000\" stroke-width=\"0.8\"");
        svg.text(f.ox + 2, f.oy + 14, level.name + ": " + space_name(level), 11);
        draw_obstacles(svg, f, m.obstacles);
        std::vector<double> q(level.stride);
        project(full, level, m.problem.start.data(), q.data());
        draw_robot(svg, f, m, level, q.data(), "#20a040", 0.6);
        project(full, level, m.problem.goal.data(), q.data());
        draw_robot(svg, f, m, level, q.data(), "#d03030", 0.6);
    }

    return write_output(out_file, svg.finish(width, height));
}

}  // namespace qs::cli
