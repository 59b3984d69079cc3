#include "samples/timing_stats.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace samples {

Summary summarize(std::vector<double> v) {
    Summary s;
    s.samples = v.size();
    if (v.empty()) return s;
    std::sort(v.begin(), v.end());
    auto median_of = [](const std::vector<double>& x) {
        const size_t n = x.size();
        return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
    };
    s.median = median_of(v);
    s.min = v.front();
    s.max = v.back();
    s.mean = std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
    std::vector<double> dev;
    for (double x : v) dev.push_back(std::abs(x - s.median));
    std::sort(dev.begin(), dev.end());
    s.mad = median_of(dev);
    return s;
}

void TimingStats::add(const std::string& node, double ms) {
    auto [it, inserted] = values_.try_emplace(node);
    if (inserted) order_.push_back(node);
    it->second.push_back(ms);
}

void TimingStats::add_frame(double total_ms) {
    frames_.push_back(total_ms);
}

Summary TimingStats::node(const std::string& name) const {
    auto it = values_.find(name);
    return it == values_.end() ? Summary{} : summarize(it->second);
}

std::string TimingStats::table() const {
    std::string out = fmt::format("  {:<34} {:>10} {:>10} {:>10} {:>8}\n", "node (GPU ms)",
                                  "median", "min", "max", "MAD");
    for (const auto& n : order_) {
        const Summary s = node(n);
        out += fmt::format("  {:<34} {:>10.3f} {:>10.3f} {:>10.3f} {:>8.3f}\n", n, s.median, s.min,
                           s.max, s.mad);
    }
    const Summary f = frame();
    out += fmt::format("  {:<34} {:>10.3f} {:>10.3f} {:>10.3f} {:>8.3f}\n", "total", f.median,
                       f.min, f.max, f.mad);
    return out;
}

}  // namespace samples
