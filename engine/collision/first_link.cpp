// The first-link table of a fixed planar base (scene.hpp, FirstLink).
#include <algorithm>
#include <cmath>

#include "engine/collision/scene.hpp"

namespace qs {


// Why a cell's verdict is certain: frame 1 of a fixed planar base is B N R(theta) with its
// origin fixed (B the base pose's 2x2 block, N the base step's, R the joint's rotation), so
// within a cell of width h a body end point at distance |v| from that origin moves at most
// |BN| |v| 0.51 h (0.51: a q that rounding puts in a neighbouring cell is still covered;
// 1.5 more for the box frame). An end point that stays, by that much plus 1e-9 (the
// kinematics' rounding is ~1e-15 here), inside an obstacle box or within the body's radius
// of it does so for every q of the cell in the checker's own arithmetic: there the box test
// passes, segment_box_within_planar's slab test cannot separate (the point is within
// (half + radius) * kSlack on each axis) and its end point test returns true (the computed
// distance is below the radius), whatever the order of the obstacles. So the table never
// claims a collision that the exact path would not find.
void CollisionScene::init_first_link(const Model& m) {
    first_link.assign(m.levels.size(), FirstLink{});
    if (!planar_fk || steps.empty() || obstacles.empty()) return;
    const LinkStep& st = steps[0];
    const Pose& t = m.chain.base_pose;
    if (st.axis != 2 || st.coordinate < 0 || !flat(t)) return;
    const double b[4] = {t.rot.m[0], t.rot.m[1], t.rot.m[3], t.rot.m[4]};
    double n[4] = {1, 0, 0, 1};
    if (st.next_rotates) n[0] = st.next.rot.m[0], n[1] = st.next.rot.m[1], n[2] = st.next.rot.m[3], n[3] = st.next.rot.m[4];
    const double bn[4] = {b[0] * n[0] + b[1] * n[2], b[0] * n[1] + b[1] * n[3], b[2] * n[0] + b[3] * n[2],
                          b[2] * n[1] + b[3] * n[3]};
    const double ox = b[0] * st.next.pos.x + b[1] * st.next.pos.y + t.pos.x;
    const double oy = b[2] * st.next.pos.x + b[3] * st.next.pos.y + t.pos.y;
    const double gain = std::sqrt(bn[0] * bn[0] + bn[1] * bn[1] + bn[2] * bn[2] + bn[3] * bn[3]);
    constexpr std::uint32_t kCells = 4096;
    for (std::size_t li = 0; li < m.levels.size(); ++li) {
        const Level& l = m.levels[li];
        const auto j = static_cast<std::size_t>(st.coordinate);
        if (l.base != BaseMode::None || l.links < 1 || j >= l.lower.size() || j >= l.upper.size()) continue;
        const double lo = l.lower[j], hi = l.upper[j];
        if (!(std::isfinite(lo) && std::isfinite(hi) && hi > lo)) continue;
        FirstLink fl;
        fl.cells = kCells;
        fl.coordinate = st.coordinate;
        fl.lo = lo;
        fl.cells_per_unit = kCells / (hi - lo);
        fl.cell_count = kCells;
        std::copy(b, b + 4, fl.base);
        fl.base[4] = t.pos.x, fl.base[5] = t.pos.y;
        fl.hit.assign(kCells, 0);
        // Only boxes within the link-1 bodies' reach can hold a marked cell (the
        // construction stays cheap among thousands of obstacles; leaving one out can only
        // mark fewer cells).
        double reach1 = -1;
        for (std::uint32_t i = l.body_begin; i < l.body_end; ++i)
            if (m.bodies.frame[i] == 1)
                reach1 = std::max(reach1, gain * std::max(std::hypot(local_a[i].x, local_a[i].y),
                                                          std::hypot(local_b[i].x, local_b[i].y)) + body[i].radius);
        std::vector<std::size_t> near;
        for (std::size_t k = 0; k < obstacles.size(); ++k) {
            const double dx = std::max({olx[k] - ox, ox - ohx[k], 0.0}), dy = std::max({oly[k] - oy, oy - ohy[k], 0.0});
            if (obstacles[k].kind == ShapeKind::Box && std::hypot(dx, dy) <= reach1 + 1e-6) near.push_back(k);
        }
        if (near.empty()) continue;
        const double h = (hi - lo) / kCells;
        bool any = false;
        for (std::uint32_t c = 0; c < kCells; ++c) {
            const double theta = st.sign * (lo + (c + 0.5) * h);
            const double cs = std::cos(theta), sn = std::sin(theta);
            const double m1[4] = {bn[0] * cs + bn[1] * sn, bn[1] * cs - bn[0] * sn, bn[2] * cs + bn[3] * sn,
                                  bn[3] * cs - bn[2] * sn};
            for (std::uint32_t i = l.body_begin; i < l.body_end && !fl.hit[c]; ++i) {
                if (m.bodies.frame[i] != 1) continue;
                const Vec3 ends[2] = {local_a[i], local_b[i]};
                for (const Vec3& v : ends) {
                    const double px = m1[0] * v.x + m1[1] * v.y + ox, py = m1[2] * v.x + m1[3] * v.y + oy;
                    const double move = 1.5 * gain * std::hypot(v.x, v.y) * 0.51 * h;
                    for (const std::size_t k : near) {
                        const np::Shape& o = obstacles[k];
                        const double* r = o.pose.rot.m;
                        const double wx = px - o.pose.pos.x, wy = py - o.pose.pos.y;
                        const double lx = r[0] * wx + r[3] * wy, ly = r[1] * wx + r[4] * wy;
                        const double margin = move + 1e-9 * (1 + std::fabs(px) + std::fabs(py) + std::fabs(o.pose.pos.x) +
                                                             std::fabs(o.pose.pos.y) + o.half.x + o.half.y);
                        const double ex = std::fabs(lx) - o.half.x, ey = std::fabs(ly) - o.half.y;
                        const double out = std::hypot(std::max(ex, 0.0), std::max(ey, 0.0));
                        if ((ex <= -margin && ey <= -margin) || out <= body[i].radius - margin) fl.hit[c] = 1;
                    }
                }
            }
            any = any || fl.hit[c];
        }
        if (any) first_link[li] = std::move(fl);
    }
}

}  // namespace qs
