// The lane path for AVX512, 8 lanes: built with -mavx512f (engine/CMakeLists.txt); entered only when the CPU has AVX-512F.
#define QS_LANES 8
#define QS_LANES_ENTRY first_avx512
#define QS_LANES_ALL_ENTRY all_avx512
#include "engine/collision/collision_lanes_impl.hpp"
