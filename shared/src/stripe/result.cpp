#include "slv/stripe/result.hpp"

namespace slv::stripe {

const char* describe(ReadingRefusal refusal) {
    switch (refusal) {
        case ReadingRefusal::None: return "not refused";
        case ReadingRefusal::StripeBehindSeabed: return "stripe centres lie behind a seabed line, and another reading fits";
        case ReadingRefusal::TroughPipe: return "a pipe segment is a trough (the other laser's pipe on this sheet)";
        case ReadingRefusal::BandsCrossed: return "the stripes cross in the image and a pipe is not seen whole in its band";
        case ReadingRefusal::PipeInSeabedRows: return "the seabeds' lasers are open and a pipe is not seen whole clear of their rows";
        case ReadingRefusal::ChosenPipeOutside: return "the reading the hint or cross-section chose puts a pipe outside its region";
        case ReadingRefusal::CrossingNotFollowed:
            return "the pipe stripes that cross in the image could not be followed through each other, each a pipe on its own sheet";
    }
    return "unknown refusal";
}

const char* describe(StripeStatus status) {
    switch (status) {
        case StripeStatus::NotFound: return "stripe not found";
        case StripeStatus::TooFragmented: return "stripe too fragmented to trust (noise or clutter)";
        case StripeStatus::NoPipe: return "stripe found, no pipe on it";
        case StripeStatus::PipeAtImageEdge: return "pipe segment runs into the image border";
        case StripeStatus::PipeBeyondRegion: return "pipe segment leaves its stripe region (h_t too small)";
        case StripeStatus::PipeFound: return "pipe segment found";
    }
    return "unknown stripe status";
}

const char* describe(FrameStatus status) {
    switch (status) {
        case FrameStatus::NotConfigured: return "extractor not configured";
        case FrameStatus::FrameMismatch: return "frame size differs from the configured image size";
        case FrameStatus::NoStripe: return "no laser stripe in view";
        case FrameStatus::OneStripe: return "only one laser stripe in view";
        case FrameStatus::PipeNotInView: return "pipe not in view";
        case FrameStatus::PipeOnOneStripe: return "pipe seen on one stripe only";
        case FrameStatus::PipeAtImageEdge: return "pipe at the image edge";
        case FrameStatus::PipeBeyondRegion: return "pipe segment leaves its stripe region";
        case FrameStatus::StripeUnreliable: return "a stripe is too fragmented to trust";
        case FrameStatus::StripesAmbiguous: return "the stripes fit either laser: not attributed";
        case FrameStatus::FeaturesFound: return "pipe features found";
    }
    return "unknown frame status";
}

const char* describe(PipeEndStop stop) {
    switch (stop) {
        case PipeEndStop::NotRun: return "not walked (no pipe segment)";
        case PipeEndStop::Faded: return "stripe faded out (silhouette end)";
        case PipeEndStop::Seabed: return "reached the seabed line";
        case PipeEndStop::OffCurve: return "next cross-section off the pipe's curve";
        case PipeEndStop::OffSheet: return "next centre not on the laser's sheet";
        case PipeEndStop::PipeColumn: return "next column on another raised piece";
        case PipeEndStop::RegionEdge: return "search reaches the stripe region's border";
        case PipeEndStop::ImageEdge: return "image border";
        case PipeEndStop::Limit: return "column limit reached, stripe goes on";
        case PipeEndStop::SeabedStripe: return "the stripe runs on as a seabed stripe, no flank past it";
    }
    return "unknown pipe end stop";
}

}  // namespace slv::stripe
