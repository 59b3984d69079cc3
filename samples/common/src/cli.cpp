#include "samples/cli.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "engine/util/error.hpp"

namespace samples {

Cli::Cli(std::string program, std::string summary)
    : program_(std::move(program)), summary_(std::move(summary)) {
    flag("--help", "print this help and exit", [] {});
}

void Cli::option(std::string name, std::string value_name, std::string help,
                 std::function<void(const std::string&)> apply) {
    entries_.push_back({std::move(name), std::move(value_name), std::move(help), std::move(apply)});
}

void Cli::flag(std::string name, std::string help, std::function<void()> apply) {
    entries_.push_back({std::move(name), "", std::move(help),
                        [apply = std::move(apply)](const std::string&) { apply(); }, true});
}

void Cli::section(std::string title) {
    Entry e;
    e.name = std::move(title);
    e.is_section = true;
    entries_.push_back(std::move(e));
}

std::string Cli::help() const {
    std::string out = fmt::format("usage: {} [options]\n\n{}\n", program_, summary_);
    for (const Entry& e : entries_) {
        if (e.is_section) {
            out += fmt::format("\n{}:\n", e.name);
            continue;
        }
        const std::string left = e.is_flag ? e.name : e.name + " " + e.value_name;
        out += fmt::format("  {:<30} {}\n", left, e.help);
    }
    return out;
}

bool Cli::parse(int argc, char** argv) {
    given_.clear();
    for (int i = 1; i < argc; ++i) {
        std::string arg = argv[i];
        std::string value;
        bool has_value = false;
        if (const auto eq = arg.find('='); arg.rfind("--", 0) == 0 && eq != std::string::npos) {
            value = arg.substr(eq + 1);
            arg = arg.substr(0, eq);
            has_value = true;
        }
        if (arg == "--help" || arg == "-h") {
            std::fputs(help().c_str(), stdout);
            return false;
        }
        const Entry* entry = nullptr;
        for (const Entry& e : entries_) {
            if (!e.is_section && e.name == arg) entry = &e;
        }
        if (!entry) eng::fail("unknown option '{}' (see --help)", arg);
        given_.push_back(arg);
        if (entry->is_flag) {
            if (has_value) eng::fail("option {} takes no value", arg);
            entry->apply("");
            continue;
        }
        if (!has_value) {
            if (i + 1 >= argc) eng::fail("option {} needs a value ({})", arg, entry->value_name);
            value = argv[++i];
            // "--out --validation": the value was forgotten, not a folder named --validation.
            // A value that really starts with "--" can be given as --out=--name.
            if (value.rfind("--", 0) == 0) {
                eng::fail(
                    "option {} needs a value ({}), got the option '{}' (write {}=VALUE "
                    "for a value that starts with --)",
                    arg, entry->value_name, value, arg);
            }
        }
        if (value.empty())
            eng::fail("option {} needs a value ({}), got ''", arg, entry->value_name);
        entry->apply(value);
    }
    return true;
}

bool Cli::given(const std::string& name) const {
    return std::find(given_.begin(), given_.end(), name) != given_.end();
}

void Cli::exclusive(const std::string& a, const std::string& b) const {
    if (given(a) && given(b)) eng::fail("{} and {} cannot both be given; choose one", a, b);
}

uint32_t Cli::to_uint(const std::string& option, const std::string& value, uint32_t min,
                      uint32_t max) {
    uint64_t v = 0;
    const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
    const bool whole = end == value.data() + value.size();
    // A negative or too large whole number is a number out of range, not "not a number".
    const bool negative = value.size() > 1 && value[0] == '-' &&
                          value.find_first_not_of("0123456789", 1) == std::string::npos;
    if (negative || (whole && ec == std::errc::result_out_of_range)) {
        eng::fail("{} = {} is out of range [{}, {}]", option, value, min, max);
    }
    if (ec != std::errc() || !whole) {
        eng::fail("{} expects a whole number, got '{}'", option, value);
    }
    if (v < min || v > max) eng::fail("{} = {} is out of range [{}, {}]", option, value, min, max);
    return static_cast<uint32_t>(v);
}

float Cli::to_float(const std::string& option, const std::string& value, float min, float max) {
    // Parsed as a double, so that 1e40 is a number out of range rather than not a number.
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(value.c_str(), &end);
    const bool whole = !value.empty() && !std::isspace(static_cast<unsigned char>(value[0])) &&
                       end == value.c_str() + value.size();
    if (!whole) eng::fail("{} expects a number, got '{}'", option, value);
    if (std::isnan(v) || (std::isinf(v) && errno != ERANGE)) {
        eng::fail("{} expects a finite number, got '{}'", option, value);
    }
    if (!(v >= double(min) && v <= double(max))) {
        eng::fail("{} = {} is out of range [{}, {}]", option, value, min, max);
    }
    return static_cast<float>(v);
}

std::vector<float> Cli::to_floats(const std::string& option, const std::string& value,
                                  size_t count) {
    std::vector<float> out;
    std::stringstream in(value);
    std::string part;
    while (std::getline(in, part, ',')) out.push_back(to_float(option, part, -1e9f, 1e9f));
    // getline drops a trailing empty field: "1,2,3," is as wrong as ",1,2,3".
    if (out.size() != count || (!value.empty() && value.back() == ',')) {
        eng::fail("{} expects {} comma-separated numbers, got '{}'", option, count, value);
    }
    return out;
}

bool Cli::to_bool(const std::string& option, const std::string& raw) {
    std::string value = raw;
    for (char& c : value) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (value == "on" || value == "1" || value == "true" || value == "yes") return true;
    if (value == "off" || value == "0" || value == "false" || value == "no") return false;
    eng::fail("{} expects on or off, got '{}'", option, raw);
}

std::vector<std::string> Cli::to_list(const std::string& option, const std::string& value) {
    std::vector<std::string> out;
    size_t start = 0;
    while (true) {
        const size_t comma = value.find(',', start);
        std::string item =
            value.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        if (item.empty()) {
            eng::fail("{} '{}': an empty item in the comma-separated list", option, value);
        }
        if (std::find(out.begin(), out.end(), item) != out.end()) {
            eng::fail("{}: '{}' is listed twice", option, item);
        }
        out.push_back(std::move(item));
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return out;
}

}  // namespace samples
