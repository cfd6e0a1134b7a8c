#pragma once
// The base of a fiber sample: where GrowQRRT on level k takes its point of level k-1.
//   Vertex: a live node of tree k-1, uniformly (the paper's text, Algorithm 5, and OMPL 1.5.2's
//           QRRT: QRRTImpl::sampleQuotient overrides its base class with boost::random_vertex).
//   Edge:   a live non-root node n uniformly, then a uniform point u ~ U[0,1) along its tree
//           edge parent(n) -> n, as OMPL 1.5.2's QuotientSpaceGraph::sampleQuotient does for the
//           graphs that do not override it (boost::random_edge, interpolate(from, to, s)); the
//           root alone while the tree has no edge. The bases then cover the lower tree's edges,
//           not only its finitely many vertices.
// Both draw only from `rng`, so a seed still names one plan.
#include "engine/core/model.hpp"
#include "engine/core/setting_names.hpp"
#include "engine/core/rng.hpp"
#include "engine/core/space.hpp"
#include "engine/planner/tree.hpp"

namespace qs {

// A uniformly chosen live node of `tree` (its root when all others are dead).
[[nodiscard]] std::uint32_t random_live(const Tree& tree, Rng& rng);

// The base configuration (tree.stride() doubles): either a node's configuration in `tree`, or
// `scratch` (tree.stride() doubles) holding the point on an edge. `m` is the tree level's metric.
[[nodiscard]] const double* sample_fiber_base(const Tree& tree, const Metric& m, FiberBase mode, Rng& rng, double* scratch);

}  // namespace qs
