#pragma once
// What the tools' command lines share: numbers read whole, options' values, usage errors. Each
// tool keeps its own options and messages; these only read them.
#include <charconv>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace qs::cmdline {

// All of `text` as a T (std::from_chars: no leading space or '+', no trailing characters, no
// sign for unsigned types, in range), else nullopt. Doubles take "inf" and "nan" as from_chars
// does: callers that want finite numbers check.
template <class T>
[[nodiscard]] std::optional<T> parse_number(std::string_view text) {
    T v{};
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
    return v;
}

// A command's arguments, in order: the next one, and the value of the option just read.
class Reader {
public:
    explicit Reader(std::span<const std::string_view> args) : args_(args) {}
    [[nodiscard]] bool done() const { return at_ >= args_.size(); }
    std::string_view next() { return args_[at_++]; }  // not done()
    // The argument after the option just read (which it consumes), or nullopt at the end.
    std::optional<std::string_view> value() {
        if (done()) return std::nullopt;
        return next();
    }

private:
    std::span<const std::string_view> args_;
    std::size_t at_ = 0;
};

// An argument that reads as an option: it starts with '-' ("-" alone included).
[[nodiscard]] inline bool is_option(std::string_view a) { return !a.empty() && a[0] == '-'; }

// argv[1], ..., argv[argc - 1], for a main() that reads them with a Reader.
[[nodiscard]] std::vector<std::string_view> arguments(int argc, char** argv);

// Prints "PREFIX: MESSAGE" and a line break, then `usage`, to stderr; returns 2, the tools' exit
// status for bad input.
int usage_error(std::string_view prefix, std::string_view message, std::string_view usage);

}  // namespace qs::cmdline
