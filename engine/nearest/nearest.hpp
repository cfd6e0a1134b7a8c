#pragma once
// Exact nearest neighbour of a planner tree under a level's metric (engine/core/space.hpp).
//
// Contract: nearest(q) returns the live node that minimises qs::distance(metric, q, node), ties
// going to the lowest id; -1 when no node is live. The answer is exact: every shortcut is a lower
// bound with a margin for rounding, and the winner is chosen by qs::distance's own value. The
// index reads the tree's configuration buffer (stride doubles per id) on every call, so the
// vector may grow and reallocate between calls; a node's coordinates must not change once
// inserted. Not thread-safe for concurrent insert/erase; concurrent nearest() calls on an
// unchanging index are safe (queries allocate nothing and keep their state on the stack).
//
// How, one operation a file:
//   kd_tree.cpp        an incremental bucketed kd-tree over the storage coordinates, its boxes
//                      (arcs for wrapped angles) and the scapegoat rebuilds that keep it
//                      logarithmically deep whatever the insertion order;
//   bounds.hpp         the metric's lower bound over a box, with its rounding proof and margin;
//   exact_kernels.hpp  leaf scans in doubles, specialised per Metric::layout;
//   float_filters.hpp  the float copies' filters (joint-only levels; SE(2) and SE(3)) and why
//                      they never reject a nearer node;
//   flat_scan.hpp      small joint-only trees: one scan of a flat float copy instead of the tree;
//   search.cpp         the depth-first search and the choice among the above.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/core/simd.hpp"
#include "engine/core/space.hpp"
#include "engine/nearest/nearest_keys.hpp"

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

    static constexpr std::uint32_t kBucket = 32;     // ids per leaf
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

    // Which float copies the index keeps, and so which filter a query takes (float_filters.hpp).
    // It only moves down: FlatScan to JointsTree when the tree outgrows the flat copy, and any to
    // Exact when a coordinate beyond the filters' range arrives, until clear().
    enum class Floats : std::uint8_t {
        FlatScan,    // joint-only, no wrapped joint: the flat copy of every node, and the leaves'
        JointsTree,  // the same without the flat copy
        Pose,        // SE(2), SE(3) without wrapped joints: the leaves' copies
        Exact,       // none: the double kernels alone
    };

    [[nodiscard]] double coord(const double* pts, std::uint32_t id, std::size_t k) const;
    [[nodiscard]] float* box(std::uint32_t node) { return boxes_.data() + static_cast<std::size_t>(node) * 2 * stride_; }
    [[nodiscard]] bool leaf_floats() const { return floats_ != Floats::Exact; }  // bucket_f_ is kept
    std::uint32_t new_node();
    std::uint32_t new_bucket();
    void put(std::uint32_t bucket, std::uint32_t slot, std::uint32_t id);
    // Writes id's floats at slot (row 0 of a chunk of kBucket floats a row); false when one is
    // beyond the filters' range (and written as 0).
    [[nodiscard]] bool put_floats(float* slot, std::uint32_t id);
    void drop_flat();    // the tree outgrew the flat copy: free it for good (until clear())
    void drop_floats();  // a coordinate beyond the filters' range: free every float copy
    void set_box(std::uint32_t node, const std::uint32_t* first, const std::uint32_t* last);
    void grow_box(std::uint32_t node, std::uint32_t id);
    std::uint32_t build(std::uint32_t* first, std::uint32_t* last);
    void rebuild(const std::uint32_t* path, std::size_t at, std::uint32_t extra_id);
    template <class K> [[nodiscard]] std::int64_t search(const K& kernel, const double* q) const;

    Metric metric_;
    const std::vector<double>* points_;
    std::size_t stride_;
    double slack_abs_;  // see bounds.hpp

    // Per-block layout of the metric, for the generic bound.
    std::vector<std::uint32_t> block_begin_, block_end_;
    std::vector<std::uint8_t> wrapped_;  // per coordinate

    std::vector<Node> nodes_;
    std::vector<float> boxes_;               // per node: stride lows, then stride highs (outward-rounded)
    std::vector<std::uint32_t> bucket_ids_;  // kBucket slots per bucket
    // Unless Floats::Exact: each bucket's coordinates as floats, SoA (stride rows of kBucket).
    std::vector<float> bucket_f_;
    Floats floats_ = Floats::Exact;
    Floats initial_floats_ = Floats::Exact;  // what the metric's layout allows (and clear() restores)
    double float_abs_max_ = 0;  // the largest |coordinate| in the float copy (PoseFilter's M)
    // While FlatScan: every inserted id's floats, in chunks laid out as buckets (id i in chunk
    // i / kBucket, slot i % kBucket); an erased id's are +infinity.
    std::vector<float> flat_;
    std::uint32_t flat_max_ = 0;  // set by set_simd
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
