#pragma once
// Source text and raw diagnostics: what every front-end stage shares. A diagnostic is data, a byte
// span plus words; it becomes file:line:column only when it is rendered (dsl/frontend.cpp).
#include <cstdint>
#include <deque>
#include <string>
#include <string_view>
#include <vector>

#include "dsl/frontend.hpp"

namespace qs::dsl {

// Limits documented in docs/qs-language.md, "Limits".
inline constexpr std::size_t kMaxFileBytes = 16u << 20;
inline constexpr std::size_t kMaxTotalBytes = 64u << 20;  // all files of one compile together
inline constexpr int kMaxNesting = 256;                   // expressions and blocks
inline constexpr int kMaxIncludeDepth = 16;
inline constexpr std::size_t kMaxLinks = 4096;
inline constexpr std::size_t kMaxObstacles = 1'000'000;
inline constexpr std::size_t kMaxQuotients = 64;
inline constexpr std::size_t kMaxErrors = 20;

struct SourceFile {
    std::string path;
    std::string text;
};

// Byte span [begin, end) in file `file` (an index into the compile's list of SourceFiles).
struct Span {
    std::uint32_t file = 0, begin = 0, end = 0;
};

struct RawDiagnostic {
    Span span;
    std::string message, help;
};

// Collects errors up to kMaxErrors; past the cap it records one closing note and drops the rest.
// Warnings go to a list of their own (as many again at most): they never fail a compile, so
// count() and empty() speak of errors only.
class DiagSink {
public:
    void error(Span span, std::string message, std::string help = {});
    void warning(Span span, std::string message, std::string help = {});
    [[nodiscard]] const std::vector<RawDiagnostic>& warnings() const { return warnings_; }
    [[nodiscard]] bool full() const { return list_.size() >= kMaxErrors; }
    [[nodiscard]] bool empty() const { return list_.empty(); }
    [[nodiscard]] std::size_t count() const { return list_.size(); }
    [[nodiscard]] const std::vector<RawDiagnostic>& list() const { return list_; }
    [[nodiscard]] bool capped() const { return capped_; }

private:
    std::vector<RawDiagnostic> list_, warnings_;
    bool capped_ = false;
};

// Turns raw diagnostics into rendered-ready ones (line, column, source line).
// Files live in a deque so that views into their text stay valid while includes are added.
[[nodiscard]] Diagnostics resolve(const std::deque<SourceFile>& files, const DiagSink& sink);
// The sink's warnings, resolved the same way (Diagnostic::warning set).
[[nodiscard]] Diagnostics resolve_warnings(const std::deque<SourceFile>& files, const DiagSink& sink);

inline constexpr std::uint32_t kCommandLine = 0xffffffffu;  // Span::file of --set diagnostics

// Quoting for messages: `text`, shortened if long, control bytes shown as \xNN.
[[nodiscard]] std::string quote(std::string_view text);

// The candidate nearest to `name` by edit distance, if it is close enough to be a likely typo;
// empty otherwise.
[[nodiscard]] std::string_view nearest(std::string_view name, const std::vector<std::string_view>& candidates);
// "did you mean `x`?" or empty.
[[nodiscard]] std::string did_you_mean(std::string_view name, const std::vector<std::string_view>& candidates);

}  // namespace qs::dsl
