#include "tools/bench/record.hpp"

namespace qs::bench {

using nlohmann::json;

const char* to_string(Tool tool) { return tool == Tool::Qsplan ? "qsplan" : "ompl"; }

std::string run_key(const std::string& assignment, Tool tool, const std::string& sequence, std::uint32_t run) {
    return assignment + '|' + to_string(tool) + '|' + sequence + '|' + std::to_string(run);
}

std::string RunRecord::key() const {
    return assignment + '|' + tool + '|' + sequence + '|' + std::to_string(run);
}

json to_json(const RunRecord& r) {
    json sweep = json::object();
    for (const auto& [name, value] : r.sweep) sweep[name] = value;
    json j = {{"index", r.index},
              {"tool", r.tool},
              {"planner", r.planner},
              {"assignment", r.assignment},
              {"sweep", sweep},
              {"sequence", r.sequence},
              {"levels", r.levels},
              {"dims", r.dims},
              {"dof", r.dof},
              {"run", r.run},
              {"seed", r.seed},
              {"time_limit_s", r.time_limit_s},
              {"iteration_limit", r.iteration_limit},
              {"solved", r.solved},
              {"stop", r.stop},
              {"time_s", r.time_s},
              {"simplify_time_s", r.simplify_time_s},
              {"recheck_time_s", r.recheck_time_s},
              {"iterations", r.iterations},
              {"collision_checks", r.collision_checks},
              {"simplify_checks", r.simplify_checks},
              {"nodes", r.nodes},
              {"path_length", r.path_length},
              {"waypoints", r.waypoints}};
    if (!r.error.empty()) j["error"] = r.error;
    if (!r.path_fault.empty()) j["path_fault"] = r.path_fault;
    if (r.certified >= 0) j["certified"] = r.certified == 1;
    if (!r.solved_by.empty()) {
        j["solved_by"] = r.solved_by;
        j["restart"] = r.restart;
    }
    return j;
}

Expected<RunRecord, std::string> record_from_json(const json& j) {
    if (!j.is_object()) return fail(std::string("a run is not a JSON object"));
    RunRecord r;
    // nlohmann's get<> throws on a type mismatch; the log is ours, but a hand-edited or foreign
    // line must become an error value, not an escaping exception.
    try {
        r.index = j.at("index").get<std::uint64_t>();
        r.tool = j.at("tool").get<std::string>();
        r.planner = j.value("planner", std::string("QRRT"));
        r.assignment = j.at("assignment").get<std::string>();
        if (j.contains("sweep"))
            for (const auto& [name, value] : j.at("sweep").items()) r.sweep.emplace_back(name, value.get<double>());
        r.sequence = j.at("sequence").get<std::string>();
        r.levels = j.at("levels").get<std::vector<std::string>>();
        r.dims = j.at("dims").get<std::vector<int>>();
        r.dof = j.at("dof").get<int>();
        r.run = j.at("run").get<std::uint32_t>();
        r.seed = j.at("seed").get<std::uint64_t>();
        r.time_limit_s = j.at("time_limit_s").get<double>();
        r.iteration_limit = j.value("iteration_limit", std::uint64_t{0});
        r.solved = j.at("solved").get<bool>();
        r.stop = j.value("stop", std::string());
        r.time_s = j.at("time_s").get<double>();
        r.simplify_time_s = j.value("simplify_time_s", 0.0);
        r.recheck_time_s = j.value("recheck_time_s", 0.0);
        r.iterations = j.value("iterations", std::uint64_t{0});
        r.collision_checks = j.value("collision_checks", std::uint64_t{0});
        r.simplify_checks = j.value("simplify_checks", std::uint64_t{0});
        r.nodes = j.value("nodes", std::vector<std::uint64_t>{});
        r.path_length = j.value("path_length", 0.0);
        r.waypoints = j.value("waypoints", std::uint64_t{0});
        r.error = j.value("error", std::string());
        r.path_fault = j.value("path_fault", std::string());
        if (j.contains("certified")) r.certified = j.at("certified").get<bool>() ? 1 : 0;
        r.solved_by = j.value("solved_by", std::string());
        r.restart = j.value("restart", std::uint64_t{0});
    } catch (const json::exception& e) {
        return fail(std::string("a run lacks a field or has a wrong type: ") + e.what());
    }
    if (r.tool != "qsplan" && r.tool != "ompl") return fail("a run of an unknown tool '" + r.tool + "'");
    return r;
}

}  // namespace qs::bench
