#pragma once
// Per-node GPU times over many frames: median, min, max, and a robust spread (median absolute
// deviation), for the app's summary and the benchmark.
#include <map>
#include <string>
#include <vector>

namespace samples {

struct Summary {
    double median = 0, min = 0, max = 0, mad = 0, mean = 0;
    size_t samples = 0;
};

Summary summarize(std::vector<double> values);

class TimingStats {
public:
    void add(const std::string& node, double ms);
    void add_frame(double total_ms);
    // Nodes in the order they were first seen.
    const std::vector<std::string>& nodes() const { return order_; }
    Summary node(const std::string& name) const;
    Summary frame() const { return summarize(frames_); }
    std::string table() const;  // aligned text: node, median, min, max, MAD

private:
    std::vector<std::string> order_;
    std::map<std::string, std::vector<double>> values_;
    std::vector<double> frames_;
};

}  // namespace samples
