#pragma once
// The mapping from qsplan's levels to OMPL 1.5 state spaces, built in the exact form from which
// OMPL's QuotientSpace infers its projections (it looks only at the types of two adjacent
// levels):
//   BaseMode None + n joints  -> RealVectorStateSpace(n), the joint limits as bounds
//   R2 / R3                   -> RealVectorStateSpace(2 / 3), the base position bounds
//   SE2 / SE3, no joints      -> SE2StateSpace / SE3StateSpace
//   SE2 / SE3 + n joints      -> CompoundStateSpace of exactly two parts, added with
//                                addSubspace(SE2 or SE3, 1) and addSubspace(R^n, 1)
// The metric of every such space equals qsplan's (engine/core/space.hpp); tests/test_ompl_bridge.cpp
// checks distances, interpolation and extents against each other.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <ompl/base/State.h>
#include <ompl/base/StateSpace.h>

#include "engine/core/expected.hpp"
#include "engine/core/model.hpp"

namespace qs::ompl_bridge {

// A level that OMPL cannot represent is an error that says why: a continuous joint (or a revolute
// joint whose range is the whole circle, which qsplan's metric wraps) needs SO(2) inside R^n,
// which OMPL 1.5's quotient projections cannot express; a bound of zero measure.
[[nodiscard]] Expected<ompl::base::StateSpacePtr, std::string> make_space(const Model& model,
                                                                         const Level& level);

// OMPL state <-> qsplan storage coordinates of `level` (Level::stride doubles, layout as in
// engine/core/model.hpp). `state` must come from the space make_space built for `level`. SE(2) angles
// are wrapped into [-pi, pi), OMPL's bounds; everything else is copied as is.
void to_storage(const Level& level, const ompl::base::State* state, double* out);
void from_storage(const Level& level, const double* q, ompl::base::State* state);

// Checks that OMPL's QuotientSpace infers every projection of the sequence the way qsplan
// projects (a prefix of the joints, the base rotation dropped for R2 / R3).
[[nodiscard]] Expected<void, std::string> check_sequence(const Model& model,
                                                         const std::vector<std::uint16_t>& levels);

}  // namespace qs::ompl_bridge
