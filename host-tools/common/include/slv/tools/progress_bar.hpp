#pragma once
// A progress bar for long host-tool runs: redrawn in place on a terminal, a line every 10 % when
// the output is a file or a pipe (CI logs stay readable).
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace slv::tools {

class ProgressBar {
public:
    ProgressBar(std::string label, std::uint64_t total, std::FILE* out = stderr);

    // Shows `done` of `total` steps (monotonic; at most a redraw every 100 ms on a terminal).
    void update(std::uint64_t done);
    // Completes the bar (100 %, final rate) and ends its line.
    void finish();

private:
    void draw(std::uint64_t done, bool final_draw);

    std::string label_;
    std::uint64_t total_;
    std::FILE* out_;
    bool terminal_;
    int last_decile_ = -1;
    std::chrono::steady_clock::time_point start_;
    std::chrono::steady_clock::time_point last_draw_;
    bool finished_ = false;
};

}  // namespace slv::tools
