// The lane path for AVX2, 4 lanes: built with -mavx2 (engine/CMakeLists.txt); entered only when the CPU has AVX2.
#define QS_LANES 4
#define QS_LANES_ENTRY first_avx2
#define QS_LANES_ALL_ENTRY all_avx2
#include "engine/collision/collision_lanes_impl.hpp"
