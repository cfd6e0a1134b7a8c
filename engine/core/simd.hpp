#pragma once
// The instruction sets the engine's wide kernels are built for (the collision checker's lane
// path, the nearest index's key kernel) and the run-time choice among them. Only an enum and
// declarations: the wide translation units include this and must instantiate no shared code.
#include <cstdint>

namespace qs {

enum class SimdIsa : std::uint8_t { Scalar, Sse2, Avx2, Avx512 };

// Whether this CPU can run kernels built for `isa` (Scalar and Sse2: always, on x86-64).
[[nodiscard]] bool simd_supported(SimdIsa isa);
// AVX2 where the CPU has it, else Scalar, unless the environment variable QS_SIMD names another
// (scalar, sse2, avx2, avx512; one the CPU lacks is ignored). Read once per process.
[[nodiscard]] SimdIsa default_simd();
// The same for batches that want every configuration's verdict (NativeChecker::collisions):
// AVX-512 where the CPU has it, else default_simd(); QS_SIMD, when it names one, decides both.
[[nodiscard]] SimdIsa default_simd_every();
[[nodiscard]] const char* simd_name(SimdIsa isa);

}  // namespace qs
