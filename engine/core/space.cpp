#include "engine/core/space.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace qs {

namespace {

void add_block(Metric& m, double weight, bool quat) {
    m.block_weight.push_back(weight);
    m.block_is_quat.push_back(quat ? 1 : 0);
}

void add_coord(Metric& m, CoordKind kind, double lo, double hi) {
    m.kind.push_back(kind);
    m.block.push_back(static_cast<std::uint8_t>(m.block_weight.size() - 1));
    m.lower.push_back(lo);
    m.upper.push_back(hi);
}

// Metric::layout, joints_begin and joints_wrap for the blocks metric_for has just laid out.
void set_layout(Metric& m, const Level& level) {
    const auto stride = static_cast<std::uint32_t>(m.stride());
    m.joints_begin = stride - static_cast<std::uint32_t>(level.joint_dofs);
    for (std::size_t k = m.joints_begin; k < stride; ++k) m.joints_wrap = m.joints_wrap || m.kind[k] == CoordKind::Wrapped;
    const bool joints = level.joint_dofs > 0;
    switch (level.base) {
        case BaseMode::None: m.layout = joints ? MetricLayout::Joints : MetricLayout::Generic; break;
        case BaseMode::R2: m.layout = joints ? MetricLayout::R2 : MetricLayout::Joints; break;
        case BaseMode::R3: m.layout = joints ? MetricLayout::R3 : MetricLayout::Joints; break;
        case BaseMode::SE2: m.layout = MetricLayout::SE2; break;
        case BaseMode::SE3: m.layout = MetricLayout::SE3; break;
    }
    if (m.layout == MetricLayout::Joints) m.joints_begin = 0;  // one block: the base's, or the joints'
    if (m.layout == MetricLayout::Generic) m.joints_begin = stride, m.joints_wrap = false;
}

}  // namespace

double wrap_angle(double a) {
    if (a >= -kPi && a < kPi) return a;
    // Differences of two wrapped angles land within one turn of the range: no fmod needed.
    if (a >= kPi && a < 3 * kPi) return a - 2 * kPi;
    if (a < -kPi && a >= -3 * kPi) return a + 2 * kPi;
    double w = std::fmod(a + kPi, 2 * kPi);
    if (w < 0) w += 2 * kPi;
    return w - kPi;
}

std::string space_name(const Level& level) {
    std::string base;
    switch (level.base) {
        case BaseMode::None: break;
        case BaseMode::R2: base = "R^2"; break;
        case BaseMode::SE2: base = "SE(2)"; break;
        case BaseMode::R3: base = "R^3"; break;
        case BaseMode::SE3: base = "SE(3)"; break;
    }
    if (level.joint_dofs == 0) return base.empty() ? "R^0" : base;
    const std::string joints = "R^" + std::to_string(level.joint_dofs);
    return base.empty() ? joints : base + " x " + joints;
}

Metric metric_for(const Level& level) {
    assert(level.lower.size() == level.stride && level.upper.size() == level.stride);
    assert(level.continuous.empty() || level.continuous.size() == level.joint_dofs);
    Metric m;
    std::size_t c = 0;
    const auto linear = [&](std::size_t n) {
        for (std::size_t i = 0; i < n; ++i, ++c) add_coord(m, CoordKind::Linear, level.lower[c], level.upper[c]);
    };
    switch (level.base) {
        case BaseMode::None: break;
        case BaseMode::R2: add_block(m, 1, false); linear(2); break;
        case BaseMode::R3: add_block(m, 1, false); linear(3); break;
        case BaseMode::SE2:
            add_block(m, 1, false); linear(2);
            add_block(m, 0.5, false);
            add_coord(m, CoordKind::Wrapped, -kPi, kPi); ++c;
            break;
        case BaseMode::SE3:
            add_block(m, 1, false); linear(3);
            add_block(m, 1, true);
            for (int i = 0; i < 4; ++i, ++c) add_coord(m, CoordKind::Quat, -1, 1);
            break;
    }
    if (level.joint_dofs > 0) {
        add_block(m, 1, false);
        for (std::size_t j = 0; j < level.joint_dofs; ++j, ++c) {
            // Only continuous joints wrap: a revolute joint's limits are stops, whatever they span.
            const bool wraps = !level.continuous.empty() && level.continuous[j] != 0;
            add_coord(m, wraps ? CoordKind::Wrapped : CoordKind::Linear, level.lower[c], level.upper[c]);
        }
    }
    assert(c == level.stride);

    // Extent per block, as OMPL: R^n the diagonal of its bounds, SO(2) pi, SO(3) pi/2.
    std::vector<double> sq(m.block_weight.size(), 0.0);
    for (std::size_t i = 0; i < m.kind.size(); ++i) {
        if (m.kind[i] == CoordKind::Quat) continue;
        const double span = m.kind[i] == CoordKind::Wrapped ? kPi : m.upper[i] - m.lower[i];
        sq[m.block[i]] += span * span;
    }
    for (std::size_t b = 0; b < sq.size(); ++b)
        m.extent += m.block_weight[b] * (m.block_is_quat[b] ? kPi / 2 : std::sqrt(sq[b]));
    m.euclidean = m.block_weight.size() == 1 && m.block_weight[0] == 1 && !m.block_is_quat[0] &&
                  std::all_of(m.kind.begin(), m.kind.end(), [](CoordKind k) { return k == CoordKind::Linear; });
    set_layout(m, level);
    return m;
}

double distance(const Metric& m, const double* a, const double* b) {
    const std::size_t n = m.kind.size();
    if (m.euclidean) {
        // The loop below for one block of weight 1: 0 + 1 * sqrt(sum) is sqrt(sum), bit for bit.
        double sum = 0;
        for (std::size_t i = 0; i < n; ++i) {
            const double d = b[i] - a[i];
            sum += d * d;
        }
        return std::sqrt(sum);
    }
    // Blocks are contiguous runs of coordinates, so one pass accumulates each block in turn.
    double total = 0;
    std::size_t i = 0;
    while (i < n) {
        const std::uint8_t blk = m.block[i];
        if (m.block_is_quat[blk]) {
            total += m.block_weight[blk] * quat_angle(a + i, b + i);
            i += 4;
            continue;
        }
        double sum = 0;
        for (; i < n && m.block[i] == blk; ++i) {
            const double d = m.kind[i] == CoordKind::Wrapped ? wrap_angle(b[i] - a[i]) : b[i] - a[i];
            sum += d * d;
        }
        total += m.block_weight[blk] * std::sqrt(sum);
    }
    return total;
}

void interpolate(const Metric& m, const double* a, const double* b, double t, double* out) {
    std::size_t i = 0;
    const std::size_t n = m.kind.size();
    if (m.euclidean) {
        for (; i < n; ++i) out[i] = a[i] + t * (b[i] - a[i]);
        return;
    }
    while (i < n) {
        switch (m.kind[i]) {
            case CoordKind::Linear: out[i] = a[i] + t * (b[i] - a[i]); ++i; break;
            case CoordKind::Wrapped: out[i] = wrap_angle(a[i] + t * wrap_angle(b[i] - a[i])); ++i; break;
            case CoordKind::Quat: {
                double d = a[i] * b[i] + a[i + 1] * b[i + 1] + a[i + 2] * b[i + 2] + a[i + 3] * b[i + 3];
                const double sign = d < 0 ? -1.0 : 1.0;
                d = std::fabs(d);
                double wa, wb;
                if (d > 1.0 - 1e-9) {
                    wa = 1 - t;
                    wb = t;
                } else {
                    const double theta = std::acos(d), s = std::sin(theta);
                    wa = std::sin((1 - t) * theta) / s;
                    wb = std::sin(t * theta) / s;
                }
                double len = 0;
                for (int k = 0; k < 4; ++k) {
                    out[i + k] = wa * a[i + k] + sign * wb * b[i + k];
                    len += out[i + k] * out[i + k];
                }
                len = std::sqrt(len);
                for (int k = 0; k < 4; ++k) out[i + k] /= len;
                i += 4;
                break;
            }
        }
    }
}

}  // namespace qs
