// Self pairs proven apart once (self_pairs.hpp), so that the checker never tests them.
#include <algorithm>
#include <map>

#include "engine/collision/scene.hpp"
#include "engine/collision/self_pairs.hpp"

namespace qs {

namespace {

// The clearance a proof of "apart" must keep everywhere (far above the rounding of the
// kinematics and of the exact test), the boxes of joint angles one proof may split (the proofs
// that succeed on the bundled robots take far fewer), and the kinematic steps all proofs together
// may take.
constexpr double kApartTolerance = 1e-6;
constexpr std::size_t kApartNodes = 8192;
constexpr std::size_t kApartWork = std::size_t{1} << 21;

}  // namespace

// `pairs`: each level's self pairs but those that prove_apart (self_pairs.hpp) shows can
// never touch within the joint limits (configurations beyond them are outside the model; the
// planner's samples, steps and shortcuts stay within). On spatial_snake.qs it takes all six
// of the full robot's. The proofs share a budget of kinematic steps (long chains have many pairs, each over many
// links); past it the pairs stay. With none proven, the model's own pairs are used, uncopied.
void CollisionScene::init_pairs(const Model& m) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, bool> apart;  // levels share pairs
    std::size_t work = 0;
    bool any = false;
    const auto proven = [&](std::uint32_t a, std::uint32_t b) {
        if (const auto at = apart.find({a, b}); at != apart.end()) return at->second;
        if (work >= kApartWork) return false;
        const std::size_t fa = m.bodies.frame[a], fb = m.bodies.frame[b];
        const std::size_t span = std::max<std::size_t>(1, fa > fb ? fa - fb : fb - fa);
        const ApartProof p = prove_apart(m, steps, a, b, kApartTolerance, std::min(kApartNodes, (kApartWork - work) / span + 1));
        work += p.nodes * span;
        any = any || p.apart;
        return apart[{a, b}] = p.apart;
    };
    std::vector<std::uint8_t> keep(m.self_pairs.a.size(), 1);
    for (const Level& l : m.levels)
        for (std::uint32_t k = l.pair_begin; k < l.pair_end; ++k) keep[k] = !proven(m.self_pairs.a[k], m.self_pairs.b[k]);
    if (!any) {
        tested_pairs = &m.self_pairs;
        for (const Level& l : m.levels) pairs_begin.push_back(l.pair_begin), pairs_end.push_back(l.pair_end);
        return;
    }
    for (const Level& l : m.levels) {
        pairs_begin.push_back(static_cast<std::uint32_t>(pairs.a.size()));
        for (std::uint32_t k = l.pair_begin; k < l.pair_end; ++k)
            if (keep[k]) pairs.a.push_back(m.self_pairs.a[k]), pairs.b.push_back(m.self_pairs.b[k]);
        pairs_end.push_back(static_cast<std::uint32_t>(pairs.a.size()));
    }
    tested_pairs = &pairs;
}

}  // namespace qs
