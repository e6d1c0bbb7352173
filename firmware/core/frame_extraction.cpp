#include "frame_extraction.hpp"

namespace slv::firmware {

stripe::SettingsCheck LineExtraction::configure(const stripe::ExtractionSettings& settings, const stripe::SheetGeometry& geometry) {
    const stripe::SettingsCheck check = s_.extractor.configure(settings, geometry);
    phase_ = Phase::Rows;  // new settings or tables: acquire afresh
    frame_open_ = false;
    return check;
}

void LineExtraction::start_frame(const board::FrameInfo& frame) {
    frame_ = frame;
    frame_open_ = true;
    rows_ok_ = true;
    if (!s_.extractor.configured()) return;
    if (phase_ == Phase::Track && s_.tracker.begin(s_.previous, s_.extractor.settings()) != stripe::TrackStatus::Tracked) {
        phase_ = Phase::Rows;
    }
    if (phase_ == Phase::Columns && s_.acquisition.begin_columns() != stripe::AcquireStatus::Ok) phase_ = Phase::Rows;
    if (phase_ == Phase::Rows) last_acquire_ = s_.acquisition.begin_rows(s_.extractor);
    frame_phase_ = phase_;
}

board::CameraStatus LineExtraction::acquire(board::Camera& camera, board::FrameInfo& info) {
    for (;;) {
        board::RowView row{};
        const board::CameraStatus status = camera.row_ready(row);
        if (status == board::CameraStatus::Error) {
            frame_open_ = false;  // the frame is lost; the next one starts at its row 0
            info = row.frame.sequence != 0 ? row.frame : frame_;
            return status;
        }
        if (status != board::CameraStatus::Ready) return status;
        if (row.v == 0) {
            start_frame(row.frame);
        } else if (!frame_open_ || row.frame.sequence != frame_.sequence) {
            continue;  // rows of a frame whose first row was not seen: wait for the next frame
        }
        if (s_.extractor.configured()) {
            const bool taken = frame_phase_ == Phase::Track ? s_.tracker.add_row(row.v, row.pixels) == stripe::WindowStatus::Ok
                                                            : s_.acquisition.add_row(row.v, row.pixels) == stripe::AcquireStatus::Ok;
            rows_ok_ = rows_ok_ && taken;
        }
        if (row.v + 1U == row.frame.height) {
            frame_open_ = false;
            info = frame_;
            return board::CameraStatus::Ready;
        }
    }
}

const stripe::FrameResult& LineExtraction::extract(protocol::LineMode& mode) {
    mode = protocol::LineMode::Acquiring;
    if (!s_.extractor.configured()) return s_.extractor.no_stripes(stripe::FrameStatus::NotConfigured);
    switch (frame_phase_) {
        case Phase::Rows:
            last_acquire_ = s_.acquisition.finish_rows(stripe::DepthHint{});
            phase_ = last_acquire_ == stripe::AcquireStatus::Ok ? Phase::Columns : Phase::Rows;
            return s_.extractor.no_stripes(stripe::FrameStatus::NoStripe);
        case Phase::Columns:
            last_acquire_ = s_.acquisition.finish_columns(s_.previous);
            phase_ = last_acquire_ == stripe::AcquireStatus::Ok ? Phase::Track : Phase::Rows;
            return s_.extractor.no_stripes(stripe::FrameStatus::NoStripe);
        case Phase::Track: break;
    }
    const stripe::FrameResult* result = nullptr;
    stripe::TrackCounts counts;
    last_track_ = s_.tracker.finish(s_.extractor, result, counts);
    if (last_track_ == stripe::TrackStatus::Tracked) {
        s_.previous = *result;
        mode = protocol::LineMode::Tracked;
        return *result;
    }
    mode = protocol::LineMode::Lost;
    // A missed row loses this frame only: the last good frame still predicts the next one.
    if (last_track_ != stripe::TrackStatus::RowsIncomplete) phase_ = Phase::Rows;
    return s_.extractor.no_stripes(stripe::FrameStatus::NoStripe);
}

}  // namespace slv::firmware
