#pragma once
// Exact nearest neighbour of a planner tree under a level's metric (engine/core/space.hpp).
//
// An incremental bucketed kd-tree over the storage coordinates. It indexes the tree's own
// configuration buffer (stride doubles per node id), reading through the vector on every call, so
// the vector may grow and reallocate between calls (a node's coordinates must not change once
// inserted). On joint-only, SE(2) and SE(3) levels without wrapped joints (the arms, the KUKA,
// the snakes) the leaves also keep a float copy of their nodes' coordinates, SoA, for a
// vectorised filter (4 x stride bytes per slot: a float lower bound of each distance), and
// while a joint-only tree is small (up to 16 or 64 x stride^2 ids) a query scans one flat float copy
// of all nodes with that filter instead of walking the kd-tree (see nearest.cpp). Leaves are
// fixed-capacity buckets split at the median of their widest weighted coordinate; a subtree that
// becomes unbalanced (a child holding more than 3/4 of it) is rebuilt at medians, so the depth
// stays logarithmic whatever the insertion order (a tree advancing along a corridor inserts in
// sorted order). Every kd node keeps the bounding box of the points below it (an arc for wrapped
// angles, which may span the seam), so a query far from the tree, as most RRT samples are, prunes
// whole subtrees by the metric's lower bound over a box (wrapped angles and the sign ambiguity of
// quaternions included). Leaves are scanned by a distance kernel specialised once per metric
// layout: a lower bound for every node of the leaf first (vectorised, no sqrt or acos), then
// qs::distance, with its exact operations, for the few nodes the bound cannot reject.
//
// The result is exactly the node that minimises qs::distance (ties: the lowest id); pruning keeps
// a tiny safety margin for rounding (see nearest.cpp), which costs no measurable speed.
// Not thread-safe for concurrent insert/erase; concurrent nearest() calls on an unchanging index
// are safe (queries allocate nothing and keep their state on the stack).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/nearest/nearest_keys.hpp"
#include "engine/core/simd.hpp"
#include "engine/core/space.hpp"

namespace qs {

class NearestIndex {
public:
    // `points` holds metric.stride() doubles per id and must outlive the index (the metric is copied).
    NearestIndex(const Metric& metric, const std::vector<double>* points);

    void reserve(std::size_t nodes);
    // Ids arrive in increasing order 0, 1, 2, ...; the id's coordinates must already be stored.
    void insert(std::uint32_t id);
    // Lazy: the node stays in its bucket and queries skip it. Erasing twice is harmless.
    void erase(std::uint32_t id);
    // The live node nearest to q (stride doubles), -1 when there is none.
    [[nodiscard]] std::int64_t nearest(const double* q) const;
    [[nodiscard]] std::size_t size() const { return inserted_ - erased_; }  // live nodes
    [[nodiscard]] std::size_t memory_bytes() const;  // the index's own heap and object bytes
    // Longest root-to-leaf path, for tests and benchmarks.
    [[nodiscard]] std::size_t depth() const;
    void clear();
    // The flat scan's key kernel (joint-only levels): Avx2 where the CPU has it, else the
    // default build's SSE2 (Scalar and Sse2 both select it); false, and no change, for an
    // instruction set the CPU lacks or with no kernel of its own. Answers do not depend on it;
    // how far the flat scan reaches does.
    bool set_simd(SimdIsa isa);
    [[nodiscard]] SimdIsa simd() const { return isa_; }

    static constexpr std::uint32_t kBucket = 32;     // ids per leaf (BENCHMARKS.md, "Nearest neighbours")
    // Joint-only levels: up to flat_max_ inserted ids (erased ones included; 64 x stride^2 with
    // the AVX2 kernel, 16 x stride^2 with SSE2, at most kFlatMax), queries scan the flat float
    // copy instead of the kd-tree.
    static constexpr std::uint32_t kFlatMax = 4096;
    static constexpr std::size_t kMaxDepth = 128;    // > the balanced depth for 2^32 ids

private:
    struct Node {  // 24 bytes, plus its box in boxes_
        double split = 0;
        std::uint32_t child[2] = {0, 0};  // a leaf's child[0] is its bucket
        std::uint32_t count = 0;          // ids below, erased ones included
        std::uint16_t dim = 0;            // kLeaf for a leaf
    };
    static constexpr std::uint16_t kLeaf = 0xffff;
    static constexpr std::uint32_t kNone = 0xffffffff;

    // The metric's shape, for the specialised kernels (nearest.cpp); Generic covers any other.
    enum class Layout : std::uint8_t { Joints, R2, R3, SE2, SE3, Generic };

    [[nodiscard]] double coord(const double* pts, std::uint32_t id, std::size_t k) const;
    [[nodiscard]] float* box(std::uint32_t node) { return boxes_.data() + static_cast<std::size_t>(node) * 2 * stride_; }
    std::uint32_t new_node();
    std::uint32_t new_bucket();
    void put(std::uint32_t bucket, std::uint32_t slot, std::uint32_t id);
    void put_floats(float* slot, std::uint32_t id);  // slot: row 0 of a chunk of kBucket floats a row
    [[nodiscard]] bool flat() const { return flat_live_; }
    void drop_flat();  // the tree outgrew the flat copy: free it for good (until clear())
    void set_box(std::uint32_t node, const std::uint32_t* first, const std::uint32_t* last);
    void grow_box(std::uint32_t node, std::uint32_t id);
    std::uint32_t build(std::uint32_t* first, std::uint32_t* last);
    void rebuild(const std::uint32_t* path, std::size_t at, std::uint32_t extra_id);
    template <class K> [[nodiscard]] std::int64_t search(const K& kernel, const double* q) const;

    Metric metric_;
    const std::vector<double>* points_;
    std::size_t stride_;
    double slack_abs_;  // see nearest.cpp
    Layout layout_ = Layout::Generic;
    bool joints_wrap_ = false;  // a wrapped coordinate in the joint block
    std::uint32_t joints_begin_ = 0;

    // Per-block layout of the metric, for the generic bound.
    std::vector<std::uint32_t> block_begin_, block_end_;
    std::vector<std::uint8_t> wrapped_;  // per coordinate

    std::vector<Node> nodes_;
    std::vector<float> boxes_;               // per node: stride lows, then stride highs (outward-rounded)
    std::vector<std::uint32_t> bucket_ids_;  // kBucket slots per bucket
    // Joint-only levels without wrapped joints: each bucket's coordinates as floats, SoA (stride
    // rows of kBucket), for the leaf filter (nearest.cpp, JointsFloat).
    std::vector<float> bucket_f_;
    bool float_layout_ = false;  // bucket_f_ is kept: joint-only levels, SE(2) and SE(3) without wrapped joints
    bool flat_layout_ = false;   // joint-only levels without wrapped joints: the flat scan and JointsFloat
    bool float_ok_ = false;  // no coordinate beyond the filter's range so far
    double float_abs_max_ = 0;  // the largest |coordinate| in the float copy (PoseFilter's M)
    // While flat(): every inserted id's floats, in chunks laid out as buckets (id i in chunk
    // i / kBucket, slot i % kBucket); an erased id's are +infinity. Freed once the tree outgrows it.
    std::vector<float> flat_;
    std::uint32_t flat_max_ = 0;  // set by set_simd
    bool flat_live_ = false;      // flat_ holds every inserted id
    nearest_keys::Fn keys_ = nullptr;
    SimdIsa isa_ = SimdIsa::Sse2;
    std::vector<std::uint32_t> free_nodes_, free_buckets_;
    std::vector<std::uint64_t> erased_bits_;
    std::uint32_t root_ = kNone;
    std::size_t inserted_ = 0, erased_ = 0;

    // Insert-time scratch (reused, so inserts allocate only while the index grows).
    std::vector<std::uint32_t> scratch_ids_;
};

// Reference for tests: the nearest of ids 0..count-1 by scanning them all (ties: lowest id).
[[nodiscard]] std::int64_t nearest_brute_force(const Metric& metric, const std::vector<double>& points,
                                               std::size_t count, const double* q);

}  // namespace qs
