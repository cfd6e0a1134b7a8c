#pragma once
// Restarts on the universal schedule of Luby, Sinclair and Zuckerman ("Optimal speedup of Las
// Vegas algorithms", 1993): run i (1-based) gets luby(i) x unit iterations, with
//   luby = 1, 1, 2, 1, 1, 2, 4, 1, 1, 2, 1, 1, 2, 4, 8, ...
// For any run-time distribution its expected time is within a logarithmic factor of the best
// fixed cut-off's, which matters for QRRT: its run times are heavy-tailed (a run solves in
// seconds or stalls), and Wedge and Branicky (2008) measured the same for RRT. The unit counts
// iterations, not seconds, so that a restarted run is still named by its seed.
//
// Seeds: restart r (0-based) plans with restart_seed(seed, r). Restart 0 keeps the seed itself,
// so a run that solves within its first budget is the run without restarts; restart r > 0 takes
// splitmix64's finaliser of seed + r x 0x9e3779b97f4a7c15 (the golden-ratio increment), which
// differs from the seed and from every other restart's for any seed in practice.
#include <cstdint>

namespace qs {

// luby(i) for i >= 1 (luby(0) is taken as 1). Saturates at 2^63.
[[nodiscard]] constexpr std::uint64_t luby(std::uint64_t i) {
    if (i == 0) i = 1;
    // With 2^(k-1) <= i < 2^k: i == 2^k - 1 gives 2^(k-1); else recur on i - (2^(k-1) - 1).
    for (;;) {
        int k = 1;
        while (k < 64 && (std::uint64_t{1} << k) - 1 < i) ++k;
        if (k >= 64) return std::uint64_t{1} << 63;
        if ((std::uint64_t{1} << k) - 1 == i) return std::uint64_t{1} << (k - 1);
        i -= (std::uint64_t{1} << (k - 1)) - 1;
    }
}

// The iteration budget of restart r (0-based): luby(r + 1) x unit, saturating.
[[nodiscard]] constexpr std::uint64_t luby_budget(std::uint64_t restart, std::uint64_t unit) {
    const std::uint64_t l = luby(restart + 1);
    if (unit != 0 && l > UINT64_MAX / unit) return UINT64_MAX;
    return l * unit;
}

[[nodiscard]] constexpr std::uint64_t restart_seed(std::uint64_t seed, std::uint64_t restart) {
    if (restart == 0) return seed;
    std::uint64_t z = seed + restart * 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static_assert(luby(1) == 1 && luby(2) == 1 && luby(3) == 2 && luby(4) == 1 && luby(5) == 1 && luby(6) == 2 &&
              luby(7) == 4 && luby(8) == 1 && luby(14) == 4 && luby(15) == 8);

}  // namespace qs
