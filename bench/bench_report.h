// The figures a benchmark prints, also as JSON: every bench_* takes --json, and then writes its
// usual text to stderr and one JSON object to stdout:
//
//   {"bench": "bench_fog", "device": "...", "figures": [{"name": "...", "value": 1.23,
//    "unit": "ms"}, ...]}
//
// bench/run-all.sh runs them all with --json and writes one table. A figure is added where it is
// printed, from the same variable, so that the two outputs cannot disagree.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstring>
#include <string>
#include <unistd.h>

namespace meridian::bench {

class Report {
  public:
    // Removes --json from argv (so that the benchmark's own option parsing never sees it) and,
    // when it was given, sends stdout to stderr until finish().
    Report(const char* bench, int& argc, char** argv) : bench_(bench) {
        int out = 1;
        for (int i = 1; i < argc; ++i) {
            if (!std::strcmp(argv[i], "--json"))
                json_ = true;
            else
                argv[out++] = argv[i];
        }
        argc = out;
        argv[argc] = nullptr;
        if (json_) {
            std::fflush(stdout);
            stdout_ = dup(1);
            dup2(2, 1);
        }
    }
    Report(const Report&) = delete;
    Report& operator=(const Report&) = delete;
    ~Report() {
        if (stdout_ >= 0) restoreStdout();
    }

    bool json() const { return json_; }
    void device(const std::string& name) { device_ = name; }
    void add(const std::string& name, double value, const std::string& unit) {
        figures_.push_back({{"name", name}, {"value", value}, {"unit", unit}});
    }

    // Prints the JSON object (when --json was given) and returns `exitCode`.
    int finish(int exitCode) {
        if (!json_) return exitCode;
        restoreStdout();
        nlohmann::json j = {{"bench", bench_}, {"device", device_}, {"figures", figures_}};
        if (exitCode != 0) j["exit_code"] = exitCode;
        std::fputs((j.dump(1) + "\n").c_str(), stdout);
        std::fflush(stdout);
        return exitCode;
    }

  private:
    void restoreStdout() {
        std::fflush(stdout);
        dup2(stdout_, 1);
        close(stdout_);
        stdout_ = -1;
    }

    std::string bench_;
    std::string device_;
    nlohmann::json figures_ = nlohmann::json::array();
    bool json_ = false;
    int stdout_ = -1;
};

} // namespace meridian::bench
