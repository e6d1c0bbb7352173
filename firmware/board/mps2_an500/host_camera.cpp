#include "host_camera.hpp"

namespace slv::board::mps2 {

const char* describe(PgmProblem problem) {
    switch (problem) {
        case PgmProblem::None: return "ok";
        case PgmProblem::CannotOpen: return "frame file does not open on the host";
        case PgmProblem::BadHeader: return "frame file is not a binary PGM with maxval 255";
        case PgmProblem::TooLarge: return "frame is larger than 1280 x 1024";
        case PgmProblem::Truncated: return "frame file has fewer pixels than its header says";
    }
    return "unknown PGM problem";
}

void HostFileCamera::init(Clock& clock, const char* const* paths, int count, std::uint8_t* frame_buffer, std::uint32_t period_us,
                          std::uint32_t exposure_us) {
    clock_ = &clock;
    paths_ = paths;
    count_ = count < kMaxFrames ? count : kMaxFrames;
    next_ = 0;
    frame_buffer_ = frame_buffer;
    period_us_ = period_us;
    exposure_us_ = exposure_us;
    start_us_ = clock.now_us();
    recorded_ = false;
    row_frame_open_ = false;
}

CameraStatus HostFileCamera::fail(PgmProblem problem, const char* path) {
    problem_ = problem;
    problem_path_ = path;
    file_.close();
    return CameraStatus::Error;
}

CameraStatus HostFileCamera::next_frame(int& index, FrameInfo& info) {
    if (next_ >= count_) {
        return CameraStatus::EndOfStream;
    }
    std::uint64_t exposure_start = clock_->now_us();
    if (period_us_ > 0) {
        const std::uint64_t now = exposure_start;
        const std::uint64_t due = start_us_ + std::uint64_t{static_cast<std::uint32_t>(next_)} * period_us_;
        if (now < due) {
            return CameraStatus::NotReady;
        }
        // The newest frame exposed by now; the ones before it are gone.
        const std::uint64_t newest = (now - start_us_) / period_us_;
        if (newest >= static_cast<std::uint64_t>(count_)) {
            next_ = count_;
            return CameraStatus::EndOfStream;
        }
        next_ = static_cast<int>(newest);
        exposure_start = start_us_ + newest * period_us_;
    }
    index = next_++;
    info.sequence = static_cast<std::uint32_t>(index);
    info.exposure_start_us = recorded_ ? recorded_first_us_ + std::uint64_t{info.sequence} * recorded_interval_us_ : exposure_start;
    info.exposure_us = exposure_us_;
    return CameraStatus::Ready;
}

PgmProblem HostFileCamera::open_pgm(const char* path, std::uint16_t& width, std::uint16_t& height) {
    if (!file_.open(path, HostFile::Mode::ReadBinary)) {
        return PgmProblem::CannotOpen;
    }
    std::array<std::uint8_t, 32> head{};
    const long read = file_.read(head);
    if (read < 8 || head[0] != 'P' || head[1] != '5') {
        return PgmProblem::BadHeader;
    }
    const auto got = static_cast<std::size_t>(read);
    // Three decimal numbers after "P5", separated by whitespace, then exactly one whitespace byte.
    std::uint32_t numbers[3] = {0, 0, 0};
    std::size_t at = 2;
    for (std::uint32_t& number : numbers) {
        const std::size_t before = at;
        while (at < got && (head[at] == ' ' || head[at] == '\n' || head[at] == '\r' || head[at] == '\t')) ++at;
        if (at == before) return PgmProblem::BadHeader;
        const std::size_t digits_start = at;
        while (at < got && head[at] >= '0' && head[at] <= '9' && at - digits_start < 6) {
            number = number * 10u + static_cast<std::uint32_t>(head[at] - '0');
            ++at;
        }
        if (at == digits_start) return PgmProblem::BadHeader;
    }
    if (at >= got || !(head[at] == ' ' || head[at] == '\n' || head[at] == '\r' || head[at] == '\t') || numbers[2] != 255 ||
        numbers[0] == 0 || numbers[1] == 0) {
        return PgmProblem::BadHeader;
    }
    if (numbers[0] > image::kMaxWidth || numbers[1] > image::kMaxHeight) {
        return PgmProblem::TooLarge;
    }
    width = static_cast<std::uint16_t>(numbers[0]);
    height = static_cast<std::uint16_t>(numbers[1]);
    if (!file_.seek(static_cast<std::uint32_t>(at + 1))) {
        return PgmProblem::Truncated;
    }
    return PgmProblem::None;
}

CameraStatus HostFileCamera::frame_ready(FrameInfo& info, image::ImageView& view) {
    int index = 0;
    const CameraStatus status = next_frame(index, info);
    if (status != CameraStatus::Ready) {
        return status;
    }
    const char* path = paths_[index];
    const PgmProblem problem = open_pgm(path, info.width, info.height);
    if (problem != PgmProblem::None) {
        return fail(problem, path);
    }
    const std::size_t size = std::size_t{info.width} * info.height;
    if (file_.read(std::span<std::uint8_t>(frame_buffer_, size)) != static_cast<long>(size)) {
        return fail(PgmProblem::Truncated, path);
    }
    file_.close();
    view = image::ImageView{frame_buffer_, info.width, info.height, info.width};
    return CameraStatus::Ready;
}

CameraStatus HostFileCamera::row_ready(RowView& row) {
    if (!row_frame_open_) {
        int index = 0;
        const CameraStatus status = next_frame(index, row_frame_);
        if (status != CameraStatus::Ready) {
            return status;
        }
        const char* path = paths_[index];
        const PgmProblem problem = open_pgm(path, row_frame_.width, row_frame_.height);
        if (problem != PgmProblem::None) {
            return fail(problem, path);
        }
        problem_path_ = path;
        row_frame_open_ = true;
        row_next_ = 0;
    }
    if (file_.read(std::span<std::uint8_t>(row_buffer_.data(), row_frame_.width)) != static_cast<long>(row_frame_.width)) {
        row_frame_open_ = false;
        return fail(PgmProblem::Truncated, problem_path_);
    }
    row.pixels = row_buffer_.data();
    row.v = row_next_++;
    row.frame = row_frame_;
    if (row_next_ == row_frame_.height) {
        row_frame_open_ = false;
        file_.close();
    }
    return CameraStatus::Ready;
}

}  // namespace slv::board::mps2
