// The key kernel for AVX2, 8 floats per register: built with -mavx2 (engine/CMakeLists.txt);
// entered only when the CPU has AVX2.
#define QS_KEY_LANES 8
#define QS_KEYS_ENTRY keys_avx2
#include "engine/nearest/nearest_keys_impl.hpp"
