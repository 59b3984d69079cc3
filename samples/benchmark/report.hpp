#pragma once
// Output of the benchmark: Markdown tables (printed and written), CSV, JSON and gnuplot plots.
#include <filesystem>
#include <string>
#include <vector>

namespace bench {

// A table: a header row and rows of cells (numbers already formatted as text).
struct Table {
    std::string title;
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;

    std::string markdown() const;
    std::string csv() const;
};

void write_text(const std::filesystem::path& path, const std::string& text);

// A line plot made by gnuplot (pngcairo) from columns of numbers: x, then one column per series.
struct Plot {
    std::string title, xlabel, ylabel;
    bool log_x = false, log_y = false;
    std::vector<std::string> series;        // names
    std::vector<bool> dashed;               // per series (the paper's figures)
    std::vector<std::vector<double>> rows;  // x, y0, y1, ... (NaN: missing)
};

// Writes <stem>.dat and <stem>.gp and runs gnuplot to make <stem>.png. Returns false (after
// saying why on stderr) when gnuplot is missing or fails; the data files stay.
bool plot(const std::filesystem::path& stem, const Plot& p);

std::string fmt_ms(double median, double mad);

}  // namespace bench
