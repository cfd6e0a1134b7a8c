// The canonical printer and structural comparison: the round-trip check's two halves.
#include <charconv>
#include <cstring>
#include <string>

#include "dsl/syntax.hpp"

namespace qs::dsl {

namespace {

void print_expr(const Tree& t, NodeId n, std::string& out) {
    const auto kids = t.children(n);
    switch (t.kind_of(n)) {
        case NodeKind::Number: {
            char buf[64];
            const auto r = std::to_chars(buf, buf + sizeof buf, t.number_of(n));
            out.append(buf, r.ptr);
            return;
        }
        case NodeKind::Name:
        case NodeKind::String: out += t.text_of(n); return;
        case NodeKind::Pi: out += "pi"; return;
        case NodeKind::Word: out += text(static_cast<Kw>(t.op_of(n))); return;
        case NodeKind::Punct: out += static_cast<Tok>(t.op_of(n)) == Tok::Equals ? "=" : ".."; return;
        case NodeKind::Paren:
        case NodeKind::Vector:
        case NodeKind::Call:
            if (t.kind_of(n) == NodeKind::Call) out += text(static_cast<Fn>(t.op_of(n)));
            out += '(';
            for (std::size_t i = 0; i < kids.size(); ++i) {
                if (i) out += ", ";
                print_expr(t, kids[i], out);
            }
            out += ')';
            return;
        case NodeKind::Unary:
            out += '-';
            print_expr(t, kids[0], out);
            return;
        case NodeKind::Binary:
            print_expr(t, kids[0], out);
            out += ' ';
            out += static_cast<char>(t.op_of(n));
            out += ' ';
            print_expr(t, kids[1], out);
            return;
        case NodeKind::Unit:
            print_expr(t, kids[0], out);
            out += static_cast<Kw>(t.op_of(n)) == Kw::Deg ? " deg" : " rad";
            return;
        case NodeKind::Error: out += "<error>"; return;
        case NodeKind::File:
        case NodeKind::Block:
        case NodeKind::Stmt: return;
    }
}

void print_stmts(const Tree& t, NodeId parent, int indent, std::string& out) {
    for (const NodeId s : t.children(parent)) {
        out.append(static_cast<std::size_t>(indent), ' ');
        bool first = true;
        for (const NodeId item : t.children(s)) {
            if (!first) out += ' ';
            first = false;
            if (t.kind_of(item) == NodeKind::Block) {
                out += "{\n";
                print_stmts(t, item, indent + 2, out);
                out.append(static_cast<std::size_t>(indent), ' ');
                out += '}';
            } else {
                print_expr(t, item, out);
            }
        }
        out += '\n';
    }
}

bool same(const Tree& a, NodeId x, const Tree& b, NodeId y) {
    const NodeKind k = a.kind_of(x);
    if (k != b.kind_of(y) || a.op_of(x) != b.op_of(y)) return false;
    if (k == NodeKind::Number) {
        const double u = a.number_of(x), v = b.number_of(y);
        if (std::memcmp(&u, &v, sizeof(double)) != 0) return false;
    }
    if ((k == NodeKind::Name || k == NodeKind::String) && a.text_of(x) != b.text_of(y)) return false;
    const auto ka = a.children(x), kb = b.children(y);
    if (ka.size() != kb.size()) return false;
    for (std::size_t i = 0; i < ka.size(); ++i)
        if (!same(a, ka[i], b, kb[i])) return false;
    return true;
}

}  // namespace

std::string print(const Tree& tree) {
    std::string out;
    out.reserve(tree.source.size() + 64);
    if (tree.root != kNoNode) print_stmts(tree, tree.root, 0, out);
    return out;
}

bool same_tree(const Tree& a, const Tree& b) {
    if (a.root == kNoNode || b.root == kNoNode) return a.root == b.root;
    return same(a, a.root, b, b.root);
}

}  // namespace qs::dsl
