#include "report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include <sys/wait.h>

#include "engine/util/error.hpp"

namespace bench {

std::string Table::markdown() const {
    std::string out = "### " + title + "\n\n|";
    for (const auto& h : header) out += " " + h + " |";
    out += "\n|";
    for (size_t i = 0; i < header.size(); ++i) out += "---|";
    out += "\n";
    for (const auto& row : rows) {
        out += "|";
        for (const auto& cell : row) out += " " + cell + " |";
        out += "\n";
    }
    return out;
}

std::string Table::csv() const {
    auto quote = [](const std::string& s) {
        return s.find_first_of(",\"") == std::string::npos ? s : "\"" + s + "\"";
    };
    std::string out;
    for (size_t i = 0; i < header.size(); ++i) out += (i ? "," : "") + quote(header[i]);
    out += "\n";
    for (const auto& row : rows) {
        for (size_t i = 0; i < row.size(); ++i) out += (i ? "," : "") + quote(row[i]);
        out += "\n";
    }
    return out;
}

void write_text(const std::filesystem::path& path, const std::string& text) {
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
    std::ofstream out(path);
    out << text;
    if (!out) eng::fail("cannot write {}", path.string());
}

std::string fmt_ms(double median, double mad) {
    return fmt::format("{:.2f} ± {:.2f}", median, mad);
}

bool plot(const std::filesystem::path& stem, const Plot& p) {
    std::string dat;
    for (const auto& row : p.rows) {
        for (size_t i = 0; i < row.size(); ++i) {
            dat += (i ? " " : "") +
                   (std::isnan(row[i]) ? std::string("NaN") : fmt::format("{:.6g}", row[i]));
        }
        dat += "\n";
    }
    const auto dat_path = stem.string() + ".dat";
    write_text(dat_path, dat);
    std::string gp = fmt::format(
        "set terminal pngcairo size 900,560 font 'Sans,10'\nset output '{}.png'\nset title '{}'\n"
        "set xlabel '{}'\nset ylabel '{}'\nset grid\nset key outside right\nset datafile missing "
        "'NaN'\n",
        stem.string(), p.title, p.xlabel, p.ylabel);
    if (p.log_x) gp += "set logscale x 2\n";
    if (p.log_y) gp += "set logscale y\n";
    gp += "plot ";
    for (size_t i = 0; i < p.series.size(); ++i) {
        const bool dashed = i < p.dashed.size() && p.dashed[i];
        gp += fmt::format("{}'{}' using 1:{} with linespoints title '{}' dt {} lw 2 pt {}",
                          i ? ", " : "", dat_path, i + 2, p.series[i], dashed ? 2 : 1,
                          int(i % 8 + 1));
    }
    gp += "\n";
    const auto gp_path = stem.string() + ".gp";
    write_text(gp_path, gp);
    const std::string cmd = fmt::format("gnuplot '{}' 2>&1", gp_path);
    std::FILE* pipe = ::popen(cmd.c_str(), "r");
    if (!pipe) return false;
    std::string output;
    char buffer[512];
    while (std::fgets(buffer, sizeof buffer, pipe)) output += buffer;
    const int status = ::pclose(pipe);
    if (status != 0) {
        // The shell's 127: no gnuplot at all; anything else is gnuplot's own complaint (a table
        // without a finite value has no range to plot).
        const bool missing = WIFEXITED(status) && WEXITSTATUS(status) == 127;
        std::fprintf(stderr, "\nlpv_bench: gnuplot failed for %s%s:\n%s", gp_path.c_str(),
                     missing ? " (it is not installed: install gnuplot-nox; bash .ci/setup does)"
                             : " (its table may have no finite value to plot)",
                     output.c_str());
        return false;
    }
    return true;
}

}  // namespace bench
