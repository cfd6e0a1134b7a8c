// Expressions, numbers, vectors and the other items of a statement.
#include "dsl/checker.hpp"

namespace qs::dsl::check {

std::optional<double> Checker::lookup(const Tree& t, NodeId n) {
    const std::string_view name = t.text_of(n);
    for (auto it = locals_.rbegin(); it != locals_.rend(); ++it)
        if (it->first == name) return it->second;
    if (const auto it = let_index_.find(name); it != let_index_.end()) {
        if (it->second < visible_) return lets_[it->second].value;
        error(t.span(n), "constant " + quote(name) + " is used before its `let`",
              "it is defined at " + where(lets_[it->second].span) + "; move the `let` up");
        return std::nullopt;
    }
    std::vector<std::string_view> names;
    for (std::size_t i = 0; i < visible_ && i < lets_.size(); ++i) names.push_back(lets_[i].name);
    for (const auto& l : locals_) names.push_back(l.first);
    std::string help = did_you_mean(name, names);
    if (help.empty() && (name == "x" || name == "y" || name == "z")) help = "an axis name is allowed only after `revolute` or `continuous`";
    error(t.span(n), "unknown constant " + quote(name), help);
    return std::nullopt;
}

std::optional<double> Checker::finite(const Tree& t, NodeId n, double v) {
    if (std::isfinite(v)) return v;
    error(t.span(n), "the value of this expression is not finite", "check for overflow");
    return std::nullopt;
}

std::optional<double> Checker::evaluate(const Tree& t, NodeId n) {
    const auto kids = t.children(n);
    switch (t.kind_of(n)) {
        case NodeKind::Number: return t.number_of(n);
        case NodeKind::Pi: return kPi;
        case NodeKind::Name: return lookup(t, n);
        case NodeKind::Paren: return scalar(t, kids[0]);
        case NodeKind::Unary: {
            const auto v = scalar(t, kids[0]);
            if (!v) return v;
            return -*v;
        }
        case NodeKind::Unit: {
            const auto v = scalar(t, kids[0]);
            if (!v) return v;
            return static_cast<Kw>(t.op_of(n)) == Kw::Deg ? finite(t, n, *v * (kPi / 180.0)) : v;
        }
        case NodeKind::Binary: {
            const auto a = scalar(t, kids[0]);
            if (!a) return a;
            const auto b = scalar(t, kids[1]);
            if (!b) return b;
            switch (static_cast<char>(t.op_of(n))) {
                case '+': return finite(t, n, *a + *b);
                case '-': return finite(t, n, *a - *b);
                case '*': return finite(t, n, *a * *b);
                default:
                    if (*b == 0) {
                        error(t.span(kids[1]), "division by zero");
                        return std::nullopt;
                    }
                    return finite(t, n, *a / *b);
            }
        }
        case NodeKind::Call: return call(t, n);
        case NodeKind::Vector:
            error(t.span(n), "expected a number, found a vector of " + std::to_string(kids.size()) + " values");
            return std::nullopt;
        case NodeKind::Error: return std::nullopt;
        default:
            error(t.span(n), "expected a number, found " + describe_item(t, n));
            return std::nullopt;
    }
}

std::optional<double> Checker::call(const Tree& t, NodeId n) {
    const Fn f = static_cast<Fn>(t.op_of(n));
    const auto kids = t.children(n);
    const bool two = f == Fn::Min || f == Fn::Max;
    if (two ? kids.size() < 2 : kids.size() != 1) {
        // Built with append: GCC 12 warns falsely (-Wrestrict) on `"literal" + std::string` here.
        std::string message = "`";
        message += text(f);
        message += "` takes ";
        message += two ? "two or more arguments" : "one argument";
        message += ", found " + std::to_string(kids.size());
        error(t.span(n), std::move(message));
        return std::nullopt;
    }
    std::vector<double> args;
    for (const NodeId k : kids) {
        const auto v = scalar(t, k);
        if (!v) return v;
        args.push_back(*v);
    }
    const double x = args[0];
    switch (f) {
        case Fn::Sqrt:
            if (x < 0) {
                error(t.span(kids[0]), "sqrt of a negative number (" + fmt(x) + ")");
                return std::nullopt;
            }
            return std::sqrt(x);
        case Fn::Sin: return std::sin(x);
        case Fn::Cos: return std::cos(x);
        case Fn::Tan: {
            const double v = std::tan(x);
            if (std::abs(std::cos(x)) < 1e-12) {
                error(t.span(n), "tan is undefined at " + fmt(x));
                return std::nullopt;
            }
            return finite(t, n, v);
        }
        case Fn::Abs: return std::abs(x);
        case Fn::Min: return *std::min_element(args.begin(), args.end());
        case Fn::Max: return *std::max_element(args.begin(), args.end());
        case Fn::None: break;
    }
    return std::nullopt;
}

std::optional<double> Checker::number(Cursor& c, NodeId after, std::string_view what) {
    if (c.done() || c.peek_kind() == NodeKind::Word || c.peek_kind() == NodeKind::Block ||
        c.peek_kind() == NodeKind::Punct || c.peek_kind() == NodeKind::String) {
        if (c.done())
            error(item_span(c, after), "expected " + std::string(what) + " after " + quote(c.t->text_of(after)));
        else
            error(c.t->span(c.peek()), "expected " + std::string(what) + ", found " + describe_item(*c.t, c.peek()));
        return std::nullopt;
    }
    return scalar(*c.t, c.next());
}

std::optional<double> Checker::positive(Cursor& c, NodeId after, std::string_view what, bool allow_zero) {
    const NodeId n = c.peek();
    const auto v = number(c, after, what);
    if (!v) return v;
    if (*v < 0 || (!allow_zero && *v == 0)) {
        error(c.t->span(n), std::string(what) + " must be " + (allow_zero ? "zero or positive" : "positive") +
                                ", found " + fmt(*v));
        return std::nullopt;
    }
    return v;
}

std::optional<std::int64_t> Checker::integer(Cursor& c, NodeId after, std::string_view what, double lo, double hi) {
    const NodeId n = c.peek();
    const auto v = number(c, after, what);
    if (!v) return std::nullopt;
    if (*v != std::floor(*v) || *v < lo || *v > hi) {
        const auto whole = [](double x) {
            char buf[32];
            std::snprintf(buf, sizeof buf, "%.0f", x);
            return std::string(buf);
        };
        error(c.t->span(n), std::string(what) + " must be a whole number from " + whole(lo) + " to " + whole(hi) +
                                ", found " + fmt(*v));
        return std::nullopt;
    }
    return static_cast<std::int64_t>(*v);
}

std::optional<std::vector<double>> Checker::values(Cursor& c, NodeId after, std::string_view what, std::size_t dims,
                                          std::vector<Span>* spans) {
    if (c.done()) {
        error(item_span(c, after), "expected " + std::string(what) + " after " + quote(c.t->text_of(after)));
        return std::nullopt;
    }
    const Tree& t = *c.t;
    const NodeId n = c.peek();
    std::vector<double> out;
    if (t.kind_of(n) == NodeKind::Vector) {
        c.next();
        for (const NodeId k : t.children(n)) {
            const auto v = scalar(t, k);
            if (!v) return std::nullopt;
            out.push_back(*v);
            if (spans) spans->push_back(t.span(k));
        }
    } else if (dims == 0 && t.kind_of(n) != NodeKind::Word && t.kind_of(n) != NodeKind::Block &&
               t.kind_of(n) != NodeKind::Punct && t.kind_of(n) != NodeKind::String) {
        c.next();
        const auto v = scalar(t, n);
        if (!v) return std::nullopt;
        out.push_back(*v);
        if (spans) spans->push_back(t.span(n));
    } else {
        error(t.span(n), "expected " + std::string(what) + ", found " + describe_item(t, n),
              dims == 2 ? "in the plane a vector is `(x, y)`" : dims == 3 ? "in space a vector is `(x, y, z)`" : "");
        return std::nullopt;
    }
    if (dims != 0 && out.size() != dims) {
        error(t.span(n), "expected " + std::string(what) + " with " + std::to_string(dims) + " values, found " +
                             std::to_string(out.size()),
              plane_ ? (dims == 2 ? "the world is a plane: write `(x, y)`" : "")
                     : (dims == 3 ? "the world is space: write `(x, y, z)`" : ""));
        return std::nullopt;
    }
    return out;
}

std::optional<std::array<double, 3>> Checker::fixed_values(Cursor& c, NodeId after, std::string_view what, std::size_t dims) {
    std::array<double, 3> out{};
    if (!c.done() && c.t->kind_of(c.peek()) == NodeKind::Vector && c.t->children(c.peek()).size() == dims) {
        const Tree& t = *c.t;
        const auto kids = t.children(c.next());
        for (std::size_t i = 0; i < dims; ++i) {
            const auto v = scalar(t, kids[i]);
            if (!v) return std::nullopt;
            out[i] = *v;
        }
        return out;
    }
    const auto v = values(c, after, what, dims);
    if (!v) return std::nullopt;
    std::copy(v->begin(), v->end(), out.begin());
    return out;
}

std::optional<Vec3> Checker::point(Cursor& c, NodeId after, std::string_view what) {
    const auto v = fixed_values(c, after, what, plane_ ? 2 : 3);
    if (!v) return std::nullopt;
    return Vec3{(*v)[0], (*v)[1], plane_ ? 0.0 : (*v)[2]};
}

std::optional<Mat3> Checker::rotation(Cursor& c, NodeId word) {
    const Kw w = c.t->word(word);
    if (w == Kw::Rot) {
        if (!plane_) {
            error(c.t->span(word), "`rot` turns about z in the plane; in space write `rpy (roll, pitch, yaw)`");
            return std::nullopt;
        }
        const auto a = number(c, word, "an angle");
        if (!a) return std::nullopt;
        return rot_z(*a);
    }
    if (plane_) {
        error(c.t->span(word), "`rpy` is for space; in the plane write `rot ANGLE`");
        return std::nullopt;
    }
    const auto v = fixed_values(c, word, "(roll, pitch, yaw)", 3);
    if (!v) return std::nullopt;
    return rpy((*v)[0], (*v)[1], (*v)[2]);
}

std::optional<std::string_view> Checker::name(Cursor& c, NodeId after, std::string_view what) {
    if (c.peek_kind() == NodeKind::Name) return c.t->text_of(c.next());
    if (c.done() || c.peek_kind() == NodeKind::Block)
        error(c.done() ? item_span(c, after) : c.t->span(c.peek()), "expected " + std::string(what) + " after " + quote(c.t->text_of(after)));
    else if (c.peek_kind() == NodeKind::Word)
        error(c.t->span(c.peek()), quote(c.t->text_of(c.peek())) + " is a reserved word and cannot be " + std::string(what));
    else
        error(c.t->span(c.peek()), "expected " + std::string(what) + ", found " + describe_item(*c.t, c.peek()));
    return std::nullopt;
}

std::optional<NodeId> Checker::block(Cursor& c, NodeId after, std::string_view what) {
    if (c.peek_kind() == NodeKind::Block) return c.next();
    error(c.done() ? item_span(c, after) : c.t->span(c.peek()),
          "expected `{` to open " + std::string(what) + (c.done() ? "" : ", found " + describe_item(*c.t, c.peek())));
    return std::nullopt;
}

}  // namespace qs::dsl::check
