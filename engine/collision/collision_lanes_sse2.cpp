// The lane path for SSE2, 2 lanes: the default build's instruction set: every x86-64 has SSE2.
#define QS_LANES 2
#define QS_LANES_ENTRY first_sse2
#define QS_LANES_ALL_ENTRY all_sse2
#include "engine/collision/collision_lanes_impl.hpp"
