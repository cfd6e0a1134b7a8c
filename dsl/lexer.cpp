// Text -> tokens. One pass over the bytes driven by a character-class table; identifiers are
// told from keywords by a collision-free hash of (length, first byte, last byte) and one
// comparison. Tokens are written through raw pointers into arrays sized from the text length.
#include <charconv>
#include <cmath>

#include "dsl/token.hpp"

namespace qs::dsl {

namespace {

// Character classes: what a byte can start (or continue).
enum Class : std::uint8_t { kOther, kBlank, kNewline, kHash, kAlpha, kDigit, kDot, kQuote, kPunct };

constexpr std::array<std::uint8_t, 256> make_classes() {
    std::array<std::uint8_t, 256> c{};
    c[' '] = c['\t'] = c['\r'] = kBlank;
    c['\n'] = kNewline;
    c['#'] = kHash;
    for (int x = 'a'; x <= 'z'; ++x) c[static_cast<std::size_t>(x)] = kAlpha;
    for (int x = 'A'; x <= 'Z'; ++x) c[static_cast<std::size_t>(x)] = kAlpha;
    c['_'] = kAlpha;
    for (int x = '0'; x <= '9'; ++x) c[static_cast<std::size_t>(x)] = kDigit;
    c['.'] = kDot;
    c['"'] = kQuote;
    for (const char p : {'(', ')', '{', '}', ',', ';', '+', '-', '*', '/', '='}) c[static_cast<unsigned char>(p)] = kPunct;
    return c;
}
constexpr std::array<std::uint8_t, 256> kClass = make_classes();

constexpr std::array<Tok, 128> make_punct() {
    std::array<Tok, 128> t{};
    for (Tok& x : t) x = Tok::Error;
    t['('] = Tok::LParen;
    t[')'] = Tok::RParen;
    t['{'] = Tok::LBrace;
    t['}'] = Tok::RBrace;
    t[','] = Tok::Comma;
    t[';'] = Tok::Semi;
    t['+'] = Tok::Plus;
    t['-'] = Tok::Minus;
    t['*'] = Tok::Star;
    t['/'] = Tok::Slash;
    t['='] = Tok::Equals;
    return t;
}
constexpr std::array<Tok, 128> kPunctTok = make_punct();

static_assert(kDigit == kAlpha + 1);
bool is_word(unsigned char c) { return static_cast<unsigned>(kClass[c] - kAlpha) <= 1u; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

// Keyword hash: collision-free over kKeywords (checked below at compile time).
constexpr std::size_t keyword_hash(std::size_t len, unsigned char first, unsigned char last) {
    return (len * 19 + first + last * 10u) & 255u;
}

constexpr std::array<std::uint8_t, 256> make_keyword_slots() {
    std::array<std::uint8_t, 256> s{};
    for (std::uint8_t& x : s) x = static_cast<std::uint8_t>(Kw::None);
    for (std::size_t k = 0; k < kKeywords.size(); ++k) {
        const std::string_view w = kKeywords[k];
        s[keyword_hash(w.size(), static_cast<unsigned char>(w.front()), static_cast<unsigned char>(w.back()))] =
            static_cast<std::uint8_t>(k);
    }
    return s;
}
constexpr std::array<std::uint8_t, 256> kKeywordSlot = make_keyword_slots();

constexpr bool keyword_hash_is_perfect() {
    for (std::size_t k = 0; k < kKeywords.size(); ++k) {
        const std::string_view w = kKeywords[k];
        if (kKeywordSlot[keyword_hash(w.size(), static_cast<unsigned char>(w.front()), static_cast<unsigned char>(w.back()))] != k)
            return false;
    }
    return true;
}
static_assert(keyword_hash_is_perfect(), "two keywords share a hash slot: change keyword_hash's constants");

Kw keyword_at(const char* s, std::size_t len) {
    const std::uint8_t k = kKeywordSlot[keyword_hash(len, static_cast<unsigned char>(s[0]), static_cast<unsigned char>(s[len - 1]))];
    if (k == static_cast<std::uint8_t>(Kw::None)) return Kw::None;
    const std::string_view w = kKeywords[k];
    // The hash only narrows the search: other words share the slot, so compare every byte.
    if (w.size() != len) return Kw::None;
    for (std::size_t i = 0; i < len; ++i)
        if (w[i] != s[i]) return Kw::None;
    return static_cast<Kw>(k);
}

// The four token arrays, written through raw pointers; grown by half when full.
class Out {
public:
    Out(Tokens& t, std::size_t guess) : t_(t) { grow(guess); }

    // The members are read into locals first: the byte-sized stores may alias them.
    [[gnu::always_inline]] void push(Tok k, std::size_t b, std::size_t e, Kw w = Kw::None) {
        const std::size_t n = n_;
        if (n == cap_) [[unlikely]] grow(cap_ + cap_ / 2 + 64);
        Tok* const kind = kind_;
        Kw* const kw = kw_;
        std::uint32_t* const begin = begin_;
        std::uint32_t* const end = end_;
        n_ = n + 1;
        begin[n] = static_cast<std::uint32_t>(b);
        end[n] = static_cast<std::uint32_t>(e);
        kind[n] = k;
        kw[n] = w;
    }
    [[nodiscard]] Tok last() const { return n_ == 0 ? Tok::Eof : kind_[n_ - 1]; }
    void done() {
        t_.kind.resize(n_);
        t_.kw.resize(n_);
        t_.begin.resize(n_);
        t_.end.resize(n_);
    }

private:
    [[gnu::noinline]] void grow(std::size_t cap) {
        cap_ = cap;
        t_.kind.resize(cap);
        t_.kw.resize(cap);
        t_.begin.resize(cap);
        t_.end.resize(cap);
        kind_ = t_.kind.data();
        kw_ = t_.kw.data();
        begin_ = t_.begin.data();
        end_ = t_.end.data();
    }

    Tokens& t_;
    std::size_t n_ = 0, cap_ = 0;
    Tok* kind_ = nullptr;
    Kw* kw_ = nullptr;
    std::uint32_t *begin_ = nullptr, *end_ = nullptr;
};

}  // namespace

Kw keyword(std::string_view word) {
    if (word.empty() || word[0] < 'a' || word[0] > 'z') return Kw::None;
    return keyword_at(word.data(), word.size());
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

Tokens lex(std::string_view text, std::uint32_t file, DiagSink& sink) {
    Tokens t;
    // Typical .qs text has 3 to 4 bytes per token; denser text grows the arrays.
    Out out(t, text.size() / 3 + 16);
    auto span = [&](std::size_t b, std::size_t e) {
        return Span{file, static_cast<std::uint32_t>(b), static_cast<std::uint32_t>(e)};
    };
    const char* const s = text.data();
    const std::size_t n = text.size();
    std::size_t i = 0;
    while (i < n) {
        const char c = s[i];
        const std::size_t b = i;
        switch (kClass[static_cast<unsigned char>(c)]) {
            case kBlank:
                do ++i;
                while (i < n && kClass[static_cast<unsigned char>(s[i])] == kBlank);
                continue;
            case kHash:
                while (i < n && s[i] != '\n') ++i;
                continue;
            case kNewline:
                // Runs of blank lines make one Newline token.
                if (out.last() != Tok::Newline) out.push(Tok::Newline, b, b + 1);
                ++i;
                continue;
            case kAlpha: {
                ++i;
                while (i < n && is_word(static_cast<unsigned char>(s[i]))) ++i;
                const Kw k = c >= 'a' && c <= 'z' ? keyword_at(s + b, i - b) : Kw::None;
                out.push(k == Kw::None ? Tok::Ident : Tok::Keyword, b, i, k);
                continue;
            }
            case kPunct: out.push(kPunctTok[static_cast<unsigned char>(c)], b, b + 1); ++i; continue;
            case kDot:
                if (i + 1 < n && s[i + 1] == '.') {
                    out.push(Tok::DotDot, b, b + 2);
                    i += 2;
                    continue;
                }
                if (i + 1 < n && is_digit(s[i + 1])) break;  // ".5"
                goto bad_character;
            case kDigit: break;
            case kQuote:
                ++i;
                while (i < n && s[i] != '"' && s[i] != '\n') ++i;
                if (i >= n || s[i] != '"') {
                    sink.error(span(b, i), "unterminated string", "close it with `\"` on the same line");
                    out.push(Tok::Error, b, i);
                    continue;
                }
                ++i;
                out.push(Tok::String, b, i);
                continue;
            default: goto bad_character;
        }
        {  // a number
            while (i < n && is_digit(s[i])) ++i;
            // "0..10" is a range, not the number "0." followed by ".10".
            if (i < n && s[i] == '.' && !(i + 1 < n && s[i + 1] == '.')) {
                ++i;
                while (i < n && is_digit(s[i])) ++i;
            }
            bool has_exp = false;
            if (i < n && (s[i] == 'e' || s[i] == 'E')) {
                std::size_t j = i + 1;
                if (j < n && (s[j] == '+' || s[j] == '-')) ++j;
                if (j < n && is_digit(s[j])) {
                    while (j < n && is_digit(s[j])) ++j;
                    i = j;
                    has_exp = true;
                } else {
                    sink.error(span(b, j), "malformed number " + quote(text.substr(b, j - b)),
                               "an exponent needs digits, as in `1e-3`");
                    out.push(Tok::Error, b, j);
                    i = j;
                    continue;
                }
            }
            if (i < n && (kClass[static_cast<unsigned char>(s[i])] == kAlpha || (s[i] == '.' && !(i + 1 < n && s[i + 1] == '.')))) {
                std::size_t j = i;
                while (j < n && (is_word(static_cast<unsigned char>(s[j])) || s[j] == '.')) ++j;
                // "90deg" is a common slip; say how to write it.
                const std::string_view tail = text.substr(i, j - i);
                sink.error(span(b, j), "malformed number " + quote(text.substr(b, j - b)),
                           keyword(tail) != Kw::None ? "put a space between the number and `" + std::string(tail) + "`"
                                                     : std::string());
                out.push(Tok::Error, b, j);
                i = j;
                continue;
            }
            // Only a long literal or one with an exponent can overflow or be malformed here.
            if (!has_exp && i - b < 300) {
                out.push(Tok::Number, b, i);
                continue;
            }
            double v = 0;
            const auto r = std::from_chars(s + b, s + i, v);
            if (r.ec == std::errc::result_out_of_range) {
                // from_chars also reports underflow; only overflow is an error, tiny values are 0.
                bool negative_exp = false;
                for (std::size_t j = b; j < i; ++j)
                    if ((s[j] == 'e' || s[j] == 'E') && j + 1 < i && s[j + 1] == '-') negative_exp = true;
                if (!negative_exp) {
                    sink.error(span(b, i), "number " + quote(text.substr(b, i - b)) + " is too large for a double",
                               "numbers must be finite, at most about 1.8e308");
                    out.push(Tok::Error, b, i);
                    continue;
                }
            } else if (r.ec != std::errc() || r.ptr != s + i) {
                sink.error(span(b, i), "malformed number " + quote(text.substr(b, i - b)));
                out.push(Tok::Error, b, i);
                continue;
            }
            out.push(Tok::Number, b, i);
            continue;
        }
    bad_character: {
        // Skip a whole UTF-8 sequence so that one odd character gives one diagnostic.
        std::size_t len = 1;
        const auto u = static_cast<unsigned char>(c);
        if (u >= 0xc0)
            while (b + len < n && (static_cast<unsigned char>(s[b + len]) & 0xc0) == 0x80 && len < 4) ++len;
        std::string help;
        if (c == '[' || c == ']') help = "vectors are written with parentheses: `(x, y)`";
        else if (c == '\'') help = "strings use double quotes: `\"file.qs\"`";
        sink.error(span(b, b + len), "unexpected character " + quote(text.substr(b, len)), help);
        out.push(Tok::Error, b, b + len);
        i = b + len;
    }
    }
    out.push(Tok::Eof, n, n);
    out.done();
    return t;
}

}  // namespace qs::dsl
