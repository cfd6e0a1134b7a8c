// The checker's entry points: the disk loader and compile() (the checker itself is in check_*.cpp).
#include "dsl/compile.hpp"

#include <filesystem>
#include <fstream>

#include "dsl/checker.hpp"

namespace qs::dsl {

Loader disk_loader() {
    return [](const std::string& path) -> Expected<std::string, std::string> {
        std::error_code ec;
        if (!std::filesystem::is_regular_file(path, ec)) return fail<std::string>(std::filesystem::exists(path, ec) ? "not a regular file" : "no such file");
        const auto size = std::filesystem::file_size(path, ec);
        if (ec) return fail<std::string>("cannot read it");
        if (size > kMaxFileBytes) return fail<std::string>("larger than 16 MiB");
        std::ifstream in(path, std::ios::binary);
        if (!in) return fail<std::string>("cannot open it");
        std::string text(static_cast<std::size_t>(size), '\0');
        in.read(text.data(), static_cast<std::streamsize>(size));
        if (!in) return fail<std::string>("cannot read it");
        return text;
    };
}

Expected<Model, Diagnostics> compile(std::string_view path, std::string_view text, const CompileOptions& options,
                                     const Loader& loader, const Limits& limits) {
    check::Checker checker(options, loader, limits);
    return checker.run(path, text);
}

}  // namespace qs::dsl
