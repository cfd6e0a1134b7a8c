#include "tools/common/json_file.hpp"

#include <fstream>
#include <sstream>

namespace qs::cli {

Expected<nlohmann::json, std::string> read_json_file(const std::string& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) return fail(file + ": cannot read the file");
    std::stringstream buffer;
    buffer << in.rdbuf();
    nlohmann::json doc = nlohmann::json::parse(buffer.str(), nullptr, /*allow_exceptions=*/false);
    if (doc.is_discarded()) return fail(file + ": not valid JSON");
    return doc;
}

}  // namespace qs::cli
