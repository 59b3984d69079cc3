#pragma once
// A small table-driven command-line parser: every option is declared once with its help text, so
// --help always documents every option. Values are checked; a bad one is an error naming it.
#include <functional>
#include <string>
#include <vector>

namespace samples {

class Cli {
public:
    Cli(std::string program, std::string summary);

    // An option taking a value ("--width 1280" or "--width=1280").
    void option(std::string name, std::string value_name, std::string help,
                std::function<void(const std::string&)> apply);
    // A switch without value.
    void flag(std::string name, std::string help, std::function<void()> apply);
    void section(std::string title);

    // Returns false when --help was given (help printed). Throws eng::Error on a bad option.
    bool parse(int argc, char** argv);
    // Whether the last parse met option `name`.
    bool given(const std::string& name) const;
    // Throws eng::Error where both options were given: they say the same thing two ways.
    void exclusive(const std::string& a, const std::string& b) const;
    std::string help() const;

    // Value parsers that name the option in their errors.
    static uint32_t to_uint(const std::string& option, const std::string& value, uint32_t min,
                            uint32_t max);
    static float to_float(const std::string& option, const std::string& value, float min,
                          float max);
    static std::vector<float> to_floats(const std::string& option, const std::string& value,
                                        size_t count);
    static bool to_bool(const std::string& option, const std::string& value);
    // A comma-separated list: no empty item, none twice.
    static std::vector<std::string> to_list(const std::string& option, const std::string& value);

private:
    struct Entry {
        std::string name, value_name, help;
        std::function<void(const std::string&)> apply;
        bool is_flag = false;
        bool is_section = false;
    };
    std::string program_, summary_;
    std::vector<Entry> entries_;
    std::vector<std::string> given_;
};

}  // namespace samples
