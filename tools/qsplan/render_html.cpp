#include "tools/qsplan/render_html.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string_view>

#include "tools/qsplan/viewer_assets.hpp"  // generated from tools/qsplan/viewer/ at configure time
#include "tools/qsplan/viewer_data.hpp"

namespace qs::cli {

namespace {

Expected<std::string, std::string> read_library(const std::string& file) {
    std::ifstream in(file, std::ios::binary);
    std::stringstream text;
    if (in) text << in.rdbuf();
    if (!in || text.str().empty())
        return fail("cannot read " + file + " (three.js r111 from Debian's libjs-three: tools/install-deps.sh "
                    "installs it; QSPLAN_THREE_DIR names another directory)");
    // Inlined into a <script> element, the text must not close it early.
    std::string lower = text.str();
    for (char& c : lower) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
    if (lower.find("</script") != std::string::npos) return fail(file + " holds `</script`: cannot inline it");
    return text.str();
}

// A <script> element holding `code`.
std::string script(std::string_view code) { return "<script>\n" + std::string(code) + "\n</script>\n"; }

// JSON inside a <script> element: "</" would end it (names are identifiers, but say it once here).
std::string script_safe(std::string json) {
    for (std::size_t at = json.find("</"); at != std::string::npos; at = json.find("</", at + 3))
        json.replace(at, 2, "<\\/");
    return json;
}

void replace(std::string& page, std::string_view marker, const std::string& with) {
    const std::size_t at = page.find(marker);
    if (at != std::string::npos) page.replace(at, marker.size(), with);
}

}  // namespace

std::string three_dir() {
    const char* dir = std::getenv("QSPLAN_THREE_DIR");
    return dir && *dir ? dir : "/usr/share/javascript/three";
}

Expected<std::string, std::string> render_html(const Model& model, const std::vector<double>& path,
                                               std::span<const std::uint16_t> sequence,
                                               const std::vector<TreeDrawing>& trees) {
    const std::string dir = three_dir();
    auto three = read_library(dir + "/three.js");
    if (!three) return fail(three.error());
    auto orbit = read_library(dir + "/examples/js/controls/OrbitControls.js");
    if (!orbit) return fail(orbit.error());

    const std::string data = script_safe(viewer_data(model, path, sequence, trees).dump());
    std::string page(kViewerPage);
    replace(page, "<!--qs:title-->", model.robot_name + " - qsplan viewer");
    replace(page, "<!--qs:scripts-->",
            script(*three) + script(*orbit) + script("const QS_DATA = " + data + ";") + script(kViewerScript));
    return page;
}

}  // namespace qs::cli
