#pragma once
// One alias for fallible results. std::expected does not build under clang 14 (the fuzz
// compiler), so the project uses tl::expected from Debian's libexpected-dev everywhere.
#include <tl/expected.hpp>

namespace qs {

template <class T, class E>
using Expected = tl::expected<T, E>;

template <class E>
using Unexpected = tl::unexpected<E>;

template <class E>
[[nodiscard]] inline Unexpected<E> fail(E error) {
    return Unexpected<E>(std::move(error));
}

}  // namespace qs
