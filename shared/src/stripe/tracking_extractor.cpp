#include "slv/stripe/tracking_extractor.hpp"

namespace slv::stripe {

SettingsCheck TrackingExtractor::configure(const ExtractionSettings& settings, const SheetGeometry& geometry) {
    const SettingsCheck check = validate(settings);
    if (!check.ok) {
        return check;
    }
    const GeometryProblem problem = check_geometry(geometry, settings);
    if (problem != GeometryProblem::None) {
        // The refused tables may be the ones in use, reloaded in place: none of them is used again.
        configured_ = false;
        return SettingsCheck{false, "geometry", describe(problem)};
    }
    settings_ = settings;
    geometry_ = geometry;
    configured_ = true;
    return check;
}

bool TrackingExtractor::tables_usable() {
    // A table reloaded in place and refused is cleared (load_table): no 3D from it, nothing at all.
    if (configured_ && !(triangulation::has_cells(*geometry_.lasers[0]) && triangulation::has_cells(*geometry_.lasers[1]))) {
        configured_ = false;
    }
    return configured_;
}

void TrackingExtractor::finish_profile(std::uint16_t width, StripeProfile& profile) {
    profile.pipe = pipe_search_.segment;
    profile.columns_off_sheet = pipe_search_.columns_off_sheet;
    profile.pieces_behind_seabed = pipe_search_.pieces_behind_seabed;
    // Mixed columns at the pieces' ends lose their centre here, after the search they served
    // (in the pass that copies the centres: on the M7 about 27,000 instructions a frame).
    std::uint16_t valid = 0;
    std::uint16_t mixed = 0;
    ColumnClass before = ColumnClass::None;  // the column to the left, as the search classed it
    for (std::uint16_t u = 0; u < width; ++u) {
        const ColumnClass here = profile.column_class[u];
        const ColumnClass after = u + 1 < width ? profile.column_class[u + 1] : ColumnClass::None;
        if (dim_seabed_end(before, here, after, centres_.peak.data(), u)) {
            profile.column_class[u] = ColumnClass::None;
            ++mixed;
        }
        before = here;
        const bool is_valid = profile.column_class[u] != ColumnClass::None;
        profile.centre_v_q8[u] = is_valid ? centres_.v_q8[u] : 0;
        profile.peak[u] = is_valid ? centres_.peak[u] : 0;
        valid = static_cast<std::uint16_t>(valid + (is_valid ? 1 : 0));
    }
    profile.valid_columns = valid;
    profile.columns_mixed = mixed;
    profile.status = valid == 0 ? StripeStatus::NotFound : pipe_search_.status;
}

bool TrackingExtractor::trackable(const FrameResult& previous) {
    const bool attributed = previous.attribution == Attribution::Unique || previous.attribution == Attribution::ResolvedByHint ||
                            previous.attribution == Attribution::ResolvedByCrossSection;
    return attributed && previous.stripes[0].region_bands <= 1 && previous.stripes[1].region_bands <= 1 &&
           (previous.stripes[0].valid_columns > 0 || previous.stripes[1].valid_columns > 0);
}

const FrameResult& TrackingExtractor::extract_tracked(const FrameResult& previous, const ColumnCentres& laser1, const ColumnCentres& laser2,
                                                      std::uint16_t width) {
    result_ = FrameResult{};
    if (!tables_usable()) {
        result_.status = FrameStatus::NotConfigured;
        return result_;
    }
    if (width != settings_.image_width) {
        result_.status = FrameStatus::FrameMismatch;
        return result_;
    }
    // The rows, peaks and attribution the windows were placed by: the previous frame's.
    result_.max_sum_row = previous.max_sum_row;
    result_.roi_top = previous.roi_top;
    result_.roi_bottom = previous.roi_bottom;
    result_.peak_count = previous.peak_count;
    result_.peak_rows = previous.peak_rows;
    result_.peak_laser = previous.peak_laser;
    result_.attribution = previous.attribution;
    if (!trackable(previous)) {
        result_.attribution = Attribution::Ambiguous;  // nothing to track: the stripes are acquired again
        summarise();
        return result_;
    }
    bool trough = false;
    for (std::uint8_t laser = 0; laser < 2; ++laser) {
        const StripeProfile& before = previous.stripes[laser];
        StripeProfile& profile = result_.stripes[laser];
        profile.status = StripeStatus::NotFound;
        pipe_search_.columns_behind_seabed = 0;
        pipe_search_.columns_behind_first_line = 0;
        if (before.valid_columns == 0) continue;
        profile.has_pipe_peak = before.has_pipe_peak;
        profile.pipe_peak_row = before.pipe_peak_row;
        profile.seabed_peak_row = before.seabed_peak_row;
        profile.region_top = before.region_top;
        profile.region_bottom = before.region_bottom;
        profile.region_bands = before.region_bands;
        profile.seabed_peak_depth_mm = before.seabed_peak_depth_mm;
        profile.threshold = before.threshold;
        profile.background = before.background;
        centres_ = laser == 0 ? laser1 : laser2;
        const PieceSettings piece_settings{settings_.piece_jump,         settings_.max_column_gap,
                                           settings_.min_pipe_columns,   settings_.seabed_tolerance_mm,
                                           settings_.min_pipe_height_mm, settings_.min_depth_mm,
                                           settings_.max_depth_mm,       before.seabed_peak_depth_mm > 0 ? before.seabed_peak_depth_mm : -1,
                                           settings_.max_seabed_step_mm, false};
        find_pipe_segment(centres_, width, *geometry_.lasers[laser], piece_settings, pipe_search_, profile.column_class);
        // No walk to the silhouette ends (it reads the frame): the boundary points are the
        // segment's end columns.
        PipeSegment& segment = pipe_search_.segment;
        const StripeStatus found = pipe_search_.status;
        if (found == StripeStatus::PipeFound || found == StripeStatus::PipeAtImageEdge || found == StripeStatus::PipeBeyondRegion) {
            segment.first_v_q8 = centres_.v_q8[segment.first_column];
            segment.last_v_q8 = centres_.v_q8[segment.last_column];
        }
        finish_profile(width, profile);
        trough = trough || (profile.pipe_segment_known() &&
                            segment_nearest_at_ends(pipe_search_, profile.column_class, settings_.min_pipe_height_mm));
    }
    if (trough) {
        result_.refused_attribution = result_.attribution;
        result_.refusal = ReadingRefusal::TroughPipe;
        result_.attribution = Attribution::Ambiguous;
        result_.stripes[0] = StripeProfile{};
        result_.stripes[1] = StripeProfile{};
    }
    summarise();
    return result_;
}

void TrackingExtractor::summarise() {
    const StripeProfile& s1 = result_.stripes[0];
    const StripeProfile& s2 = result_.stripes[1];
    const auto found = [](const StripeProfile& s) { return s.status != StripeStatus::NotFound; };
    const auto either = [&](StripeStatus status) { return s1.status == status || s2.status == status; };
    if (result_.attribution == Attribution::Ambiguous) {
        result_.status = FrameStatus::StripesAmbiguous;
    } else if (!found(s1) && !found(s2)) {
        result_.status = FrameStatus::NoStripe;
    } else if (!found(s1) || !found(s2)) {
        result_.status = FrameStatus::OneStripe;
    } else if (either(StripeStatus::TooFragmented)) {
        result_.status = FrameStatus::StripeUnreliable;
    } else if (s1.status == StripeStatus::PipeFound && s2.status == StripeStatus::PipeFound) {
        result_.status = FrameStatus::FeaturesFound;
    } else if (either(StripeStatus::PipeAtImageEdge)) {
        result_.status = FrameStatus::PipeAtImageEdge;
    } else if (either(StripeStatus::PipeBeyondRegion)) {
        result_.status = FrameStatus::PipeBeyondRegion;
    } else if (either(StripeStatus::PipeFound)) {
        result_.status = FrameStatus::PipeOnOneStripe;
    } else {
        result_.status = FrameStatus::PipeNotInView;
    }
    if (result_.status != FrameStatus::FeaturesFound) {
        return;
    }
    const auto point = [](std::uint16_t u, std::int32_t v_q8) { return features::ImagePointQ8{std::int32_t{u} << 8, v_q8}; };
    result_.boundary.p1l = point(s1.pipe.first_column, s1.pipe.first_v_q8);
    result_.boundary.p1r = point(s1.pipe.last_column, s1.pipe.last_v_q8);
    result_.boundary.p2l = point(s2.pipe.first_column, s2.pipe.first_v_q8);
    result_.boundary.p2r = point(s2.pipe.last_column, s2.pipe.last_v_q8);
    result_.centroid = features::image_centroid(result_.boundary);
}

}  // namespace slv::stripe
