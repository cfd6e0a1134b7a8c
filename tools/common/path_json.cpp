#include "tools/common/path_json.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

namespace qs::cli {

Expected<std::vector<double>, std::string> load_path_json(const std::string& file, const Model& model) {
    std::ifstream in(file, std::ios::binary);
    if (!in) return fail(file + ": cannot read the file");
    std::stringstream buffer;
    buffer << in.rdbuf();
    const nlohmann::json doc = nlohmann::json::parse(buffer.str(), nullptr, /*allow_exceptions=*/false);
    if (doc.is_discarded()) return fail(file + ": not valid JSON");
    if (!doc.is_object() || !doc.contains("path") || !doc["path"].is_array())
        return fail(file + ": no \"path\" array (expected a result written by `qsplan FILE.qs --out`)");
    const std::size_t stride = model.full_level().stride;
    std::vector<double> out;
    std::size_t index = 0;
    for (const auto& q : doc["path"]) {
        if (!q.is_array() || q.size() != stride)
            return fail(file + ": path configuration " + std::to_string(index) + " should have " +
                        std::to_string(stride) + " numbers for robot `" + model.robot_name + "`");
        for (const auto& v : q) {
            if (!v.is_number() || !std::isfinite(v.get<double>()))
                return fail(file + ": path configuration " + std::to_string(index) + " holds a non-number");
            out.push_back(v.get<double>());
        }
        ++index;
    }
    return out;
}

}  // namespace qs::cli
