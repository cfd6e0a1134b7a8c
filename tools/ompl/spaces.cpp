#include "tools/ompl/spaces.hpp"

#include <memory>

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/spaces/SE3StateSpace.h>

#include "engine/core/space.hpp"

namespace qs::ompl_bridge {

namespace {

namespace ob = ompl::base;

std::size_t base_stride(BaseMode base) {
    switch (base) {
        case BaseMode::None: return 0;
        case BaseMode::R2: return 2;
        case BaseMode::SE2: return 3;
        case BaseMode::R3: return 3;
        case BaseMode::SE3: return 7;
    }
    return 0;
}

const char* base_name(BaseMode base) {
    switch (base) {
        case BaseMode::None: return "fixed base";
        case BaseMode::R2: return "R2";
        case BaseMode::SE2: return "SE2";
        case BaseMode::R3: return "R3";
        case BaseMode::SE3: return "SE3";
    }
    return "?";
}

std::string joint_name(const Model& model, std::size_t coordinate) {
    const Chain& c = model.chain;
    for (std::size_t j = 0; j < c.links(); ++j)
        if (c.joint_coordinate[j] == static_cast<std::int16_t>(coordinate)) return c.link_name[j];
    // Appended, not `"#" + std::to_string(...)`: that trips a GCC 12 -Wrestrict false positive.
    std::string name = "#";
    name += std::to_string(coordinate);
    return name;
}

// Bounds over storage coordinates [first, first + n) of the level.
Expected<ob::RealVectorBounds, std::string> bounds(const Model& model, const Level& level,
                                                   std::size_t first, std::size_t n) {
    ob::RealVectorBounds b(static_cast<unsigned int>(n));
    for (std::size_t i = 0; i < n; ++i) {
        const double lo = level.lower[first + i], hi = level.upper[first + i];
        if (!(hi > lo)) {
            const std::size_t joint_first = base_stride(level.base);
            const std::string what = first + i >= joint_first
                                         ? "the joint of link " + joint_name(model, first + i - joint_first)
                                         : "base coordinate " + std::to_string(first + i);
            return fail("level " + level.name + ": " + what +
                        " has an empty range; OMPL's quotient spaces need every bound to have "
                        "non-zero measure");
        }
        b.setLow(static_cast<unsigned int>(i), lo);
        b.setHigh(static_cast<unsigned int>(i), hi);
    }
    return b;
}

Expected<ob::StateSpacePtr, std::string> joint_space(const Model& model, const Level& level) {
    const std::size_t first = base_stride(level.base);
    auto b = bounds(model, level, first, level.joint_dofs);
    if (!b) return fail(b.error());
    auto space = std::make_shared<ob::RealVectorStateSpace>(level.joint_dofs);
    space->setBounds(*b);
    return space;
}

const ob::RealVectorStateSpace::StateType* joints_of(const Level& level, const ob::State* s) {
    if (level.base == BaseMode::None) return s->as<ob::RealVectorStateSpace::StateType>();
    return s->as<ob::CompoundState>()->as<ob::RealVectorStateSpace::StateType>(1);
}

ob::RealVectorStateSpace::StateType* joints_of(const Level& level, ob::State* s) {
    if (level.base == BaseMode::None) return s->as<ob::RealVectorStateSpace::StateType>();
    return s->as<ob::CompoundState>()->as<ob::RealVectorStateSpace::StateType>(1);
}

// The SE(2) / SE(3) part: the whole state without joints, the first component with them.
template <class T>
const T* base_of(const Level& level, const ob::State* s) {
    if (level.joint_dofs == 0) return s->as<T>();
    return s->as<ob::CompoundState>()->as<T>(0);
}
template <class T>
T* base_of(const Level& level, ob::State* s) {
    if (level.joint_dofs == 0) return s->as<T>();
    return s->as<ob::CompoundState>()->as<T>(0);
}

}  // namespace

Expected<ob::StateSpacePtr, std::string> make_space(const Model& model, const Level& level) {
    // qsplan wraps a continuous joint's coordinate; OMPL's R^n would not.
    const Metric metric = metric_for(level);
    const std::size_t first = base_stride(level.base);
    for (std::size_t j = 0; j < level.joint_dofs; ++j)
        if (metric.kind[first + j] == CoordKind::Wrapped)
            return fail("level " + level.name + ": the joint of link " + joint_name(model, j) +
                        " is continuous; OMPL 1.5's quotient-space "
                        "projections cannot express SO(2) inside R^n, so the OMPL comparison "
                        "supports only bounded revolute joints");

    switch (level.base) {
        case BaseMode::None: {
            if (level.joint_dofs == 0)
                return fail("level " + level.name + " has no degrees of freedom");
            return joint_space(model, level);
        }
        case BaseMode::R2:
        case BaseMode::R3: {
            if (level.joint_dofs != 0)
                return fail("level " + level.name + ": a position level with joints has no OMPL form");
            const std::size_t n = first;
            auto b = bounds(model, level, 0, n);
            if (!b) return fail(b.error());
            auto space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned int>(n));
            space->setBounds(*b);
            return space;
        }
        case BaseMode::SE2:
        case BaseMode::SE3: {
            const bool planar = level.base == BaseMode::SE2;
            auto b = bounds(model, level, 0, planar ? 2 : 3);
            if (!b) return fail(b.error());
            ob::StateSpacePtr base;
            if (planar) {
                auto se2 = std::make_shared<ob::SE2StateSpace>();
                se2->setBounds(*b);
                base = se2;
            } else {
                auto se3 = std::make_shared<ob::SE3StateSpace>();
                se3->setBounds(*b);
                base = se3;
            }
            if (level.joint_dofs == 0) return base;
            auto joints = joint_space(model, level);
            if (!joints) return fail(joints.error());
            // Exactly two parts: `SE2 + R^n` would flatten into three and OMPL would reject it.
            auto compound = std::make_shared<ob::CompoundStateSpace>();
            compound->addSubspace(base, 1.0);
            compound->addSubspace(*joints, 1.0);
            compound->lock();
            return ob::StateSpacePtr(compound);
        }
    }
    return fail(std::string("unknown base mode"));
}

void to_storage(const Level& level, const ob::State* state, double* out) {
    std::size_t c = 0;
    switch (level.base) {
        case BaseMode::None: break;
        case BaseMode::R2:
        case BaseMode::R3: {
            const auto* v = state->as<ob::RealVectorStateSpace::StateType>();
            for (; c < level.stride; ++c) out[c] = v->values[c];
            return;
        }
        case BaseMode::SE2: {
            const auto* s = base_of<ob::SE2StateSpace::StateType>(level, state);
            out[0] = s->getX();
            out[1] = s->getY();
            out[2] = s->getYaw();
            c = 3;
            break;
        }
        case BaseMode::SE3: {
            const auto* s = base_of<ob::SE3StateSpace::StateType>(level, state);
            const auto& r = s->rotation();
            out[0] = s->getX();
            out[1] = s->getY();
            out[2] = s->getZ();
            out[3] = r.x;
            out[4] = r.y;
            out[5] = r.z;
            out[6] = r.w;
            c = 7;
            break;
        }
    }
    if (level.joint_dofs == 0) return;
    const auto* j = joints_of(level, state);
    for (std::size_t i = 0; i < level.joint_dofs; ++i) out[c + i] = j->values[i];
}

void from_storage(const Level& level, const double* q, ob::State* state) {
    std::size_t c = 0;
    switch (level.base) {
        case BaseMode::None: break;
        case BaseMode::R2:
        case BaseMode::R3: {
            auto* v = state->as<ob::RealVectorStateSpace::StateType>();
            for (; c < level.stride; ++c) v->values[c] = q[c];
            return;
        }
        case BaseMode::SE2: {
            auto* s = base_of<ob::SE2StateSpace::StateType>(level, state);
            s->setXY(q[0], q[1]);
            s->setYaw(wrap_angle(q[2]));  // OMPL's SO(2) is [-pi, pi): a file's 180 deg is -pi there
            c = 3;
            break;
        }
        case BaseMode::SE3: {
            auto* s = base_of<ob::SE3StateSpace::StateType>(level, state);
            s->setXYZ(q[0], q[1], q[2]);
            auto& r = s->rotation();
            r.x = q[3];
            r.y = q[4];
            r.z = q[5];
            r.w = q[6];
            c = 7;
            break;
        }
    }
    if (level.joint_dofs == 0) return;
    auto* j = joints_of(level, state);
    for (std::size_t i = 0; i < level.joint_dofs; ++i) j->values[i] = q[c + i];
}

Expected<void, std::string> check_sequence(const Model& model, const std::vector<std::uint16_t>& levels) {
    if (levels.empty()) return fail(std::string("the sequence is empty"));
    for (auto index : levels)
        if (index >= model.levels.size()) return fail("level index " + std::to_string(index) + " out of range");
    if (!model.levels[levels.back()].full)
        return fail("the sequence must end with the full robot (" + model.full_level().name + ")");
    for (std::size_t k = 1; k < levels.size(); ++k) {
        const Level& lo = model.levels[levels[k - 1]];
        const Level& hi = model.levels[levels[k]];
        bool ok = false;
        switch (hi.base) {
            case BaseMode::None: ok = lo.base == BaseMode::None && lo.joint_dofs < hi.joint_dofs; break;
            case BaseMode::SE2:
            case BaseMode::SE3: {
                const BaseMode position = hi.base == BaseMode::SE2 ? BaseMode::R2 : BaseMode::R3;
                // SE(n) -> R^n drops the rotation; SE(n) x R^m -> SE(n) x R^k drops joints.
                ok = lo.base == position || (lo.base == hi.base && lo.joint_dofs < hi.joint_dofs);
                break;
            }
            case BaseMode::R2:
            case BaseMode::R3: ok = false; break;
        }
        if (!ok)
            return fail("OMPL's QuotientSpace cannot project level " + hi.name + " (" + base_name(hi.base) +
                        " + " + std::to_string(hi.joint_dofs) + " joints) onto level " + lo.name + " (" +
                        base_name(lo.base) + " + " + std::to_string(lo.joint_dofs) + " joints)");
    }
    return {};
}

}  // namespace qs::ompl_bridge
