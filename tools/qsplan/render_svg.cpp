#include "tools/qsplan/render_svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "engine/core/kinematics.hpp"
#include "engine/core/space.hpp"
#include "engine/planner/fiber.hpp"
#include "tools/qsplan/content_box.hpp"

namespace qs::cli {

namespace {

struct Point {
    double x = 0, y = 0;
};

double axis(Vec3 p, int a) { return a == 0 ? p.x : (a == 1 ? p.y : p.z); }

// An orthographic view: world axis u to the right, v up.
struct View {
    const char* id;
    const char* label;
    int u, v;
};
constexpr View kTop{"top", "top (x right, y up)", 0, 1};
constexpr View kFront{"front", "front (x right, z up)", 0, 2};
constexpr View kSide{"side", "side (y right, z up)", 1, 2};

// World to picture coordinates of one panel, which shows [lower, upper] along the view's axes.
struct Frame {
    double ox = 0, oy = 0;   // panel origin in the picture
    double scale = 1;        // pixels per metre
    Vec3 lower, upper;       // the box shown
    View view = kTop;

    [[nodiscard]] Point map(Vec3 p) const {
        return {ox + (axis(p, view.u) - axis(lower, view.u)) * scale, oy + (axis(upper, view.v) - axis(p, view.v)) * scale};
    }
    [[nodiscard]] double width() const { return (axis(upper, view.u) - axis(lower, view.u)) * scale; }
    [[nodiscard]] double height() const { return (axis(upper, view.v) - axis(lower, view.v)) * scale; }
};

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", v);
    return buf;
}

// Convex hull of a few points (monotone chain): a box's outline in any orthographic view.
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
    // A capsule seen along any axis is its projected segment drawn with round caps, as wide as
    // its diameter.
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
    // Segments a[i] - b[i] as one path element (a tree's edges).
    void segments(const std::vector<Point>& ends, const std::string& style) {
        out_ << "<path fill=\"none\" d=\"";
        for (std::size_t i = 0; i + 1 < ends.size(); i += 2)
            out_ << 'M' << num(ends[i].x) << ' ' << num(ends[i].y) << 'L' << num(ends[i + 1].x) << ' ' << num(ends[i + 1].y);
        out_ << "\" " << style << "/>\n";
    }
    void raw(const std::string& text) { out_ << text; }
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
    // Half transparent: in a view along an axis a floor or a back wall lies under everything, and
    // where obstacles overlap the darker grey says so.
    const std::string fill = "fill=\"#8c8c8c\" fill-opacity=\"0.45\" stroke=\"#444\" stroke-width=\"0.5\"";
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

// One colour per level's tree, as the viewer's (viewer.js): a quotient level's by its position in
// the file (quotients come first, smallest first), the full robot's after them.
const char* const kTreeColors[] = {"#e08020", "#9040c0", "#20a0a0", "#c04080", "#808020"};

std::string tree_color(const Model& m, const std::vector<TreeDrawing>& trees, std::size_t k) {
    std::size_t quotients = 0;
    for (const TreeDrawing& t : trees) quotients += m.levels[t.level].full ? 0 : 1;
    const std::size_t slot = m.levels[trees[k].level].full ? quotients : k;
    return kTreeColors[slot % std::size(kTreeColors)];
}

// The trace point of a full-space configuration: the base, or a fixed-base arm's tip.
Vec3 trace_point(const Model& m, const double* q, std::vector<Pose>& frames) {
    const Level& full = m.full_level();
    link_frames(m.chain, full, q, frames.data());
    const bool arm = m.chain.base == BaseKind::Fixed && full.links > 0;
    return arm ? frames.back() * m.chain.next[full.links - 1u].pos : frames.front().pos;
}

// A group clipped to the frame's panel: obstacles and trees reach beyond the content box.
void open_clipped(Svg& svg, const Frame& f, const std::string& attributes, const std::string& clip) {
    svg.raw("<clipPath id=\"" + clip + "\"><rect x=\"" + num(f.ox) + "\" y=\"" + num(f.oy) + "\" width=\"" +
            num(f.width()) + "\" height=\"" + num(f.height()) + "\"/></clipPath>\n");
    svg.raw("<g " + attributes + " clip-path=\"url(#" + clip + ")\">\n");
}

// One main view: frame, obstacles, trees, path poses, trace, start and goal.
void draw_view(Svg& svg, const Frame& f, const Model& m, const std::vector<double>& path,
               const std::vector<double>& poses, const std::vector<TreeDrawing>& trees) {
    const Level& full = m.full_level();
    const std::string id = f.view.id;
    svg.text(f.ox, f.oy - 6, f.view.label, 12);
    open_clipped(svg, f, "class=\"view\" id=\"view-" + id + "\"", "clip-" + id);
    svg.rect(f.ox, f.oy, f.width(), f.height(), "class=\"panel\" fill=\"none\" stroke=\"#000\" stroke-width=\"1\"");
    draw_obstacles(svg, f, m.obstacles);
    for (std::size_t k = 0; k < trees.size(); ++k) {
        const TreeDrawing& t = trees[k];
        std::vector<Point> ends;
        ends.reserve(2 * t.size());
        const auto at = [&](std::size_t i) { return f.map({t.positions[3 * i], t.positions[3 * i + 1], t.positions[3 * i + 2]}); };
        for (std::size_t i = 1; i < t.size(); ++i) {
            ends.push_back(at(i));
            ends.push_back(at(static_cast<std::size_t>(t.parents[i])));
        }
        svg.raw("<g class=\"tree\" data-level=\"" + t.name + "\">\n");
        svg.segments(ends, "stroke=\"" + tree_color(m, trees, k) + "\" stroke-opacity=\"0.75\" stroke-width=\"0.6\"");
        svg.raw("</g>\n");
    }
    if (!path.empty()) {
        svg.raw("<g class=\"path-poses\">\n");
        for (std::size_t i = 0; i + full.stride <= poses.size(); i += full.stride)
            draw_robot(svg, f, m, full, &poses[i], "#3070d0", 0.18);
        svg.raw("</g>\n");
        std::vector<Point> trace;
        std::vector<Pose> frames(full.links + 1u);
        for (std::size_t i = 0; i + full.stride <= path.size(); i += full.stride)
            trace.push_back(f.map(trace_point(m, &path[i], frames)));
        svg.polyline(trace, "class=\"trace\" stroke=\"#1040a0\" stroke-width=\"1.5\"");
    }
    svg.raw("<g class=\"ends\">\n");
    draw_robot(svg, f, m, full, m.problem.start.data(), "#20a040", 0.55);
    draw_robot(svg, f, m, full, m.problem.goal.data(), "#d03030", 0.55);
    svg.raw("</g>\n</g>\n");
}

}  // namespace

std::string render_svg(const Model& m, const std::vector<double>& path, const std::vector<TreeDrawing>& trees) {
    const Level& full = m.full_level();
    // The content box, with a little air so that bodies do not touch the frame; no side thinner
    // than a hundredth of the largest (a planar world's z, a straight path).
    Aabb box = content_box(m, path);
    const Vec3 side0 = box.hi - box.lo;
    const double largest = std::max({side0.x, side0.y, side0.z, 1e-6});
    const double air = 0.04 * largest;
    for (int a = 0; a < 3; ++a) {
        const double grow = air + std::max(0.0, 0.01 * largest - (axis(box.hi, a) - axis(box.lo, a))) / 2;
        (a == 0 ? box.lo.x : a == 1 ? box.lo.y : box.lo.z) -= grow;
        (a == 0 ? box.hi.x : a == 1 ? box.hi.y : box.hi.z) += grow;
    }
    const Vec3 side = box.hi - box.lo;
    const bool spatial = m.world == WorldKind::Space;
    std::vector<View> views{kTop};
    if (spatial) views = {kTop, kFront, kSide};
    const double margin = 20, title = 28, gap = 24, label = 16;
    // One scale for all views, so that they line up: at most 1200 pixels of views side by side
    // (760 for a single view) and 560 (760) high.
    double across = 0, high = 0;
    for (const View& v : views) {
        across += axis(side, v.u);
        high = std::max(high, axis(side, v.v));
    }
    const double scale = std::min((spatial ? 1200.0 - gap * double(views.size() - 1) : 760.0) / across,
                                  (spatial ? 560.0 : 760.0) / high);
    const double top = margin + title + label;
    double width = margin, main_h = 0;
    std::vector<Frame> frames;
    for (const View& v : views) {
        frames.push_back(Frame{width, top, scale, box.lo, box.hi, v});
        width += frames.back().width() + gap;
        main_h = std::max(main_h, frames.back().height());
    }
    width += margin - gap;

    Svg svg;
    svg.text(margin, margin + 16,
             m.robot_name + ": " + space_name(full) +
                 (path.empty() ? "" : ", path of " + std::to_string(path.size() / full.stride) + " states"));
    // Trees' legend, after the title.
    double legend_x = margin + 430;
    for (std::size_t k = 0; k < trees.size(); ++k) {
        svg.rect(legend_x, margin + 6, 10, 10, "fill=\"" + tree_color(m, trees, k) + "\"");
        svg.text(legend_x + 13, margin + 15, "tree " + trees[k].name, 11);
        legend_x += 24 + 7.0 * double(trees[k].name.size() + 5);
    }
    const std::vector<double> poses = path.empty() ? std::vector<double>{} : resample(metric_for(full), path, 24);
    for (const Frame& f : frames) draw_view(svg, f, m, path, poses, trees);

    // One panel per quotient space with its robot at the projected start and goal, seen from above.
    const std::size_t panels = m.levels.size();
    const double panel_top = top + main_h + 20 + title;
    const double room = std::max(760.0, width - 2 * margin);
    const double panel_scale = std::min((room - 10.0 * double(panels - 1)) / double(panels) / side.x, 240.0 / side.y);
    svg.text(margin, panel_top - 8, "quotient spaces: start (green) and goal (red) projected", 13);
    for (std::size_t k = 0; k < panels; ++k) {
        const Level& level = m.levels[k];
        Frame f{margin + double(k) * (side.x * panel_scale + 10), panel_top, panel_scale, box.lo, box.hi, kTop};
        open_clipped(svg, f, "class=\"level\"", "clip-level-" + std::to_string(k));
        svg.rect(f.ox, f.oy, f.width(), f.height(), "fill=\"none\" stroke=\"#000\" stroke-width=\"0.8\"");
        svg.text(f.ox + 2, f.oy + 14, level.name + ": " + space_name(level), 11);
        draw_obstacles(svg, f, m.obstacles);
        std::vector<double> q(level.stride);
        project(full, level, m.problem.start.data(), q.data());
        draw_robot(svg, f, m, level, q.data(), "#20a040", 0.6);
        project(full, level, m.problem.goal.data(), q.data());
        draw_robot(svg, f, m, level, q.data(), "#d03030", 0.6);
        svg.raw("</g>\n");
        width = std::max(width, f.ox + f.width() + margin);
    }
    const double height = panel_top + side.y * panel_scale + margin;
    return svg.finish(width, height);
}

}  // namespace qs::cli
