#pragma once
// How the frame loop gets a frame's result from the camera: from whole frames in a frame buffer
// (WholeFrameExtraction), or from rows as the camera delivers them, with no frame buffer
// (LineExtraction: line streaming). The loop times acquire() and extract() as its Acquire and
// Extract stages; everything after (features, eq. 5, packets) is the same for both.
#include <cstdint>

#include "../board/board.hpp"
#include "slv/protocol/feature_packet.hpp"
#include "slv/stripe/extractor.hpp"
#include "slv/stripe/line_acquisition.hpp"
#include "slv/stripe/line_tracker.hpp"
#include "slv/stripe/tracking_extractor.hpp"

namespace slv::firmware {

class FrameExtraction {
public:
    virtual stripe::SettingsCheck configure(const stripe::ExtractionSettings& settings, const stripe::SheetGeometry& geometry) = 0;
    // The next frame's pixels (the whole frame, or all its rows taken in as they came). Ready:
    // `info` is the frame's. NotReady: poll again (a frame in rows may be part way through).
    // Error: the frame is lost (info.sequence is its number where known).
    virtual board::CameraStatus acquire(board::Camera& camera, board::FrameInfo& info) = 0;
    // The acquired frame's result, valid until the next acquire(), and how it was made.
    virtual const stripe::FrameResult& extract(protocol::LineMode& mode) = 0;
    // Gives the camera its frame back (whole frames).
    virtual void release(board::Camera& camera) = 0;

protected:
    ~FrameExtraction() = default;
};

// The extractors live outside these classes, in zero-initialised statics: an object with a vtable
// is initialised data, so holding them here would put their 200 KiB in flash as an image of .data.
class WholeFrameExtraction final : public FrameExtraction {
public:
    explicit WholeFrameExtraction(stripe::StripeExtractor& extractor) : extractor_(extractor) {}
    stripe::SettingsCheck configure(const stripe::ExtractionSettings& settings, const stripe::SheetGeometry& geometry) override {
        return extractor_.configure(settings, geometry);
    }
    board::CameraStatus acquire(board::Camera& camera, board::FrameInfo& info) override { return camera.frame_ready(info, view_); }
    const stripe::FrameResult& extract(protocol::LineMode& mode) override {
        mode = protocol::LineMode::WholeFrame;
        return extractor_.extract(view_);
    }
    void release(board::Camera& camera) override { camera.release_frame(); }

private:
    stripe::StripeExtractor& extractor_;
    image::ImageView view_{};
};

// Line streaming's memory (about 250 KiB; make it static).
struct LineStreamingState {
    stripe::TrackingExtractor extractor{};
    stripe::LineAcquisition acquisition{};
    stripe::LineTracker tracker{};
    stripe::FrameResult previous{};  // the last tracked frame, or the acquisition's seed
};

// Line streaming. Frames go through three phases: Rows and Columns acquire the stripes
// (LineAcquisition, one frame each: their packets carry no stripes, LineMode::Acquiring), then
// every frame is tracked from the one before (LineTracker, LineMode::Tracked). A frame whose
// stripes left their predicted rows is LineMode::Lost (no stripes) and the next frame acquires
// again; so does a frame acquisition could not place (nothing attributed, no contrast). A frame
// with a missed row is Lost too, but the next frame is still tracked from the last good one.
class LineExtraction final : public FrameExtraction {
public:
    enum class Phase : std::uint8_t { Rows, Columns, Track };

    explicit LineExtraction(LineStreamingState& state) : s_(state) {}

    stripe::SettingsCheck configure(const stripe::ExtractionSettings& settings, const stripe::SheetGeometry& geometry) override;
    board::CameraStatus acquire(board::Camera& camera, board::FrameInfo& info) override;
    const stripe::FrameResult& extract(protocol::LineMode& mode) override;
    void release(board::Camera&) override {}

    [[nodiscard]] Phase phase() const { return phase_; }
    // Why the last frame was not tracked (Lost, or acquisition that failed), for telemetry/tests.
    [[nodiscard]] stripe::TrackStatus last_track() const { return last_track_; }
    [[nodiscard]] stripe::AcquireStatus last_acquire() const { return last_acquire_; }

private:
    void start_frame(const board::FrameInfo& frame);

    LineStreamingState& s_;
    Phase phase_ = Phase::Rows;
    Phase frame_phase_ = Phase::Rows;  // the phase the frame in the camera is taken in
    bool frame_open_ = false;          // rows of a frame are coming in
    bool rows_ok_ = true;              // every row of the open frame was taken
    board::FrameInfo frame_{};
    stripe::TrackStatus last_track_ = stripe::TrackStatus::NotTrackable;
    stripe::AcquireStatus last_acquire_ = stripe::AcquireStatus::Ok;
};

}  // namespace slv::firmware
