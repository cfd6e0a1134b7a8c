// The top level of the checker: files and includes, `let`, and the diagnostic helpers.
#include <filesystem>

#include "dsl/checker.hpp"

namespace qs::dsl::check {

Expected<Model, Diagnostics> Checker::run(std::string_view path, std::string_view text) {
    model_.source_path = std::string(path);
    override_used_.assign(options_.overrides.size(), false);
    if (text.size() > kMaxFileBytes) {
        files_.push_back({std::string(path), std::string()});
        sink_.error({0, 0, 0}, "file is larger than 16 MiB (" + std::to_string(text.size()) + " bytes)");
        return fail(resolve(files_, sink_));
    }
    total_bytes_ = text.size();
    const Tree* tree = add_file(std::string(path), std::string(text));
    include_stack_.push_back(normal(std::string(path)));
    process_file(*tree, 0);
    include_stack_.pop_back();
    for (std::size_t i = 0; i < options_.overrides.size(); ++i) {
        if (override_used_[i]) continue;
        std::vector<std::string_view> names;
        for (const Let& l : lets_) names.push_back(l.name);
        const std::string& n = options_.overrides[i].name;
        std::string help = did_you_mean(n, names);
        if (help.empty()) help = lets_.empty() ? "the file has no `let`" : "--set replaces the value of a top-level `let`";
        sink_.error({kCommandLine, 0, 0}, "--set " + n + ": the file has no constant " + quote(n), help);
    }
    if (!sink_.full()) check_all();
    if (!sink_.empty()) return fail(resolve(files_, sink_));
    model_.problem.start_at = locate(start_at_);
    model_.problem.goal_at = locate(goal_at_);
    for (const Let& l : lets_) model_.constants.push_back({std::string(l.name), l.value});
    if (options_.warnings) *options_.warnings = resolve_warnings(files_, sink_);
    return std::move(model_);
}

std::string Checker::normal(const std::string& p) {
    return std::filesystem::path(p).lexically_normal().generic_string();
}

const Tree* Checker::add_file(std::string path, std::string text) {
    const auto id = static_cast<std::uint32_t>(files_.size());
    files_.push_back({std::move(path), std::move(text)});
    const std::string_view src = files_.back().text;
    const Tokens toks = lex(src, id, sink_);
    trees_.push_back(parse(src, id, toks, sink_));
    return &trees_.back();
}

int Checker::line_of(Span s) const {
    if (s.file >= files_.size()) return 0;
    const std::string& t = files_[s.file].text;
    return 1 + static_cast<int>(std::count(t.begin(), t.begin() + std::min<std::size_t>(s.begin, t.size()), '\n'));
}

std::string Checker::where(Span s) const {
    std::string out = "line " + std::to_string(line_of(s));
    if (s.file < files_.size() && !files_.empty() && s.file != 0) out += " of " + files_[s.file].path;
    return out;
}

void Checker::process_file(const Tree& t, int depth) {
    for (const NodeId stmt : t.children(t.root)) {
        if (sink_.full()) return;
        Cursor c{&t, t.children(stmt), 0, stmt};
        if (c.done() || has_error(t, stmt)) continue;
        const NodeId first = c.peek();
        switch (t.word(first)) {
            case Kw::Let: c.next(); let(c); break;
            case Kw::Include: c.next(); include(c, depth); break;
            case Kw::World:
                if (world_) {
                    error(t.span(first), "a second `world`; a problem has exactly one",
                          "the first world is at " + where(world_->tree->span(world_->stmt)));
                } else {
                    world_ = Deferred{&t, stmt, lets_.size()};
                }
                break;
            case Kw::Robot: robots_.push_back({&t, stmt, lets_.size()}); break;
            case Kw::Quotients: quotients_.push_back({&t, stmt, lets_.size()}); break;
            case Kw::Problem: problems_.push_back({&t, stmt, lets_.size()}); break;
            default: {
                static const std::vector<std::string_view> top = {"let", "include", "world", "robot", "quotients", "problem"};
                std::string_view found = t.text_of(first);
                error(t.span(first), "expected " + join_words(top) + " at the top level, found " + describe_item(t, first),
                      t.kind_of(first) == NodeKind::Name || t.kind_of(first) == NodeKind::Word ? did_you_mean(found, top) : std::string());
                break;
            }
        }
    }
}

void Checker::include(Cursor& c, int depth) {
    const Tree& t = *c.t;
    const NodeId kw = c.items[0];
    if (c.peek_kind() != NodeKind::String) {
        error(item_span(c, kw), "expected a file name in double quotes after `include`",
              "write `include \"scenes/wall.qs\"`");
        return;
    }
    const NodeId s = c.next();
    if (!end_of(c, "the include")) return;
    std::string_view lit = t.text_of(s);
    lit = lit.substr(1, lit.size() - 2);
    if (lit.empty()) {
        error(t.span(s), "empty file name");
        return;
    }
    if (depth + 1 > kMaxIncludeDepth) {
        error(t.span(s), "includes nest deeper than " + std::to_string(kMaxIncludeDepth));
        return;
    }
    const std::filesystem::path base = std::filesystem::path(files_[t.file].path).parent_path();
    const std::filesystem::path lit_path{std::string(lit)};
    const std::string full = normal(lit_path.is_absolute() ? lit_path.string() : (base / lit_path).string());
    if (std::find(include_stack_.begin(), include_stack_.end(), full) != include_stack_.end()) {
        std::string chain;
        for (const std::string& f : include_stack_) chain += f + " -> ";
        error(t.span(s), "include cycle: " + quote(full) + " is already being read",
              "the chain is " + chain + full);
        return;
    }
    Expected<std::string, std::string> text = loader_(full);
    if (!text) {
        error(t.span(s), "cannot include " + quote(full) + ": " + text.error(),
              "includes are resolved relative to the including file's directory");
        return;
    }
    if (text->size() > kMaxFileBytes) {
        error(t.span(s), quote(full) + " is larger than 16 MiB");
        return;
    }
    total_bytes_ += text->size();
    if (total_bytes_ > kMaxTotalBytes) {
        error(t.span(s), "the included files add up to more than 64 MiB");
        return;
    }
    const Tree* tree = add_file(full, std::move(*text));
    include_stack_.push_back(full);
    process_file(*tree, depth + 1);
    include_stack_.pop_back();
}

void Checker::let(Cursor& c) {
    const Tree& t = *c.t;
    const NodeId kw = c.items[0];
    if (c.peek_kind() != NodeKind::Name) {
        if (c.peek_kind() == NodeKind::Word)
            error(t.span(c.peek()), quote(t.text_of(c.peek())) + " is a reserved word and cannot name a constant",
                  "pick another name, e.g. `" + std::string(t.text_of(c.peek())) + "_`");
        else
            error(item_span(c, kw), "expected a name after `let`", "write `let width = 0.2`");
        return;
    }
    const NodeId name_node = c.next();
    const std::string_view name = t.text_of(name_node);
    if (c.peek_kind() != NodeKind::Punct || static_cast<Tok>(t.op_of(c.peek())) != Tok::Equals) {
        error(item_span(c, name_node), "expected `=` after `let " + std::string(name) + "`",
              "write `let " + std::string(name) + " = VALUE`");
        return;
    }
    c.next();
    if (c.done()) {
        error(item_span(c, c.items[c.i - 1]), "expected a value after `=`");
        return;
    }
    visible_ = lets_.size();
    const std::optional<double> v = scalar(t, c.next());
    if (!v || !end_of(c, "the `let`")) return;
    if (function_named(name) != Fn::None) {
        error(t.span(name_node), quote(name) + " is a function and cannot name a constant");
        return;
    }
    if (const auto it = let_index_.find(name); it != let_index_.end()) {
        error(t.span(name_node), quote(name) + " is already defined",
              "it was defined at " + where(lets_[it->second].span) + "; a constant cannot be rebound");
        return;
    }
    double value = *v;
    for (std::size_t i = 0; i < options_.overrides.size(); ++i)
        if (options_.overrides[i].name == name) {
            value = options_.overrides[i].value;
            override_used_[i] = true;
        }
    let_index_.emplace(name, static_cast<std::uint32_t>(lets_.size()));
    lets_.push_back({name, value, t.span(name_node)});
}

bool Checker::has_error(const Tree& t, NodeId stmt) {
    for (const NodeId n : t.children(stmt))
        if (t.kind_of(n) == NodeKind::Error) return true;
    return false;
}

Span Checker::item_span(const Cursor& c, NodeId n) {
    const Span s = c.t->span(n);
    return {s.file, s.end, s.end + 1};
}

std::string Checker::describe_item(const Tree& t, NodeId n) {
    switch (t.kind_of(n)) {
        case NodeKind::Word:
        case NodeKind::Name:
        case NodeKind::Number: return quote(t.text_of(n));
        case NodeKind::String: return "the string " + quote(t.text_of(n));
        case NodeKind::Punct: return quote(t.text_of(n));
        case NodeKind::Vector: return "a vector";
        case NodeKind::Block: return "a block `{ ... }`";
        default: return "an expression";
    }
}

void Checker::expected_one_of(const Cursor& c, NodeId word, std::string_view what,
                              const std::vector<std::string_view>& words, std::string help) {
    const Tree& t = *c.t;
    if (help.empty() && c.peek_kind() == NodeKind::Name) help = did_you_mean(t.text_of(c.peek()), words);
    error(c.done() ? item_span(c, word) : t.span(c.peek()),
          "expected " + std::string(what) + " (" + join_words(words) + ")" +
              (c.done() ? "" : ", found " + describe_item(t, c.peek())),
          help);
}

bool Checker::end_of(Cursor& c, std::string_view what) {
    if (c.done()) return true;
    const NodeId n = c.peek();
    error(c.t->span(n), "unexpected " + describe_item(*c.t, n) + " after " + std::string(what),
          c.t->kind_of(n) == NodeKind::Block ? "this statement takes no block" : "one statement per line, or separate them with `;`");
    return false;
}

}  // namespace qs::dsl::check
