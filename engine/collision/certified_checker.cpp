#include "engine/collision/certified_checker.hpp"

#include "engine/collision/grown_model.hpp"

namespace qs {

struct CertifiedChecker::Grown {
    explicit Grown(const Model& m) : model(grown(m, kMargin)), native(model) {}
    Model model;
    NativeChecker native;  // holds a pointer to `model`
};

CertifiedChecker::CertifiedChecker(const Model& model, FclChecker& reference)
    : model_(&model), reference_(&reference), grown_(std::make_unique<Grown>(model)) {}
CertifiedChecker::~CertifiedChecker() = default;
CertifiedChecker::CertifiedChecker(CertifiedChecker&&) noexcept = default;
CertifiedChecker& CertifiedChecker::operator=(CertifiedChecker&&) noexcept = default;

std::int64_t CertifiedChecker::first_collision(std::size_t level, std::span<const double> configs) {
    const std::size_t stride = model_->levels[level].stride;
    const std::size_t count = configs.size() / stride;
    std::size_t from = 0;
    while (from < count) {
        const std::int64_t hit = grown_->native.first_collision(level, configs.subspan(from * stride));
        if (hit < 0) break;
        const std::size_t i = from + static_cast<std::size_t>(hit);
        ++referred_;
        if (!reference_->is_free(level, configs.data() + i * stride)) {
            checks_ += i + 1;
            return static_cast<std::int64_t>(i);
        }
        from = i + 1;  // within kMargin of contact, but free: FCL says so
    }
    checks_ += count;
    return -1;
}

}  // namespace qs
