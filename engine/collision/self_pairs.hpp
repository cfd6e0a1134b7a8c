#pragma once
// Self pairs that no configuration within the joint limits can bring into contact, proven once
// when the checker is built, so that it never tests them.
//
// Bodies a and b (frames fa <= fb) move relative to each other only through the joints of the
// links fa + 1 .. fb. Their clearance C(q) (the distance between their core segments, less
// their radii) is then a function of those joint angles alone, and it is Lipschitz: turning
// joint t by d moves every point of b by at most rho_t |d|, rho_t bounding the distance from
// joint t's origin to b. Over a box of joint angles with centre m and half widths h,
// C >= C(m) - sum rho_t h_t. The proof splits the widest box until that bound is positive on
// every box (the pair is apart for good), or until the clearance at a centre is within the
// tolerance (the pair may touch), or until the node budget is spent (no proof: the pair stays).
// A box body counts as its circumscribed sphere, whose clearance bounds the box's from below.
#include <cstddef>
#include <cstdint>
#include <span>

#include "engine/core/kinematics.hpp"
#include "engine/core/model.hpp"

namespace qs {

struct ApartProof {
    bool apart = false;       // proven: never within `tolerance` of contact
    std::size_t nodes = 0;    // joint angle sets evaluated (64 random ones, then a box's centre each)
};

// Whether bodies a and b of `m` stay apart for every joint angle within the chain's limits
// (continuous joints over a whole turn). `tolerance` is the clearance the proof must keep
// everywhere (it absorbs the rounding of the kinematics and of the exact test).
// `steps`: link_steps(m.chain). Each box costs kinematics over the links between the two bodies'
// frames: at most node_budget of them.
[[nodiscard]] ApartProof prove_apart(const Model& m, std::span<const LinkStep> steps, std::uint32_t a, std::uint32_t b,
                                     double tolerance, std::size_t node_budget);

}  // namespace qs
