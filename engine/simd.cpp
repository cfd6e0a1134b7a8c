#include "engine/simd.hpp"

#include <cstdlib>
#include <cstring>
#include <initializer_list>

namespace qs {

bool simd_supported(SimdIsa isa) {
    switch (isa) {
        case SimdIsa::Scalar:
        case SimdIsa::Sse2: return true;
#ifdef QS_WIDE_LANES
        case SimdIsa::Avx2: return __builtin_cpu_supports("avx2");
        case SimdIsa::Avx512: return __builtin_cpu_supports("avx512f");
#endif
        default: return false;
    }
}

const char* simd_name(SimdIsa isa) {
    switch (isa) {
        case SimdIsa::Scalar: return "scalar";
        case SimdIsa::Sse2: return "sse2";
        case SimdIsa::Avx2: return "avx2";
        case SimdIsa::Avx512: return "avx512";
    }
    return "?";
}

namespace {

// The instruction set QS_SIMD names when the CPU has it, else `otherwise`.
SimdIsa forced_simd(SimdIsa otherwise) {
    if (const char* want = std::getenv("QS_SIMD"))
        for (SimdIsa i : {SimdIsa::Scalar, SimdIsa::Sse2, SimdIsa::Avx2, SimdIsa::Avx512})
            if (std::strcmp(want, simd_name(i)) == 0 && simd_supported(i)) return i;
    return otherwise;
}

}  // namespace

SimdIsa default_simd() {
    static const SimdIsa chosen = [] {
        // AVX2 even where AVX-512 runs: on the AMD EPYC (Zen 4) this was measured on, 8 lanes
        // were slower than 4 on every bundled robot (a 512-bit operation costs two 256-bit ones
        // there, and a batch that stops at a hit wastes more of 8 lanes than of 4).
        // QS_SIMD=avx512 selects them.
        // Without AVX2 the scalar path: SSE2's 2 lanes ran more instructions per configuration
        // than it on every bundled robot (QS_SIMD=sse2 still selects them).
        const SimdIsa best = simd_supported(SimdIsa::Avx2) ? SimdIsa::Avx2 : SimdIsa::Scalar;
        return forced_simd(best);
    }();
    return chosen;
}

SimdIsa default_simd_every() {
    // No hit ends an every-verdict batch, so none of the 8 lanes is wasted past one: on the
    // 2-core AMD EPYC (family 26) of the 2026-12-14 measurements, collisions() ran faster in 8
    // lanes than in 4 on every bundled robot (spatial_snake.qs ~150 -> ~134 ns a configuration,
    // kuka_iiwa.qs ~176 -> ~111), while first_collision's sweeps did not (BENCHMARKS.md).
    static const SimdIsa chosen = forced_simd(simd_supported(SimdIsa::Avx512) ? SimdIsa::Avx512 : default_simd());
    return chosen;
}

}  // namespace qs
