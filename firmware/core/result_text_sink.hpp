#pragma once
// A FrameSink for tests and bring-up, until the protocol's packet encoder replaces it: writes each
// frame's extraction result to the link as text, line for line the "result" section of the golden
// vectors (tests/unit/golden_io.hpp, format_result), so that a host script can compare the
// device's output with tests/golden/*.expected. It waits for the link (services it until every
// byte is taken): for bring-up only, never in a timed loop.
#include <array>
#include <cstddef>
#include <cstdint>

#include "frame_loop.hpp"

namespace slv::firmware {

class ResultTextSink final : public FrameSink {
public:
    explicit ResultTextSink(board::Link& link) : link_(link) {}
    bool emit(const FrameReport& report) override;

private:
    void text(const char* s);
    void number(std::int64_t value);
    void end_line();
    void flush();

    board::Link& link_;
    std::array<std::uint8_t, 256> line_{};
    std::size_t used_ = 0;
};

}  // namespace slv::firmware
