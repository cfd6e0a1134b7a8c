#include "tools/bench/report.hpp"

namespace qs::bench {

namespace {

std::string escaped(const std::string& text) {
    std::string out;
    for (const char c : text) {
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            default: out += c;
        }
    }
    return out;
}

std::string html(const Table& t) {
    std::string out = "<table>\n<tr>";
    for (std::size_t c = 0; c < t.header.size(); ++c)
        out += std::string(t.numeric[c] ? "<th class=\"n\">" : "<th>") + escaped(t.header[c]) + "</th>";
    out += "</tr>\n";
    for (const auto& row : t.rows) {
        out += "<tr>";
        for (std::size_t c = 0; c < row.size(); ++c)
            out += std::string(t.numeric[c] ? "<td class=\"n\">" : "<td>") + escaped(row[c]) + "</td>";
        out += "</tr>\n";
    }
    return out + "</table>\n";
}

}  // namespace

std::string report_html(const Summary& s, const std::string& title,
                        const std::vector<std::pair<std::string, std::string>>& plots) {
    std::string page = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
                       escaped(title) +
                       "</title>\n<style>\n"
                       "  body { font: 14px sans-serif; margin: 24px; color: #223; }\n"
                       "  table { border-collapse: collapse; margin: 8px 0 16px; }\n"
                       "  th, td { border: 1px solid #ccd; padding: 3px 8px; }\n"
                       "  th { background: #eef; } .n { text-align: right; }\n"
                       "  figure { display: inline-block; margin: 8px 16px 8px 0; }\n"
                       "</style>\n</head>\n<body>\n<h1>" +
                       escaped(title) + "</h1>\n<p>" + escaped(summary_preamble(s)) + "</p>\n";
    for (const GroupSummary& g : s.groups) {
        page += "<h2>" + escaped(group_heading(g)) + "</h2>\n" + html(sequence_table(g));
        if (g.paper.valid) page += "<p>" + escaped(paper_sentence(g)) + "</p>\n";
        if (!g.vs_ompl.empty()) page += html(vs_ompl_table(g));
    }
    page += "<h2>Plots</h2>\n";
    for (const auto& [name, svg] : plots)
        page += "<figure>\n" + svg + "<figcaption>" + escaped(name) + "</figcaption>\n</figure>\n";
    return page + "</body>\n</html>\n";
}

}  // namespace qs::bench
