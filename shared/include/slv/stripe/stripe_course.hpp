#pragma once
// The last rows a followed stripe was seen at (Q23.8), newest last: the row of the next column is
// extrapolated along the line through the oldest and the newest, a baseline of several columns so
// that one centre moved by speckle does not turn the course. The walk to a pipe's ends
// (pipe_ends.cpp) and the following of two crossing stripes (crossing_stripes.cpp) use it.
#include <cstddef>
#include <cstdint>

namespace slv::stripe {

template <std::size_t N>
struct StripeCourse {
    static_assert(N >= 2, "a course needs two points for a slope");
    std::int32_t u[N] = {};
    std::int32_t v_q8[N] = {};
    std::size_t count = 0;

    void push(std::int32_t column, std::int32_t v) {
        if (count == N) {
            for (std::size_t i = 1; i < N; ++i) {
                u[i - 1] = u[i];
                v_q8[i - 1] = v_q8[i];
            }
            --count;
        }
        u[count] = column;
        v_q8[count] = v;
        ++count;
    }

    // |dv| < 2^18 (rows < 1024) times the distance to `column` (callers extrapolate at most 511
    // columns beyond the newest): < 2^27. One point, or all in one column: level. Needs count > 0.
    [[nodiscard]] std::int32_t predict(std::int32_t column) const {
        const std::int32_t du = u[count - 1] - u[0];
        if (du == 0) return v_q8[count - 1];
        return v_q8[count - 1] + ((v_q8[count - 1] - v_q8[0]) * (column - u[count - 1])) / du;
    }
};

}  // namespace slv::stripe
