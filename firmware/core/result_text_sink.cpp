#include "result_text_sink.hpp"

namespace slv::firmware {

void ResultTextSink::flush() {
    std::size_t sent = 0;
    while (sent < used_) {
        sent += link_.write(std::span<const std::uint8_t>(line_.data() + sent, used_ - sent));
        if (sent < used_) {
            link_.service();
        }
    }
    used_ = 0;
}

void ResultTextSink::text(const char* s) {
    while (*s != '\0') {
        if (used_ == line_.size()) flush();
        line_[used_++] = static_cast<std::uint8_t>(*s++);
    }
}

void ResultTextSink::number(std::int64_t value) {
    char digits[24];
    int n = 0;
    const bool negative = value < 0;
    std::uint64_t magnitude = negative ? 0u - static_cast<std::uint64_t>(value) : static_cast<std::uint64_t>(value);
    do {
        digits[n++] = static_cast<char>('0' + magnitude % 10u);
        magnitude /= 10u;
    } while (magnitude != 0u);
    char out[26];
    int k = 0;
    if (negative) out[k++] = '-';
    while (n > 0) out[k++] = digits[--n];
    out[k] = '\0';
    text(out);
}

void ResultTextSink::end_line() {
    text("\n");
    flush();
}

bool ResultTextSink::emit(const FrameReport& report) {
    const stripe::FrameResult& r = report.result;
    text("result");
    end_line();
    text("status ");
    number(static_cast<int>(r.status));
    end_line();
    if (report.line_mode != protocol::LineMode::WholeFrame) {  // line streaming only: whole frames print as before
        text("line_mode ");
        number(static_cast<int>(report.line_mode));
        end_line();
    }
    text("eq2 max_row ");
    number(r.max_sum_row);
    text(" roi ");
    number(r.roi_top);
    text(" ");
    number(r.roi_bottom);
    end_line();
    text("peaks");
    for (std::uint8_t i = 0; i < r.peak_count; ++i) {
        text(" ");
        number(r.peak_rows[i]);
    }
    end_line();
    text("attribution ");
    number(static_cast<int>(r.attribution));
    text(" unattributed ");
    number(r.unattributed_peaks);
    text(" contested ");
    number(r.contested_peaks);
    end_line();
    const features::ImagePointQ8 points[5] = {r.boundary.p1l, r.boundary.p1r, r.boundary.p2l, r.boundary.p2r, r.centroid};
    for (const auto& p : points) {
        text("point ");
        number(p.u_q8);
        text(" ");
        number(p.v_q8);
        end_line();
    }
    for (int laser = 0; laser < 2; ++laser) {
        const stripe::StripeProfile& s = r.stripes[static_cast<std::size_t>(laser)];
        text("stripe ");
        number(laser);
        text(" status ");
        number(static_cast<int>(s.status));
        text(" pipe_peak ");
        number(s.has_pipe_peak ? 1 : 0);
        text(" ");
        number(s.pipe_peak_row);
        end_line();
        text("  seabed_peak ");
        number(s.seabed_peak_row);
        text(" region ");
        number(s.region_top);
        text(" ");
        number(s.region_bottom);
        end_line();
        text("  threshold ");
        number(s.threshold);
        text(" background ");
        number(s.background);
        text(" blobs ");
        number(s.blobs_kept);
        text(" removed ");
        number(s.blobs_removed);
        end_line();
        text("  valid ");
        number(s.valid_columns);
        text(" pipe ");
        number(s.pipe.first_column);
        text(" ");
        number(s.pipe.last_column);
        end_line();
        text("  dropped off_sheet ");
        number(s.columns_off_sheet);
        text(" behind_seabed ");
        number(s.pieces_behind_seabed);
        text(" seabed_depth ");
        number(s.seabed_peak_depth_mm);
        end_line();
        for (std::uint16_t u = 0; u < report.frame.width; ++u) {
            if (s.column_class[u] != stripe::ColumnClass::None) {
                text("c ");
                number(u);
                text(" ");
                number(static_cast<int>(s.column_class[u]));
                text(" ");
                number(s.centre_v_q8[u]);
                text(" ");
                number(s.peak[u]);
                end_line();
            }
        }
    }
    return true;
}

}  // namespace slv::firmware
