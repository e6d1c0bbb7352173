#include "slv/tools/progress_bar.hpp"

#include <algorithm>
#include <unistd.h>

namespace slv::tools {

ProgressBar::ProgressBar(std::string label, std::uint64_t total, std::FILE* out)
    : label_(std::move(label)),
      total_(std::max<std::uint64_t>(total, 1)),
      out_(out),
      terminal_(isatty(fileno(out)) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_ - std::chrono::seconds(1)) {}

void ProgressBar::update(std::uint64_t done) {
    done = std::min(done, total_);
    const auto now = std::chrono::steady_clock::now();
    if (terminal_) {
        if (now - last_draw_ >= std::chrono::milliseconds(100)) {
            draw(done, false);
            last_draw_ = now;
        }
        return;
    }
    const int decile = static_cast<int>(done * 10 / total_);
    if (decile != last_decile_) {
        last_decile_ = decile;
        draw(done, false);
    }
}

void ProgressBar::finish() {
    if (!finished_) {
        finished_ = true;
        draw(total_, true);
    }
}

void ProgressBar::draw(std::uint64_t done, bool final_draw) {
    constexpr int kWidth = 30;
    const double fraction = static_cast<double>(done) / static_cast<double>(total_);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double rate = seconds > 0.0 ? static_cast<double>(done) / seconds : 0.0;
    const double remaining = rate > 0.0 ? static_cast<double>(total_ - done) / rate : 0.0;
    const int filled = static_cast<int>(fraction * kWidth);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kWidth, ' ');
    std::fprintf(out_, "%s%s [%s] %3.0f %% %llu/%llu  %.1f/s  %s %.0f s%s", terminal_ ? "\r" : "", label_.c_str(),
                 bar.c_str(), 100.0 * fraction, static_cast<unsigned long long>(done),
                 static_cast<unsigned long long>(total_), rate, final_draw ? "took" : "ETA",
                 final_draw ? seconds : remaining, terminal_ && !final_draw ? "" : "\n");
    std::fflush(out_);
}

}  // namespace slv::tools
