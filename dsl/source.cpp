#include "dsl/source.hpp"

#include <algorithm>
#include <cstdio>

namespace qs::dsl {

void DiagSink::error(Span span, std::string message, std::string help) {
    if (full()) {
        capped_ = true;
        return;
    }
    list_.push_back({span, std::move(message), std::move(help)});
}

void DiagSink::warning(Span span, std::string message, std::string help) {
    if (warnings_.size() >= kMaxErrors) return;
    warnings_.push_back({span, std::move(message), std::move(help)});
}

namespace {

Diagnostics resolve_list(const std::deque<SourceFile>& files, const std::vector<RawDiagnostic>& list, bool warning) {
    Diagnostics out;
    out.reserve(list.size() + 1);
    // In source order: the checker visits blocks after the parser has seen the whole file.
    std::vector<const RawDiagnostic*> order;
    for (const RawDiagnostic& raw : list) order.push_back(&raw);
    std::stable_sort(order.begin(), order.end(), [](const RawDiagnostic* a, const RawDiagnostic* b) {
        return a->span.file != b->span.file ? a->span.file < b->span.file : a->span.begin < b->span.begin;
    });
    for (const RawDiagnostic* rp : order) {
        const RawDiagnostic& raw = *rp;
        Diagnostic d;
        d.warning = warning;
        d.message = raw.message;
        d.help = raw.help;
        if (raw.span.file >= files.size()) {  // command-line diagnostics carry no file
            d.file = "<command line>";  // no source line: rendered as "<command line>: error: ..."
            out.push_back(std::move(d));
            continue;
        }
        const SourceFile& f = files[raw.span.file];
        const std::string_view text = f.text;
        const std::size_t begin = std::min<std::size_t>(raw.span.begin, text.size());
        const std::size_t end = std::clamp<std::size_t>(raw.span.end, begin, text.size());
        const std::size_t line_begin = begin == 0 ? 0 : [&] {
            const std::size_t nl = text.rfind('\n', begin - 1);
            return nl == std::string_view::npos ? 0 : nl + 1;
        }();
        std::size_t line_end = text.find('\n', begin);
        if (line_end == std::string_view::npos) line_end = text.size();
        d.file = f.path;
        d.line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(line_begin), '\n'));
        d.column = 1 + static_cast<int>(begin - line_begin);
        const std::size_t span_end = std::min(end, line_end);
        d.length = std::max(1, static_cast<int>(span_end > begin ? span_end - begin : 1));
        std::string_view line = text.substr(line_begin, line_end - line_begin);
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        d.line_text = std::string(line);
        out.push_back(std::move(d));
    }
    return out;
}

}  // namespace

Diagnostics resolve(const std::deque<SourceFile>& files, const DiagSink& sink) {
    Diagnostics out = resolve_list(files, sink.list(), false);
    if (sink.capped() || sink.count() >= kMaxErrors) {
        Diagnostic d;
        d.file = out.empty() ? std::string() : out.back().file;
        d.message = "too many errors: stopped after " + std::to_string(kMaxErrors);
        out.push_back(std::move(d));
    }
    return out;
}

Diagnostics resolve_warnings(const std::deque<SourceFile>& files, const DiagSink& sink) {
    return resolve_list(files, sink.warnings(), true);
}

std::string quote(std::string_view text) {
    std::string out = "`";
    const std::size_t cap = 40;
    for (std::size_t i = 0; i < text.size() && i < cap; ++i) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (c < 0x20 || c >= 0x7f) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\x%02x", c);
            out += buf;
        } else {
            out += static_cast<char>(c);
        }
    }
    if (text.size() > cap) out += "...";
    out += '`';
    return out;
}

namespace {

std::size_t edit_distance(std::string_view a, std::string_view b) {
    // Two-row Levenshtein; names are short, so the buffers stay small.
    // Optimal string alignment: Levenshtein plus swaps of adjacent letters ("alpah").
    std::vector<std::size_t> pp(b.size() + 1), prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        cur[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
            cur[j] = std::min({sub, prev[j] + 1, cur[j - 1] + 1});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) cur[j] = std::min(cur[j], pp[j - 2] + 1);
        }
        std::swap(pp, prev);
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

}  // namespace

std::string_view nearest(std::string_view name, const std::vector<std::string_view>& candidates) {
    if (name.size() > 64) return {};
    std::string_view best;
    std::size_t best_d = 0;
    for (std::string_view c : candidates) {
        if (c.size() > 64 || c == name) continue;
        const std::size_t d = edit_distance(name, c);
        if (best.empty() || d <= best_d) {  // ties: the later candidate (`l9` -> `l8`)
            best = c;
            best_d = d;
        }
    }
    // A likely typo: one or two edits, and not more than a third of the word.
    const std::size_t allowed = name.size() <= 3 ? 1 : 2;
    return !best.empty() && best_d <= allowed ? best : std::string_view{};
}

std::string did_you_mean(std::string_view name, const std::vector<std::string_view>& candidates) {
    const std::string_view n = nearest(name, candidates);
    return n.empty() ? std::string() : "did you mean `" + std::string(n) + "`?";
}

}  // namespace qs::dsl
