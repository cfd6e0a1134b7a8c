// Tokens -> syntax tree. Recursive descent with an explicit depth cap (kMaxNesting) on both
// blocks and expressions, so that no input can exhaust the stack. Panic-mode recovery: an error
// skips to the end of its statement; a top-level keyword inside an unclosed block closes it.
#include <algorithm>
#include <charconv>

#include "dsl/syntax.hpp"

namespace qs::dsl {

namespace {

constexpr std::array<std::string_view, 7> kFnNames = {"sqrt", "sin", "cos", "tan", "abs", "min", "max"};

}  // namespace

Fn function_named(std::string_view name) {
    for (std::size_t i = 0; i < kFnNames.size(); ++i)
        if (kFnNames[i] == name) return static_cast<Fn>(i);
    return Fn::None;
}

std::string_view text(Fn f) {
    return f == Fn::None ? std::string_view("?") : kFnNames[static_cast<std::size_t>(f)];
}

namespace {

// A literal's value, correctly rounded. Short plain decimals (at most 15 digits, no exponent) take
// the exact fast path m / 10^k, both operands exact doubles; everything else goes to from_chars.
double number_value(std::string_view s) {
    static constexpr double kPow10[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11,
                                        1e12, 1e13, 1e14, 1e15};
    if (s.size() <= 16) {
        std::uint64_t m = 0;
        std::size_t dot = s.size();
        bool simple = true;
        for (std::size_t i = 0; i < s.size(); ++i) {
            const auto d = static_cast<unsigned>(static_cast<unsigned char>(s[i]) - '0');
            if (d < 10) m = m * 10 + d;
            else if (s[i] == '.' && dot == s.size()) dot = i;
            else simple = false;
        }
        const std::size_t fraction = dot == s.size() ? 0 : s.size() - dot - 1;
        const std::size_t digits = s.size() - (dot == s.size() ? 0 : 1);
        if (simple && digits <= 15) return static_cast<double>(m) / kPow10[fraction];
    }
    double v = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec != std::errc()) v = 0;  // the lexer let only underflow through
    return v;
}

bool starts_top_level(Kw k) {
    return k == Kw::Let || k == Kw::Include || k == Kw::World || k == Kw::Robot || k == Kw::Quotients ||
           k == Kw::Problem;
}

class Parser {
public:
    Parser(std::string_view src, std::uint32_t file, const Tokens& toks, DiagSink& sink, Tree& tree)
        : src_(src), file_(file), t_(toks), sink_(sink), tr_(tree) {
        const std::size_t guess = toks.size() + toks.size() / 4 + 8;
        tr_.nodes.reserve(guess);
        tr_.kids.reserve(guess);
        tr_.numbers.reserve(toks.size() / 4 + 8);
        scratch_.reserve(256);
    }

    NodeId file() {
        const std::size_t mark = scratch_.size();
        for (;;) {
            skip_separators();
            if (sink_.full() || peek() == Tok::Eof) break;
            if (peek() == Tok::RBrace) {
                error_here("unexpected `}`", "no block is open here");
                ++pos_;
                continue;
            }
            scratch_.push_back(statement(0, Kw::None));
            unwind_ = false;
        }
        return finish(NodeKind::File, 0, 0, static_cast<std::uint32_t>(src_.size()), mark);
    }

private:
    std::string_view src_;
    std::uint32_t file_;
    const Tokens& t_;
    DiagSink& sink_;
    Tree& tr_;
    std::size_t pos_ = 0;
    int paren_ = 0;       // inside parentheses newlines do not end the statement
    bool panic_ = false;  // an error in the current statement; skip to its end
    bool unwind_ = false; // a top-level keyword closed the open blocks
    bool eof_reported_ = false;
    std::vector<NodeId> scratch_;   // children being collected, innermost node last

    Tok peek() {
        if (paren_ > 0)
            while (t_.kind[pos_] == Tok::Newline) ++pos_;
        return t_.kind[pos_];
    }
    Kw peek_kw() {
        peek();
        return t_.kw[pos_];
    }
    std::string_view tok_text(std::size_t p) const { return src_.substr(t_.begin[p], t_.end[p] - t_.begin[p]); }
    Span tok_span(std::size_t p) const { return {file_, t_.begin[p], t_.end[p]}; }

    std::string found() {
        const Tok k = peek();
        if (k == Tok::Ident || k == Tok::Keyword || k == Tok::Number) return quote(tok_text(pos_));
        return std::string(describe(k));
    }

    void error_here(std::string message, std::string help = {}) {
        sink_.error(tok_span(pos_), std::move(message), std::move(help));
    }

    int line_of(std::uint32_t offset) const {
        return 1 + static_cast<int>(std::count(src_.begin(), src_.begin() + offset, '\n'));
    }

    NodeId finish(NodeKind kind, std::uint8_t op, std::uint32_t b, std::uint32_t e, std::size_t mark,
                  double number = 0, std::uint16_t depth = 0) {
        const auto id = static_cast<NodeId>(tr_.nodes.size());
        std::uint32_t kids_begin = 0, kids_count = 0;
        if (kind == NodeKind::Number) {
            kids_begin = static_cast<std::uint32_t>(tr_.numbers.size());
            tr_.numbers.push_back(number);
        } else {
            kids_begin = static_cast<std::uint32_t>(tr_.kids.size());
            kids_count = static_cast<std::uint32_t>(scratch_.size() - mark);
            if (kids_count != 0) {
                // Most nodes have one to three children: a short loop beats a call to memmove.
                if (kids_count <= 4)
                    for (std::size_t i = mark; i < scratch_.size(); ++i) tr_.kids.push_back(scratch_[i]);
                else
                    tr_.kids.insert(tr_.kids.end(), scratch_.begin() + static_cast<std::ptrdiff_t>(mark), scratch_.end());
                scratch_.resize(mark);
            }
        }
        tr_.nodes.push_back(Node{kind, op, depth, b, e, kids_begin, kids_count});
        return id;
    }
    // A node without children (Word, Punct, String, Name, Pi, Number) for the current token.
    NodeId leaf(NodeKind kind, std::uint8_t op = 0, double number = 0) {
        const auto id = static_cast<NodeId>(tr_.nodes.size());
        std::uint32_t kids_begin = static_cast<std::uint32_t>(tr_.kids.size());
        if (kind == NodeKind::Number) {
            kids_begin = static_cast<std::uint32_t>(tr_.numbers.size());
            tr_.numbers.push_back(number);
        }
        tr_.nodes.push_back(Node{kind, op, 1, t_.begin[pos_], t_.end[pos_], kids_begin, 0});
        ++pos_;
        return id;
    }
    NodeId error_node() {
        panic_ = true;
        return finish(NodeKind::Error, 0, t_.begin[pos_], t_.end[pos_], scratch_.size());
    }
    std::uint16_t depth_of(NodeId n) const { return tr_.nodes[idx(n)].depth; }

    void skip_separators() {
        while (t_.kind[pos_] == Tok::Newline || t_.kind[pos_] == Tok::Semi) ++pos_;
    }

    // Panic mode: drop the rest of the statement, keeping braces balanced.
    void skip_statement() {
        paren_ = 0;
        panic_ = false;
        if (pos_ > 0 && t_.kind[pos_ - 1] == Tok::Newline) return;  // the error was on the next line
        int braces = 0;
        for (;; ++pos_) {
            const Tok k = t_.kind[pos_];
            if (k == Tok::Eof) return;
            if (k == Tok::LBrace) ++braces;
            if (k == Tok::RBrace) {
                if (braces == 0) return;
                --braces;
            }
            if (braces == 0 && (k == Tok::Newline || k == Tok::Semi)) return;
        }
    }

    NodeId statement(int depth, Kw owner) {
        const std::size_t mark = scratch_.size();
        const std::size_t start = pos_;
        const std::uint32_t b = t_.begin[pos_];
        const Kw first = t_.kw[pos_];
        std::uint32_t e = b;
        for (;;) {
            const Tok k = peek();
            if (k == Tok::Newline || k == Tok::Semi || k == Tok::RBrace || k == Tok::Eof) break;
            if (k == Tok::LBrace) {
                const NodeId blk = block(depth + 1, depth == 0 ? first : owner);
                scratch_.push_back(blk);
                e = tr_.nodes[idx(blk)].end;
                break;
            }
            const NodeId item = this->item();
            scratch_.push_back(item);
            e = std::max(e, tr_.nodes[idx(item)].end);
            if (panic_) {
                if (pos_ == start && t_.kind[pos_] != Tok::Eof) ++pos_;  // always make progress
                skip_statement();
                break;
            }
        }
        return finish(NodeKind::Stmt, 0, b, e, mark);
    }

    NodeId block(int depth, Kw owner) {
        const std::size_t open = pos_;
        const std::uint32_t b = t_.begin[pos_];
        ++pos_;  // '{'
        const std::size_t mark = scratch_.size();
        if (depth > kMaxNesting) {
            sink_.error(tok_span(open), "blocks nest deeper than " + std::to_string(kMaxNesting));
            int braces = 1;
            while (t_.kind[pos_] != Tok::Eof && braces > 0) {
                if (t_.kind[pos_] == Tok::LBrace) ++braces;
                if (t_.kind[pos_] == Tok::RBrace) --braces;
                ++pos_;
            }
            eof_reported_ = true;
            return finish(NodeKind::Error, 0, b, t_.begin[pos_ > 0 ? pos_ - 1 : 0], mark);
        }
        std::uint32_t e = b + 1;
        for (;;) {
            skip_separators();
            if (sink_.full() || unwind_) break;
            const Tok k = t_.kind[pos_];
            if (k == Tok::Eof) {
                // Only the innermost open block is reported; the outer ones are open because of it.
                if (!eof_reported_)
                    sink_.error(tok_span(open), "this `{` is never closed", "add `}` before the end of the file");
                eof_reported_ = true;
                e = t_.end[pos_];
                break;
            }
            if (k == Tok::RBrace) {
                e = t_.end[pos_];
                ++pos_;
                break;
            }
            if (k == Tok::Keyword && starts_top_level(t_.kw[pos_]) && !(owner == Kw::Problem && t_.kw[pos_] == Kw::Robot)) {
                error_here("expected `}` before " + quote(tok_text(pos_)),
                           "the block opened at line " + std::to_string(line_of(b)) + " is not closed");
                unwind_ = true;
                e = t_.begin[pos_];
                break;
            }
            const NodeId s = statement(depth, owner);
            scratch_.push_back(s);
            e = tr_.nodes[idx(s)].end;
        }
        return finish(NodeKind::Block, 0, b, e, mark);
    }

    NodeId item() {
        const Tok k = peek();
        switch (k) {
            case Tok::Keyword:
                if (t_.kw[pos_] == Kw::Pi) return expression(0);
                return leaf(NodeKind::Word, static_cast<std::uint8_t>(t_.kw[pos_]));
            case Tok::Equals:
            case Tok::DotDot: return leaf(NodeKind::Punct, static_cast<std::uint8_t>(k));
            case Tok::String: return leaf(NodeKind::String);
            case Tok::Number:
            case Tok::Ident:
            case Tok::LParen:
            case Tok::Minus: return expression(0);
            case Tok::Error: return error_node();
            default: break;
        }
        std::string help;
        if (k == Tok::Plus) help = "there is no unary `+`; write the number alone";
        if (k == Tok::Slash && t_.kind[pos_ + 1] == Tok::Slash) help = "comments start with `#`";
        if (k == Tok::Comma) help = "vectors are written in parentheses: `(x, y)`";
        error_here("unexpected " + std::string(describe(k)), help);
        return error_node();
    }

    // Whether the token at `p` cannot continue an expression (nor make its name a call), so
    // that a lone number or name before it is the whole expression.
    bool ends_expression(std::size_t p) const {
        switch (t_.kind[p]) {
            case Tok::Plus:
            case Tok::Minus:
            case Tok::Star:
            case Tok::Slash:
            case Tok::LParen: return false;
            case Tok::Newline: return paren_ == 0;  // inside parentheses the expression goes on
            case Tok::Keyword: return t_.kw[p] != Kw::Deg && t_.kw[p] != Kw::Rad;
            default: return true;
        }
    }

    NodeId expression(int depth) {
        // Fast paths for the most common expressions, `x`, `1.5` and `-1.5`; they build the
        // same nodes as the general path below.
        const Tok k = peek();
        if (depth < kMaxNesting) {
            if ((k == Tok::Number || k == Tok::Ident) && ends_expression(pos_ + 1))
                return k == Tok::Number ? leaf(NodeKind::Number, 0, number_value(tok_text(pos_))) : leaf(NodeKind::Name);
            if (k == Tok::Minus && t_.kind[pos_ + 1] == Tok::Number && ends_expression(pos_ + 2)) {
                const std::uint32_t b = t_.begin[pos_];
                ++pos_;
                const NodeId x = leaf(NodeKind::Number, 0, number_value(tok_text(pos_)));
                scratch_.push_back(x);
                return finish(NodeKind::Unary, '-', b, tr_.nodes[idx(x)].end, scratch_.size() - 1, 0, 2);
            }
        }
        NodeId lhs = unary(depth);
        return binary_rest(lhs, 1, depth);
    }

    static int precedence(Tok k) {
        if (k == Tok::Plus || k == Tok::Minus) return 1;
        if (k == Tok::Star || k == Tok::Slash) return 2;
        return 0;
    }

    // Precedence climbing: both binary levels are left-associative.
    NodeId binary_rest(NodeId lhs, int min_prec, int depth) {
        while (!panic_) {
            const Tok k = peek();
            const int prec = precedence(k);
            if (prec == 0 || prec < min_prec) break;
            ++pos_;
            NodeId rhs = unary(depth);
            if (panic_) return rhs;
            while (!panic_ && precedence(peek()) > prec) rhs = binary_rest(rhs, prec + 1, depth);
            if (panic_) return rhs;
            const std::uint16_t d = static_cast<std::uint16_t>(1 + std::max(depth_of(lhs), depth_of(rhs)));
            if (d > kMaxNesting) return too_deep();
            const std::uint32_t b = tr_.nodes[idx(lhs)].begin, e = tr_.nodes[idx(rhs)].end;
            scratch_.push_back(lhs);
            scratch_.push_back(rhs);
            const char op = k == Tok::Plus ? '+' : k == Tok::Minus ? '-' : k == Tok::Star ? '*' : '/';
            lhs = finish(NodeKind::Binary, static_cast<std::uint8_t>(op), b, e, scratch_.size() - 2, 0, d);
        }
        return lhs;
    }

    NodeId too_deep() {
        error_here("expression nests deeper than " + std::to_string(kMaxNesting),
                   "split it with `let`");
        return error_node();
    }

    NodeId unary(int depth) {
        if (depth > kMaxNesting) return too_deep();
        if (peek() == Tok::Minus) {
            const std::uint32_t b = t_.begin[pos_];
            ++pos_;
            const NodeId x = unary(depth + 1);
            if (panic_) return x;
            const auto d = static_cast<std::uint16_t>(depth_of(x) + 1);
            if (d > kMaxNesting) return too_deep();
            scratch_.push_back(x);
            return finish(NodeKind::Unary, '-', b, tr_.nodes[idx(x)].end, scratch_.size() - 1, 0, d);
        }
        NodeId x = primary(depth);
        while (!panic_ && peek() == Tok::Keyword && (t_.kw[pos_] == Kw::Deg || t_.kw[pos_] == Kw::Rad)) {
            const auto d = static_cast<std::uint16_t>(depth_of(x) + 1);
            if (d > kMaxNesting) return too_deep();
            const std::uint32_t b = tr_.nodes[idx(x)].begin, e = t_.end[pos_];
            const auto unit = static_cast<std::uint8_t>(t_.kw[pos_]);
            ++pos_;
            scratch_.push_back(x);
            x = finish(NodeKind::Unit, unit, b, e, scratch_.size() - 1, 0, d);
        }
        return x;
    }

    NodeId primary(int depth) {
        const Tok k = peek();
        if (k == Tok::Number) return leaf(NodeKind::Number, 0, number_value(tok_text(pos_)));
        if (k == Tok::Keyword && t_.kw[pos_] == Kw::Pi) return leaf(NodeKind::Pi);
        if (k == Tok::Ident) {
            const Fn f = function_named(tok_text(pos_));
            if (f != Fn::None && t_.kind[pos_ + 1] == Tok::LParen) return call(f, depth);
            return leaf(NodeKind::Name);
        }
        if (k == Tok::LParen) return parenthesised(depth);
        if (k == Tok::Error) return error_node();
        error_here("expected an expression, found " + found(),
                   k == Tok::Keyword ? quote(tok_text(pos_)) + " is a reserved word" : std::string());
        return error_node();
    }

    // The comma-separated expressions after the `(` at `open`, through the `)`, pushed on scratch_
    // above `mark`. On an error the items are dropped and `failed` is the node to return.
    struct ItemList {
        NodeId failed = kNoNode;
        std::uint32_t end = 0;  // the `)`'s end
        std::uint16_t depth = 0;
        std::size_t count = 0;
    };
    ItemList comma_list(std::size_t open, std::size_t mark, int depth) {
        ItemList l;
        for (;;) {
            const NodeId x = expression(depth + 1);
            scratch_.push_back(x);
            ++l.count;
            if (panic_) {
                scratch_.resize(mark);
                l.failed = x;
                return l;
            }
            l.depth = std::max(l.depth, depth_of(x));
            if (peek() == Tok::Comma) {
                ++pos_;
                continue;
            }
            if (peek() == Tok::RParen) break;
            error_here("expected `,` or `)`, found " + found(),
                       "the `(` at line " + std::to_string(line_of(t_.begin[open])) + " is not closed");
            scratch_.resize(mark);
            l.failed = error_node();
            return l;
        }
        l.end = t_.end[pos_];
        ++pos_;  // ')'
        return l;
    }

    NodeId parenthesised(int depth) {
        const std::size_t open = pos_;
        const int saved = paren_;
        ++paren_;
        ++pos_;
        const std::size_t mark = scratch_.size();
        const ItemList l = comma_list(open, mark, depth);
        if (l.failed != kNoNode) return l.failed;
        paren_ = saved;
        const auto d = static_cast<std::uint16_t>(l.depth + 1);
        if (d > kMaxNesting) return too_deep();
        return finish(l.count == 1 ? NodeKind::Paren : NodeKind::Vector, 0, t_.begin[open], l.end, mark, 0, d);
    }

    NodeId call(Fn f, int depth) {
        const std::uint32_t b = t_.begin[pos_];
        ++pos_;  // name
        const std::size_t open = pos_;
        const int saved = paren_;
        ++paren_;
        ++pos_;  // '('
        const std::size_t mark = scratch_.size();
        const ItemList l = comma_list(open, mark, depth);
        if (l.failed != kNoNode) return l.failed;
        paren_ = saved;
        const auto d = static_cast<std::uint16_t>(l.depth + 1);
        if (d > kMaxNesting) return too_deep();
        return finish(NodeKind::Call, static_cast<std::uint8_t>(f), b, l.end, mark, 0, d);
    }
};

}  // namespace

Tree parse(std::string_view source, std::uint32_t file, const Tokens& tokens, DiagSink& sink) {
    Tree tree;
    tree.file = file;
    tree.source = source;
    Parser p(source, file, tokens, sink, tree);
    tree.root = p.file();
    return tree;
}

}  // namespace qs::dsl
