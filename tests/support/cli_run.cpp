#include "tests/support/cli_run.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace qs::test {

const std::string& scratch() {
    static const std::string dir = [] {
        const std::filesystem::path d =
            std::filesystem::temp_directory_path() / ("qsplan-cli-" + std::to_string(::getpid()));
        std::filesystem::create_directories(d);
        return d.string();
    }();
    return dir;
}

Run run(const std::string& binary, const std::string& args) {
    const std::string log = scratch() + "/log.txt";
    const std::string cmd = binary + " " + args + " > " + log + " 2>&1";
    Run r;
    const int raw = std::system(cmd.c_str());
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.out = read_text(log);
    return r;
}

std::string write(const std::string& name, const std::string& text) {
    const std::string p = scratch() + "/" + name;
    std::ofstream(p) << text;
    return p;
}

std::string read_text(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

nlohmann::json read_json(const std::string& path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
}

}  // namespace qs::test
