// Text -> tokens. One pass, no allocation per token beyond the four growing arrays.
#include <algorithm>
#include <charconv>
#include <cmath>

#include "dsl/token.hpp"

namespace qs::dsl {

namespace {

// Keywords bucketed by first letter: an identifier is compared with at most a handful of them.
struct KeywordTable {
    std::array<std::uint8_t, 27> first{};  // index of the first keyword starting with 'a' + i
    KeywordTable() {
        std::size_t k = 0;
        for (int c = 0; c < 26; ++c) {
            first[static_cast<std::size_t>(c)] = static_cast<std::uint8_t>(k);
            while (k < kKeywords.size() && kKeywords[k][0] == 'a' + c) ++k;
        }
        first[26] = static_cast<std::uint8_t>(kKeywords.size());
    }
};
const KeywordTable kTable;

}  // namespace

Kw keyword(std::string_view word) {
    if (word.empty() || word[0] < 'a' || word[0] > 'z') return Kw::None;
    const auto c = static_cast<std::size_t>(word[0] - 'a');
    for (std::size_t k = kTable.first[c]; k < kTable.first[c + 1]; ++k)
        if (kKeywords[k] == word) return static_cast<Kw>(k);
    return Kw::None;
}

std::string_view describe(Tok t) {
    switch (t) {
        case Tok::Eof: return "end of file";
        case Tok::Newline: return "end of line";
        case Tok::Ident: return "a name";
        case Tok::Keyword: return "a keyword";
        case Tok::Number: return "a number";
        case Tok::String: return "a string";
        case Tok::LParen: return "`(`";
        case Tok::RParen: return "`)`";
        case Tok::LBrace: return "`{`";
        case Tok::RBrace: return "`}`";
        case Tok::Comma: return "`,`";
        case Tok::Semi: return "`;`";
        case Tok::Plus: return "`+`";
        case Tok::Minus: return "`-`";
        case Tok::Star: return "`*`";
        case Tok::Slash: return "`/`";
        case Tok::Equals: return "`=`";
        case Tok::DotDot: return "`..`";
        case Tok::Error: return "an invalid token";
    }
    return "a token";
}

namespace {

bool is_alpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

}  // namespace

Tokens lex(std::string_view text, std::uint32_t file, DiagSink& sink) {
    Tokens t;
    const std::size_t guess = text.size() / 2 + 16;
    t.kind.reserve(guess);
    t.kw.reserve(guess);
    t.begin.reserve(guess);
    t.end.reserve(guess);
    auto push = [&](Tok k, std::size_t b, std::size_t e, Kw w = Kw::None) {
        t.kind.push_back(k);
        t.kw.push_back(w);
        t.begin.push_back(static_cast<std::uint32_t>(b));
        t.end.push_back(static_cast<std::uint32_t>(e));
    };
    auto span = [&](std::size_t b, std::size_t e) {
        return Span{file, static_cast<std::uint32_t>(b), static_cast<std::uint32_t>(e)};
    };
    const std::size_t n = text.size();
    std::size_t i = 0;
    while (i < n) {
        const char c = text[i];
        if (c == ' ' || c == '\t' || c == '\r') {
            ++i;
            continue;
        }
        if (c == '#') {
            while (i < n && text[i] != '\n') ++i;
            continue;
        }
        const std::size_t b = i;
        if (c == '\n') {
            // Runs of blank lines make one Newline token.
            if (t.kind.empty() || t.kind.back() != Tok::Newline) push(Tok::Newline, b, b + 1);
            ++i;
            continue;
        }
        if (is_alpha(c)) {
            while (i < n && (is_alpha(text[i]) || is_digit(text[i]))) ++i;
            const Kw k = keyword(text.substr(b, i - b));
            push(k == Kw::None ? Tok::Ident : Tok::Keyword, b, i, k);
            continue;
        }
        if (is_digit(c) || (c == '.' && i + 1 < n && is_digit(text[i + 1]))) {
            while (i < n && is_digit(text[i])) ++i;
            // "0..10" is a range, not the number "0." followed by ".10".
            if (i < n && text[i] == '.' && !(i + 1 < n && text[i + 1] == '.')) {
                ++i;
                while (i < n && is_digit(text[i])) ++i;
            }
            if (i < n && (text[i] == 'e' || text[i] == 'E')) {
                std::size_t j = i + 1;
                if (j < n && (text[j] == '+' || text[j] == '-')) ++j;
                if (j < n && is_digit(text[j])) {
                    while (j < n && is_digit(text[j])) ++j;
                    i = j;
                } else {
                    sink.error(span(b, j), "malformed number " + quote(text.substr(b, j - b)),
                               "an exponent needs digits, as in `1e-3`");
                    push(Tok::Error, b, j);
                    i = j;
                    continue;
                }
            }
            if (i < n && (is_alpha(text[i]) || (text[i] == '.' && !(i + 1 < n && text[i + 1] == '.')))) {
                std::size_t j = i;
                while (j < n && (is_alpha(text[j]) || is_digit(text[j]) || text[j] == '.')) ++j;
                // "90deg" is a common slip; say how to write it.
                const std::string_view tail = text.substr(i, j - i);
                sink.error(span(b, j), "malformed number " + quote(text.substr(b, j - b)),
                           keyword(tail) != Kw::None ? "put a space between the number and `" + std::string(tail) + "`"
                                                     : std::string());
                push(Tok::Error, b, j);
                i = j;
                continue;
            }
            // Only a long literal or one with an exponent can overflow or be malformed here.
            bool has_exp = false;
            for (std::size_t j = b; j < i && !has_exp; ++j) has_exp = text[j] == 'e' || text[j] == 'E';
            if (!has_exp && i - b < 300) {
                push(Tok::Number, b, i);
                continue;
            }
            double v = 0;
            const auto r = std::from_chars(text.data() + b, text.data() + i, v);
            if (r.ec == std::errc::result_out_of_range) {
                // from_chars also reports underflow; only overflow is an error, tiny values are 0.
                bool negative_exp = false;
                for (std::size_t j = b; j < i; ++j)
                    if ((text[j] == 'e' || text[j] == 'E') && j + 1 < i && text[j + 1] == '-') negative_exp = true;
                if (!negative_exp) {
                    sink.error(span(b, i), "number " + quote(text.substr(b, i - b)) + " is too large for a double",
                               "numbers must be finite, at most about 1.8e308");
                    push(Tok::Error, b, i);
                    continue;
                }
            } else if (r.ec != std::errc() || r.ptr != text.data() + i) {
                sink.error(span(b, i), "malformed number " + quote(text.substr(b, i - b)));
                push(Tok::Error, b, i);
                continue;
            }
            push(Tok::Number, b, i);
            continue;
        }
        if (c == '"') {
            ++i;
            while (i < n && text[i] != '"' && text[i] != '\n') ++i;
            if (i >= n || text[i] != '"') {
                sink.error(span(b, i), "unterminated string", "close it with `\"` on the same line");
                push(Tok::Error, b, i);
                continue;
            }
            ++i;
            push(Tok::String, b, i);
            continue;
        }
        Tok k = Tok::Error;
        std::size_t len = 1;
        switch (c) {
            case '(': k = Tok::LParen; break;
            case ')': k = Tok::RParen; break;
            case '{': k = Tok::LBrace; break;
            case '}': k = Tok::RBrace; break;
            case ',': k = Tok::Comma; break;
            case ';': k = Tok::Semi; break;
            case '+': k = Tok::Plus; break;
            case '-': k = Tok::Minus; break;
            case '*': k = Tok::Star; break;
            case '/': k = Tok::Slash; break;
            case '=': k = Tok::Equals; break;
            case '.':
                if (i + 1 < n && text[i + 1] == '.') {
                    k = Tok::DotDot;
                    len = 2;
                }
                break;
            default: break;
        }
        if (k == Tok::Error) {
            // Skip a whole UTF-8 sequence so that one odd character gives one diagnostic.
            const auto u = static_cast<unsigned char>(c);
            if (u >= 0xc0)
                while (b + len < n && (static_cast<unsigned char>(text[b + len]) & 0xc0) == 0x80 && len < 4) ++len;
            std::string help;
            if (c == '[' || c == ']') help = "vectors are written with parentheses: `(x, y)`";
            else if (c == '\'') help = "strings use double quotes: `\"file.qs\"`";
            sink.error(span(b, b + len), "unexpected character " + quote(text.substr(b, len)), help);
        }
        push(k, b, b + len);
        i = b + len;
    }
    push(Tok::Eof, n, n);
    return t;
}

}  // namespace qs::dsl
