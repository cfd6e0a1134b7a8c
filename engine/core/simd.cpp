#include "engine/core/simd.hpp"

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
// The instruction set QS_SIMD names, when the CPU has it.
bool from_environment(SimdIsa& isa) {
    if (const char* want = std::getenv("QS_SIMD"))
        for (SimdIsa i : {SimdIsa::Scalar, SimdIsa::Sse2, SimdIsa::Avx2, SimdIsa::Avx512})
            if (std::strcmp(want, simd_name(i)) == 0 && simd_supported(i)) {
                isa = i;
                return true;
            }
    return false;
}
}  // namespace

SimdIsa default_simd() {
    static const SimdIsa chosen = [] {
        // AVX2 even where AVX-512 runs: a batch that stops at a hit wastes more of 8 lanes than
        // of 4, and first_collision's batches mostly stop early (BENCHMARKS.md, "Collision
        // throughput"). QS_SIMD=avx512 selects them.
        // Without AVX2 the scalar path: SSE2's 2 lanes run more instructions per configuration
        // than it (QS_SIMD=sse2 still selects them).
        SimdIsa isa = simd_supported(SimdIsa::Avx2) ? SimdIsa::Avx2 : SimdIsa::Scalar;
        from_environment(isa);
        return isa;
    }();
    return chosen;
}

SimdIsa default_simd_every() {
    static const SimdIsa chosen = [] {
        // No hit ends a batch that wants every verdict, so 8 lanes waste nothing there
        // (BENCHMARKS.md, "Collision throughput").
        SimdIsa isa = simd_supported(SimdIsa::Avx512) ? SimdIsa::Avx512 : default_simd();
        from_environment(isa);
        return isa;
    }();
    return chosen;
}

}  // namespace qs
