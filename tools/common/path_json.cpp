#include "tools/common/path_json.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "tools/common/json_file.hpp"

namespace qs::cli {

Expected<std::vector<double>, std::string> load_path_json(const std::string& file, const Model& model) {
    auto read = read_json_file(file);
    if (!read) return fail(read.error());
    const nlohmann::json& doc = *read;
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

Expected<std::vector<std::uint16_t>, std::string> load_sequence_json(const std::string& file, const Model& model) {
    auto read = read_json_file(file);
    if (!read) return fail(read.error());
    const nlohmann::json& doc = *read;
    const nlohmann::json* names = nullptr;
    if (doc.is_object() && doc.contains("sequence") && doc["sequence"].is_object() &&
        doc["sequence"].contains("levels") && doc["sequence"]["levels"].is_array())
        names = &doc["sequence"]["levels"];
    if (!names) return model.problem.sequences.front().levels;
    std::vector<std::uint16_t> out;
    for (const auto& name : *names) {
        std::size_t k = 0;
        while (k < model.levels.size() && !(name.is_string() && name.get<std::string>() == model.levels[k].name)) ++k;
        if (k == model.levels.size())
            return fail(file + ": sequence level " + name.dump() + " is not a level of robot `" + model.robot_name + "`");
        out.push_back(static_cast<std::uint16_t>(k));
    }
    return out;
}

}  // namespace qs::cli
