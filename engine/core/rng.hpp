#pragma once
// The planner's random numbers: xoshiro256** seeded through splitmix64. Small, fast, and the
// same stream on every platform, so a seed names one plan. Passed explicitly, never global.
#include <cmath>
#include <cstdint>
#include <numbers>

#include "engine/core/math.hpp"

namespace qs {

__extension__ typedef unsigned __int128 RngWide;

class Rng {
public:
    explicit Rng(std::uint64_t seed) {
        std::uint64_t x = seed;
        for (auto& s : s_) s = splitmix64(x);
    }

    std::uint64_t next() {
        const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
        const std::uint64_t t = s_[1] << 17;
        s_[2] ^= s_[0];
        s_[3] ^= s_[1];
        s_[1] ^= s_[2];
        s_[0] ^= s_[3];
        s_[2] ^= t;
        s_[3] = rotl(s_[3], 45);
        return result;
    }

    // [0, 1) with 53 random bits.
    double uniform01() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }

    // Uniform integer in [0, n), n > 0, without modulo bias (Lemire's multiply-shift).
    std::uint64_t below(std::uint64_t n) {
        RngWide m = static_cast<RngWide>(next()) * n;
        auto low = static_cast<std::uint64_t>(m);
        if (low < n) {
            const std::uint64_t threshold = (0 - n) % n;
            while (low < threshold) {
                m = static_cast<RngWide>(next()) * n;
                low = static_cast<std::uint64_t>(m);
            }
        }
        return static_cast<std::uint64_t>(m >> 64);
    }

    // Uniform unit quaternion (Shoemake's subgroup algorithm).
    Quat quaternion() {
        const double u1 = uniform01(), u2 = uniform01(), u3 = uniform01();
        const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
        constexpr double tau = 2 * std::numbers::pi;
        return {a * std::sin(tau * u2), a * std::cos(tau * u2), b * std::sin(tau * u3), b * std::cos(tau * u3)};
    }

    // An independent stream for a sub-task (e.g. path shortcutting), so that changing how many
    // numbers one task draws leaves the other's stream alone.
    [[nodiscard]] static Rng derived(std::uint64_t seed, std::uint64_t stream) {
        return Rng(seed ^ (0x9e3779b97f4a7c15ULL * (stream + 1)));
    }

private:
    static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
    static std::uint64_t splitmix64(std::uint64_t& x) {
        std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        return z ^ (z >> 31);
    }

    std::uint64_t s_[4];
};

}  // namespace qs
