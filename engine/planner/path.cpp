#include "engine/planner/path.hpp"

#include <algorithm>
#include <cassert>

namespace qs {

void extract_path(const Tree& tree, std::uint32_t node, std::vector<double>& out) {
    const std::size_t stride = tree.stride();
    std::size_t count = 0;
    for (std::uint32_t n = node; n != kNoParent; n = tree.parent(n)) ++count;
    out.resize(count * stride);
    std::size_t slot = count;
    for (std::uint32_t n = node; n != kNoParent; n = tree.parent(n)) {
        --slot;
        const double* q = tree.config(n);
        std::copy(q, q + stride, out.begin() + static_cast<std::ptrdiff_t>(slot * stride));
    }
}

double path_length(const Metric& m, std::span<const double> path) {
    const std::size_t stride = m.stride();
    double total = 0;
    for (std::size_t k = stride; k + stride <= path.size(); k += stride)
        total += distance(m, path.data() + k - stride, path.data() + k);
    return total;
}

namespace detail {

void arc_lengths(const Metric& m, std::span<const double> path, std::vector<double>& cum) {
    const std::size_t stride = m.stride();
    const std::size_t n = path.size() / stride;
    cum.resize(n);
    cum[0] = 0;
    for (std::size_t k = 1; k < n; ++k)
        cum[k] = cum[k - 1] + distance(m, path.data() + (k - 1) * stride, path.data() + k * stride);
}

std::size_t locate(const std::vector<double>& cum, double s, double& t) {
    assert(cum.size() >= 2);
    // The last k with cum[k] <= s, limited to the last segment.
    auto it = std::upper_bound(cum.begin(), cum.end(), s);
    std::size_t k = it == cum.begin() ? 0 : static_cast<std::size_t>(it - cum.begin()) - 1;
    k = std::min(k, cum.size() - 2);
    const double len = cum[k + 1] - cum[k];
    t = len > 0 ? std::clamp((s - cum[k]) / len, 0.0, 1.0) : 0.0;
    return k;
}

}  // namespace detail

}  // namespace qs
