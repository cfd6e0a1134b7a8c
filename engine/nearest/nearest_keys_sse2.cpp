// The key kernel for the default build's instruction set (SSE2 on x86-64), 4 floats per register.
#define QS_KEY_LANES 4
#define QS_KEYS_ENTRY keys_sse2
#include "engine/nearest/nearest_keys_impl.hpp"
