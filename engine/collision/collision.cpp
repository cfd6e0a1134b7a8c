// The native checker: the scene built once (scene.hpp), the scalar query (scalar_query.hpp) and
// the lane model (lane_model.hpp); here, which path takes a batch and the statistics that choose.
#include "engine/collision/collision.hpp"

#include <cassert>
#include <memory>

#include "engine/collision/lane_model.hpp"
#include "engine/collision/scalar_query.hpp"
#include "engine/collision/scene.hpp"

namespace qs {

namespace {

// The lane path's entry points built for `want` (null for Scalar); false where there are none.
using FirstEntry = std::int64_t (*)(const lanes::Model&, const lanes::Query&);
using AllEntry = std::size_t (*)(const lanes::Model&, const lanes::Query&, std::uint8_t*);
bool lane_entries(SimdIsa want, FirstEntry& first, AllEntry& all) {
    if (!simd_supported(want)) return false;
    switch (want) {
        case SimdIsa::Scalar: first = nullptr, all = nullptr; return true;
        case SimdIsa::Sse2: first = &lanes::first_sse2, all = &lanes::all_sse2; return true;
#ifdef QS_WIDE_LANES
        case SimdIsa::Avx2: first = &lanes::first_avx2, all = &lanes::all_avx2; return true;
        case SimdIsa::Avx512: first = &lanes::first_avx512, all = &lanes::all_avx512; return true;
#endif
        default: return false;
    }
}

}  // namespace

struct NativeChecker::Impl {
    CollisionScene scene;
    ScalarQuery scalar;
    LaneModel lanes;
    // Per level, how often a batch's first configuration collides (fixed point, 4096 = always,
    // a moving average over ~16 batches). When it mostly does (the planar arms: 99.9% of
    // uniform samples collide, nearly all at the first configuration), that configuration goes
    // through the scalar path alone: the lane path would fill W lanes to use one. Only the
    // path changes, never a verdict.
    std::vector<std::int32_t> first_hit_rate;
    SimdIsa isa = SimdIsa::Scalar, every_isa = SimdIsa::Scalar;  // first_collision's, collisions()'
    FirstEntry lane_first = nullptr;
    AllEntry lane_all = nullptr;  // collisions()

    explicit Impl(const Model& m) : scene(m), scalar(scene, m), lanes(scene, m), first_hit_rate(m.levels.size(), 0) {
        set_isa(default_simd());
        set_every_isa(default_simd_every());
    }

    bool set_isa(SimdIsa want) {
        AllEntry unused = nullptr;
        if (!lane_entries(want, lane_first, unused)) return false;
        isa = want;
        return true;
    }
    bool set_every_isa(SimdIsa want) {
        FirstEntry unused = nullptr;
        if (!lane_entries(want, unused, lane_all)) return false;
        every_isa = want;
        return true;
    }

    template <bool kPlanar>
    std::int64_t first(const Model& m, std::size_t level, const double* q, std::size_t count, std::size_t stride) {
        return scalar.first<kPlanar>(scene, m, level, q, count, stride);
    }

    // The batch's lane query (the level's, with the fixed base's pose and the batch).
    lanes::Query lane_batch(const Model& m, std::size_t level_index, const double* q, std::size_t count,
                            std::size_t stride, bool planar_batch) {
        lanes::Query lq = lanes.query[level_index];
        lq.planar = planar_batch;
        if (lq.base == static_cast<std::uint8_t>(BaseMode::None)) {  // only a fixed base reads its pose
            if (scene.ball && !scene.obstacles.empty())
                lq.fixed_clear = (planar_batch ? scalar.fixed_base_ball_clear<true>(scene, m, level_index)
                                               : scalar.fixed_base_ball_clear<false>(scene, m, level_index))
                                  ? lanes::FixedClear::Yes
                                  : lanes::FixedClear::No;
            const Pose& t = m.chain.base_pose;
            std::copy(t.rot.m, t.rot.m + 9, lanes.model.base_rot);
            lanes.model.base_pos[0] = t.pos.x, lanes.model.base_pos[1] = t.pos.y, lanes.model.base_pos[2] = t.pos.z;
        }
        lq.configs = q;
        lq.count = count;
        lq.stride = stride;
        return lq;
    }
};

NativeChecker::NativeChecker(const Model& model) : model_(&model), impl_(std::make_unique<Impl>(model)) {}
NativeChecker::~NativeChecker() = default;
NativeChecker::NativeChecker(NativeChecker&&) noexcept = default;
NativeChecker& NativeChecker::operator=(NativeChecker&&) noexcept = default;

std::int64_t NativeChecker::first_collision(std::size_t level, std::span<const double> configs) {
    Impl& im = *impl_;
    const std::size_t stride = model_->levels[level].stride;
    const bool planar = planar_path(im.scene, *model_, level);
    const auto scalar = [&](std::size_t from, std::size_t n) {
        return planar ? im.first<true>(*model_, level, configs.data() + from * stride, n, stride)
                      : im.first<false>(*model_, level, configs.data() + from * stride, n, stride);
    };
    // A level without coordinates has exactly one configuration. Two or more: no division yet,
    // since a level whose batches usually end at their first configuration needs no count.
    const bool several = stride && configs.size() >= 2 * stride;
    if (several && im.lane_first && im.lanes.level_ok[level]) {
        std::int32_t& rate = im.first_hit_rate[level];
        const std::size_t from = rate > 2048 ? 1 : 0;
        if (from && scalar(0, 1) == 0) {
            rate += (4096 - rate) / 16;
            ++checks_;
            return 0;
        }
        const std::size_t count = configs.size() / stride;
        const std::int64_t h =
            count - from >= 2
                ? im.lane_first(im.lanes.model, im.lane_batch(*model_, level, configs.data() + from * stride, count - from, stride, planar))
                : scalar(from, count - from);
        const std::int64_t hit = h < 0 ? -1 : h + static_cast<std::int64_t>(from);
        rate += ((hit == 0 ? 4096 : 0) - rate) / 16;
        checks_ += hit < 0 ? count : static_cast<std::size_t>(hit) + 1;
        return hit;
    }
    const std::size_t count = stride ? configs.size() / stride : 1;
    const std::int64_t hit = scalar(0, count);
    checks_ += hit < 0 ? count : static_cast<std::size_t>(hit) + 1;
    return hit;
}

std::size_t NativeChecker::collisions(std::size_t level, std::span<const double> configs,
                                     std::span<std::uint8_t> in_collision) {
    Impl& im = *impl_;
    const std::size_t stride = model_->levels[level].stride;
    const std::size_t count = stride ? configs.size() / stride : 1;
    assert(in_collision.size() >= count);
    checks_ += count;
    const bool planar = planar_path(im.scene, *model_, level);
    if (count >= 2 && im.lane_all && im.lanes.level_ok[level])
        return im.lane_all(im.lanes.model, im.lane_batch(*model_, level, configs.data(), count, stride, planar),
                           in_collision.data());
    std::size_t hits = 0;
    for (std::size_t c = 0; c < count; ++c) {
        const double* q = configs.data() + c * stride;
        const bool hit = planar ? im.first<true>(*model_, level, q, 1, stride) == 0
                                : im.first<false>(*model_, level, q, 1, stride) == 0;
        in_collision[c] = hit ? 1 : 0;
        hits += hit ? 1 : 0;
    }
    return hits;
}

bool NativeChecker::set_simd(SimdIsa isa) { return impl_->set_isa(isa) && impl_->set_every_isa(isa); }
SimdIsa NativeChecker::simd() const { return impl_->isa; }
SimdIsa NativeChecker::simd_every() const { return impl_->every_isa; }

std::optional<Contact> NativeChecker::find_contact(std::size_t level, const double* q) {
    ++checks_;
    Contact c;
    if (impl_->scalar.collide<true>(impl_->scene, *model_, level, q, &c)) return c;
    return std::nullopt;
}

}  // namespace qs
