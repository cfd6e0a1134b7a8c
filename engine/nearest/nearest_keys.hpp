#pragma once
// The key kernel of qs::NearestIndex's flat scan of small trees (flat_scan.hpp, and
// JointsFilter in float_filters.hpp): for slots stored as floats in chunks of kChunk (stride rows
// of kChunk floats each, a leaf's layout), the keys sum_k (p_k - q_k)^2 in float, k in order, one
// slot per lane. Every build computes the same bits (the same operations per lane, no FMA), so
// the instruction set changes the speed, never the filter's verdicts.
//
// One body (nearest_keys_impl.hpp) is compiled for SSE2 (the default build's instruction set)
// and for AVX2 in its own translation unit, entered only after a run-time CPU check
// (NearestIndex::set_simd, as the collision checker's lane path); the declarations here are
// plain functions over raw pointers, so that unit instantiates no shared inline or template code.
#include <cstddef>
#include <cstdint>

namespace qs::nearest_keys {

inline constexpr std::uint32_t kChunk = 32;

// Writes keys[i] for i < count rounded up to 8 (+infinity past count) and returns the smallest
// key, with a slot holding it in *arg (count >= 1). keys needs room for count rounded up to 8.
using Fn = float (*)(const float* coords, std::uint32_t count, std::size_t stride, const float* q, float* keys,
                     std::uint32_t* arg);

float keys_sse2(const float* coords, std::uint32_t count, std::size_t stride, const float* q, float* keys,
                std::uint32_t* arg);
float keys_avx2(const float* coords, std::uint32_t count, std::size_t stride, const float* q, float* keys,
                std::uint32_t* arg);

}  // namespace qs::nearest_keys
