#pragma once
// The syntax tree of one file, as flat arrays indexed by NodeId. The grammar is deliberately
// uniform: a file is a list of statements; a statement is a list of items (words, names,
// expressions, vectors, strings, `=` and `..`), optionally ending in a block `{ statements }`.
// What the words mean is decided by the checker (dsl/checker.hpp), which keeps the parser small,
// its recovery simple and the canonical printer exact.
//
//   File    kids: Stmt...                    Block   kids: Stmt...
//   Stmt    kids: item... [Block]            Word    op: Kw          Punct op: Tok (= or ..)
//   String  span includes the quotes         Number  number          Name  span is the name
//   Pi      the constant                     Paren   kids: expr      Vector kids: expr expr...
//   Unary   op '-', kids: expr               Binary  op '+' '-' '*' '/', kids: lhs rhs
//   Unit    op Kw::Deg or Kw::Rad, kids: expr
//   Call    op: Fn, kids: args               Error   already reported
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "dsl/token.hpp"

namespace qs::dsl {

enum class NodeId : std::uint32_t {};
inline constexpr NodeId kNoNode{0xffffffffu};
[[nodiscard]] inline std::uint32_t idx(NodeId id) { return static_cast<std::uint32_t>(id); }

enum class NodeKind : std::uint8_t {
    File, Block, Stmt, Word, Punct, String, Number, Name, Pi, Paren, Vector, Unary, Binary, Unit,
    Call, Error,
};

enum class Fn : std::uint8_t { Sqrt, Sin, Cos, Tan, Abs, Min, Max, None };
[[nodiscard]] Fn function_named(std::string_view name);
[[nodiscard]] std::string_view text(Fn f);

// One node: 20 bytes, one flat array. A Number's value lives in Tree::numbers at `kids_begin`
// (a number has no children).
struct Node {
    NodeKind kind = NodeKind::Error;
    std::uint8_t op = 0;
    std::uint16_t depth = 0;  // expression depth (the parser caps it)
    std::uint32_t begin = 0, end = 0;  // byte span
    std::uint32_t kids_begin = 0, kids_count = 0;
};
static_assert(sizeof(Node) == 20);

struct Tree {
    std::uint32_t file = 0;
    std::string_view source;  // the file's text; the tree does not own it

    std::vector<Node> nodes;
    std::vector<double> numbers;
    std::vector<NodeId> kids;  // children of every node, each node's run contiguous
    NodeId root = kNoNode;

    [[nodiscard]] std::size_t size() const { return nodes.size(); }
    [[nodiscard]] const Node& node(NodeId n) const { return nodes[idx(n)]; }
    [[nodiscard]] NodeKind kind_of(NodeId n) const { return nodes[idx(n)].kind; }
    [[nodiscard]] std::uint8_t op_of(NodeId n) const { return nodes[idx(n)].op; }
    [[nodiscard]] double number_of(NodeId n) const { return numbers[nodes[idx(n)].kids_begin]; }
    [[nodiscard]] std::span<const NodeId> children(NodeId n) const {
        const Node& x = nodes[idx(n)];
        if (x.kind == NodeKind::Number) return {};
        return {kids.data() + x.kids_begin, x.kids_count};
    }
    [[nodiscard]] std::string_view text_of(NodeId n) const {
        const Node& x = nodes[idx(n)];
        return source.substr(x.begin, x.end - x.begin);
    }
    [[nodiscard]] Span span(NodeId n) const { return {file, nodes[idx(n)].begin, nodes[idx(n)].end}; }
    [[nodiscard]] Kw word(NodeId n) const {
        return nodes[idx(n)].kind == NodeKind::Word ? static_cast<Kw>(nodes[idx(n)].op) : Kw::None;
    }
};

// Parses one file's tokens. Always returns a tree (rooted at a File node); errors go to `sink`
// and leave Error nodes where an item could not be read.
[[nodiscard]] Tree parse(std::string_view source, std::uint32_t file, const Tokens& tokens, DiagSink& sink);

// Canonical text of a tree: one statement per line, two-space indentation, numbers in their
// shortest exact form. parse(print(t)) equals t up to spans, for trees without Error nodes.
[[nodiscard]] std::string print(const Tree& tree);

// Structural equality: kinds, operators, numbers (bitwise), names and strings; spans ignored.
[[nodiscard]] bool same_tree(const Tree& a, const Tree& b);

}  // namespace qs::dsl
