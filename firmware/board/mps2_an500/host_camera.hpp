#pragma once
// The camera on QEMU: frames are binary PGM files on the host (P5, maxval 255, the format of
// tests/golden/), read through semihosting into the frame buffer in external RAM, or row by row
// into one row buffer (line streaming: no frame buffer is touched).
//
// Pacing: with a frame period, frame n is exposed at start + n * period (device time); a loop
// that asks later than the next frame's exposure gets the newest exposed frame and the ones in
// between are lost, as on a real camera (FrameInfo::sequence jumps). Without one (period 0) every
// file is a frame, delivered when asked for.
#include <array>
#include <cstdint>

#include "../board.hpp"
#include "host_files.hpp"

namespace slv::board::mps2 {

enum class PgmProblem : std::uint8_t {
    None,
    CannotOpen,  // the host file does not open
    BadHeader,   // not "P5 <width> <height> 255" and one whitespace byte
    TooLarge,    // wider or taller than 1280 x 1024
    Truncated,   // fewer pixel bytes than width x height
};
[[nodiscard]] const char* describe(PgmProblem problem);

class HostFileCamera final : public Camera {
public:
    static constexpr int kMaxFrames = 64;

    // `paths`: the frames in order (kept by the caller); `frame_buffer`: kMaxWidth x kMaxHeight bytes.
    void init(Clock& clock, const char* const* paths, int count, std::uint8_t* frame_buffer, std::uint32_t period_us,
              std::uint32_t exposure_us);

    // The files are a recording with known exposure times: frame n is stamped first_us + n x
    // interval_us instead of the device clock's time (bit-for-bit tests; after init()).
    void stamp_recorded(std::uint64_t first_us, std::uint32_t interval_us) {
        recorded_ = true;
        recorded_first_us_ = first_us;
        recorded_interval_us_ = interval_us;
    }

    CameraStatus frame_ready(FrameInfo& info, image::ImageView& view) override;
    void release_frame() override {}
    CameraStatus row_ready(RowView& row) override;

    // Why the last Error happened, and in which file.
    [[nodiscard]] PgmProblem last_problem() const { return problem_; }
    [[nodiscard]] const char* last_path() const { return problem_path_; }

private:
    // The frame due now: index into paths_ (-1: none yet), after pacing; EndOfStream past the end.
    CameraStatus next_frame(int& index, FrameInfo& info);
    CameraStatus fail(PgmProblem problem, const char* path);
    PgmProblem open_pgm(const char* path, std::uint16_t& width, std::uint16_t& height);

    Clock* clock_ = nullptr;
    const char* const* paths_ = nullptr;
    int count_ = 0;
    int next_ = 0;  // next file to deliver
    std::uint8_t* frame_buffer_ = nullptr;
    std::uint32_t period_us_ = 0;
    std::uint32_t exposure_us_ = 0;
    std::uint64_t start_us_ = 0;
    bool recorded_ = false;
    std::uint64_t recorded_first_us_ = 0;
    std::uint32_t recorded_interval_us_ = 0;
    HostFile file_{};
    PgmProblem problem_ = PgmProblem::None;
    const char* problem_path_ = "";
    // Row mode: the frame being streamed.
    bool row_frame_open_ = false;
    std::uint16_t row_next_ = 0;
    FrameInfo row_frame_{};
    std::array<std::uint8_t, image::kMaxWidth> row_buffer_{};
};

}  // namespace slv::board::mps2
