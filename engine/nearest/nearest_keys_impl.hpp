// The key kernel's body (see nearest_keys.hpp), included by nearest_keys_{sse2,avx2}.cpp with
// QS_KEY_LANES (floats per register) and QS_KEYS_ENTRY (the entry point's name) defined.
// Everything but the entry point lives in an anonymous namespace, and no std:: template is used,
// so each unit keeps its own copy, built for its own instruction set.
#include <cstring>

#include "engine/nearest/nearest_keys.hpp"

namespace qs::nearest_keys {
namespace {

constexpr int kW = QS_KEY_LANES;
constexpr int kGroups = static_cast<int>(kChunk) / kW;  // registers per chunk row
using vf = float __attribute__((vector_size(4 * kW)));
using vi = int __attribute__((vector_size(4 * kW)));

// acc[j] += sum_k (row_k - q_k)^2 over a chunk's first groups of kW slots. G: kGroups, fixed so
// that a full chunk's loop unrolls, or 0 for `groups` read at run time (a partial last chunk).
template <int G>
[[gnu::always_inline]] inline void accumulate(const float* c, std::size_t n, const float* q, int groups, vf* acc) {
    const int g = G != 0 ? G : groups;
    for (std::size_t k = 0; k < n; ++k) {
        const float* row = c + k * kChunk;
        const float qk = q[k];
        for (int j = 0; j < g; ++j) {
            vf x;
            std::memcpy(&x, row + kW * j, sizeof x);
            const vf d = x - qk;
            acc[j] += d * d;
        }
    }
}

// N: the stride when fixed at compile time (0: `stride`), so that the row loop unrolls.
template <std::size_t N>
float chunks(const float* c, std::uint32_t count, std::size_t stride, const float* q, float* keys,
             std::uint32_t* arg) {
    const std::size_t n = N != 0 ? N : stride;
    // (Scalar operands of vector operations are splat, as GCC and clang define them.)
    const vf inf = vf{} + __builtin_inff();
    vi lane;
    for (int i = 0; i < kW; ++i) lane[i] = i;
    const int last = static_cast<int>(count) - 1;
    vf vmin = inf;
    vi vmin_at = {};
    for (std::uint32_t base = 0; base < count; base += kChunk, c += kChunk * n) {
        // A partial last chunk: its groups of eight slots up to the count only (a tree of a few
        // nodes would otherwise pay for 32).
        const std::uint32_t left = count - base;
        const int groups = left >= kChunk ? kGroups : static_cast<int>((left + 7) / 8) * (8 / kW);
        vf acc[kGroups] = {};
        if (groups == kGroups) accumulate<kGroups>(c, n, q, groups, acc);
        else accumulate<0>(c, n, q, groups, acc);
        for (int j = 0; j < groups; ++j) {
            const vi at = lane + (static_cast<int>(base) + kW * j);
            const vf key = at <= last ? acc[j] : inf;  // slots past the count: never candidates
            std::memcpy(keys + base + kW * j, &key, sizeof key);
            const vi lower = key < vmin;
            vmin = lower ? key : vmin;
            vmin_at = lower ? at : vmin_at;
        }
    }
    float m = vmin[0];
    int at = vmin_at[0];
    for (int i = 1; i < kW; ++i)
        if (vmin[i] < m) {
            m = vmin[i];
            at = vmin_at[i];
        }
    *arg = static_cast<std::uint32_t>(at);
    return m;
}

}  // namespace

float QS_KEYS_ENTRY(const float* c, std::uint32_t count, std::size_t stride, const float* q, float* keys,
                    std::uint32_t* arg) {
    switch (stride) {
        case 1: return chunks<1>(c, count, stride, q, keys, arg);
        case 2: return chunks<2>(c, count, stride, q, keys, arg);
        case 3: return chunks<3>(c, count, stride, q, keys, arg);
        case 4: return chunks<4>(c, count, stride, q, keys, arg);
        case 5: return chunks<5>(c, count, stride, q, keys, arg);
        case 6: return chunks<6>(c, count, stride, q, keys, arg);
        case 7: return chunks<7>(c, count, stride, q, keys, arg);
        case 8: return chunks<8>(c, count, stride, q, keys, arg);
        case 9: return chunks<9>(c, count, stride, q, keys, arg);
        case 10: return chunks<10>(c, count, stride, q, keys, arg);
        case 11: return chunks<11>(c, count, stride, q, keys, arg);
        case 12: return chunks<12>(c, count, stride, q, keys, arg);
        default: return chunks<0>(c, count, stride, q, keys, arg);
    }
}

}  // namespace qs::nearest_keys
