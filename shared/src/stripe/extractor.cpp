#include "slv/stripe/extractor.hpp"

#include "slv/stripe/pipe_ends.hpp"
#include "slv/stripe/row_sums.hpp"

namespace slv::stripe {

namespace {

// The rows a set of centres spans; empty (top > bottom) until one is added.
struct RowSpan {
    std::int32_t top = 0x7FFFFFFF;
    std::int32_t bottom = -1;
    void add(std::int32_t row) {
        top = row < top ? row : top;
        bottom = row > bottom ? row : bottom;
    }
    // Widened by `margin` rows on both sides, clamped to 0..65535.
    [[nodiscard]] RowRange range(std::int32_t margin = 0) const {
        if (bottom < 0) return RowRange{1, 0};
        const std::int32_t t = top - margin < 0 ? 0 : top - margin;
        const std::int32_t b = bottom + margin > 0xFFFF ? 0xFFFF : bottom + margin;
        return RowRange{static_cast<std::uint16_t>(t), static_cast<std::uint16_t>(b)};
    }
};

// The rows within `margin` of `row`, clamped to 0..65535.
RowRange rows_around(std::int32_t row, std::int32_t margin) {
    RowSpan span;
    span.add(row);
    return span.range(margin);
}

// Attribution::SeabedAmbiguous: the rows of both seabed stripes (either laser's), widened by the
// rows the walk to a pipe end searches and centres on (a stripe there would have been seen). A
// pipe centre in them could belong to either seabed's stripe.
RowRange seabed_rows(const std::array<StripeProfile, 2>& stripes, std::int32_t margin) {
    RowSpan span;
    for (const StripeProfile& s : stripes) {
        span.add(s.seabed_peak_row);
        for (std::uint32_t u = 0; u < s.column_class.size(); ++u) {
            if (s.column_class[u] == ColumnClass::Seabed) span.add(s.centre_v_q8[u] >> 8);
        }
    }
    return span.range(margin);
}

// Columns either side of a pipe centre searched for a seabed centre near its row. A centre is
// the gray-gravity centre of its own column's cross-section, so only a seabed stripe in that
// column, or blurred into it from the next, can pull it. (With 4 columns, a flank whose end lies
// two columns from where the other laser's seabed stripe ends, both stripes plainly apart, was
// refused: converging diameter #57 of both seeds.)
constexpr std::int32_t kSeabedNeighbourColumns = 1;

// True if a seabed centre of either stripe lies within `margin` rows of row v in the columns
// around u (a pipe centre there could be that seabed stripe's light). A raised centre off a
// stripe's pipe segment counts as a seabed's: the other laser's seabed stripe is a step on a sheet.
bool near_seabed_stripe(const std::array<StripeProfile, 2>& stripes, std::int32_t u, std::int32_t v, std::int32_t margin) {
    for (const StripeProfile& s : stripes) {
        const bool segment = s.pipe_segment_known();
        const auto seabed_light = [&](std::int32_t c) {
            const ColumnClass k = s.column_class[static_cast<std::size_t>(c)];
            return k == ColumnClass::Seabed ||
                   (k == ColumnClass::Pipe && (!segment || c < s.pipe.first_column || c > s.pipe.last_column));
        };
        const std::int32_t first = u - kSeabedNeighbourColumns < 0 ? 0 : u - kSeabedNeighbourColumns;
        const std::int32_t last = u + kSeabedNeighbourColumns >= static_cast<std::int32_t>(s.column_class.size())
                                      ? static_cast<std::int32_t>(s.column_class.size()) - 1
                                      : u + kSeabedNeighbourColumns;
        for (std::int32_t c = first; c <= last; ++c) {
            if (!seabed_light(c)) continue;
            const std::int32_t d = (s.centre_v_q8[static_cast<std::size_t>(c)] >> 8) - v;
            if (d >= -margin && d <= margin) return true;
        }
    }
    return false;
}

// The columns of a pipe segment [first, last] that are tested against the seabed stripes: at an end
// where the stripe ran on as a seabed stripe (PipeEndStop::SeabedStripe), the columns from that end
// inward up to the first pipe centre out of the seabeds' rows are where it joined that stripe (in
// either reading the pipe ends there, but their centres may hold its light) and are left out.
struct TestedColumns {
    std::int32_t first = 0, last = -1;
};
TestedColumns tested_columns(const StripeProfile& profile, RowRange seabeds) {
    const auto clear_row = [&](std::uint32_t u) {
        const std::int32_t v = profile.centre_v_q8[u] >> 8;
        return profile.column_class[u] == ColumnClass::Pipe && (v < seabeds.top || v > seabeds.bottom);
    };
    std::int32_t first = profile.pipe.first_column, last = profile.pipe.last_column;
    if (profile.pipe_end_stop[0] == PipeEndStop::SeabedStripe) {
        while (first <= last && !clear_row(static_cast<std::uint32_t>(first))) ++first;
    }
    if (profile.pipe_end_stop[1] == PipeEndStop::SeabedStripe) {
        while (last >= first && !clear_row(static_cast<std::uint32_t>(last))) --last;
    }
    return TestedColumns{first, last};
}

// The pipe is the same whichever laser each seabed is if its segment is whole (both ends where its
// stripe fades or joins a seabed stripe, not at a seabed line or a region's edge, which move with
// the seabeds) and no centre of it, boundary points included, lies near either seabed stripe: in
// the seabeds' rows (`seabeds`), a pipe centre must have no seabed centre within `margin` rows in
// the columns around it. The columns where it joined a seabed stripe are not tested
// (tested_columns). (A pipe in front of the sheets' crossing on a seabed behind it runs down
// between the two seabed stripes' rows in the columns the seabeds leave.)
bool pipe_clear_of_seabeds(const StripeProfile& profile, const std::array<StripeProfile, 2>& stripes, RowRange seabeds,
                           std::int32_t margin) {
    if (profile.status != StripeStatus::PipeFound) return false;
    const auto seen = [](PipeEndStop stop) { return stop == PipeEndStop::Faded || stop == PipeEndStop::SeabedStripe; };
    if (!seen(profile.pipe_end_stop[0]) || !seen(profile.pipe_end_stop[1])) return false;
    const auto clear = [&](std::int32_t u, std::int32_t v_q8) {
        const std::int32_t v = v_q8 >> 8;
        return v < seabeds.top || v > seabeds.bottom || !near_seabed_stripe(stripes, u, v, margin);
    };
    const TestedColumns tested = tested_columns(profile, seabeds);
    if (tested.first > tested.last) return false;  // nothing of the pipe clear of the seabeds' rows
    for (std::int32_t u = tested.first; u <= tested.last; ++u) {
        const auto cu = static_cast<std::size_t>(u);
        if (profile.column_class[cu] == ColumnClass::Pipe && !clear(u, profile.centre_v_q8[cu])) return false;
    }
    return (profile.pipe_end_stop[0] == PipeEndStop::SeabedStripe || clear(profile.pipe.first_column, profile.pipe.first_v_q8)) &&
           (profile.pipe_end_stop[1] == PipeEndStop::SeabedStripe || clear(profile.pipe.last_column, profile.pipe.last_v_q8));
}

// Drops the centres of the columns where a pipe joined a seabed stripe (tested_columns leaves them
// out); its boundary points stay.
void drop_joined_columns(StripeProfile& profile, RowRange seabeds) {
    const TestedColumns tested = tested_columns(profile, seabeds);
    for (std::int32_t u = profile.pipe.first_column; u <= profile.pipe.last_column; ++u) {
        if (u >= tested.first && u <= tested.last) continue;
        const auto cu = static_cast<std::size_t>(u);
        if (profile.column_class[cu] != ColumnClass::Pipe) continue;
        profile.column_class[cu] = ColumnClass::None;
        profile.centre_v_q8[cu] = 0;
        profile.peak[cu] = 0;
    }
}

// Attribution::SeabedAmbiguous: a raised piece off the pipe segment in the seabeds' rows is a
// stripe of either seabed (the two stripes part where the sensor rolls or the seabed slopes, and
// the other laser's one is a step on this sheet): its centres are dropped and counted.
void drop_raised_in_seabed_rows(StripeProfile& profile, RowRange seabeds) {
    const bool segment = profile.pipe_segment_known();
    for (std::uint32_t u = 0; u < profile.column_class.size(); ++u) {
        if (profile.column_class[u] != ColumnClass::Pipe) continue;
        if (segment && u >= profile.pipe.first_column && u <= profile.pipe.last_column) continue;
        const std::int32_t row = profile.centre_v_q8[u] >> 8;
        if (row < seabeds.top || row > seabeds.bottom) continue;
        profile.column_class[u] = ColumnClass::None;
        profile.centre_v_q8[u] = 0;
        profile.peak[u] = 0;
        ++profile.columns_in_open_seabeds;  // <= 1280
    }
}

// The pieces behind one laser's seabed line (Attribution::SeabedAmbiguous): each one's columns and
// the rows of its centres. The walk to the pipe's ends may have written its centres into a
// piece's columns: those are the pipe's (the segment's columns are skipped). Pieces beyond
// kMaxBehindPieces only add their rows to `rest`.
struct BehindPieces {
    static constexpr std::uint8_t kMaxBehindPieces = 8;
    struct Span {
        std::uint16_t first = 0, last = 0;
        RowRange rows{1, 0};
    };
    std::uint8_t count = 0;
    std::array<Span, kMaxBehindPieces> spans{};
    RowSpan rest;
};

BehindPieces pieces_behind_seabed(const PipeSearch& search, const ColumnCentres& centres, const StripeProfile& profile) {
    BehindPieces behind;
    for (std::uint8_t i = 0; i < search.piece_count; ++i) {
        const StripePiece& piece = search.pieces[i];
        if (piece.piece_class != PieceClass::BehindSeabed) continue;
        RowSpan span;
        std::int32_t first = -1, last = -1;
        for (std::uint32_t u = piece.first; u <= piece.last; ++u) {
            const bool on_pipe = profile.pipe_segment_known() && u >= profile.pipe.first_column && u <= profile.pipe.last_column;
            if (!search.on_sheet[u] || on_pipe) continue;
            span.add(centres.v_q8[u] >> 8);
            first = first < 0 ? static_cast<std::int32_t>(u) : first;
            last = static_cast<std::int32_t>(u);
        }
        if (first < 0) continue;
        if (behind.count == BehindPieces::kMaxBehindPieces) {
            behind.rest.add(span.top);
            behind.rest.add(span.bottom);
            continue;
        }
        behind.spans[behind.count++] =
            BehindPieces::Span{static_cast<std::uint16_t>(first), static_cast<std::uint16_t>(last), span.range()};
    }
    return behind;
}

// True if the other laser's pipe explains a piece behind this laser's seabed line: the other's
// pipe centres fill most of the piece's columns and the piece's rows lie within 3 rows of theirs
// (where both lasers' regions share rows, the other's arc is light in this one's region, and
// behind this laser's seabed on its sheet).
bool other_pipe_explains(const BehindPieces::Span& span, const StripeProfile& other) {
    if (!other.pipe_segment_known() || span.first < other.pipe.first_column || span.last > other.pipe.last_column) return false;
    RowSpan rows;
    std::int32_t pipe_columns = 0;  // <= 1280
    for (std::uint32_t u = span.first; u <= span.last; ++u) {
        if (other.column_class[u] != ColumnClass::Pipe) continue;
        rows.add(other.centre_v_q8[u] >> 8);
        ++pipe_columns;
    }
    const RowRange near = rows.range(3);
    return 2 * pipe_columns >= span.last - span.first + 1 && near.top <= near.bottom && span.rows.top >= near.top &&
           span.rows.bottom <= near.bottom;
}

// Rows of the pieces behind a laser's seabed line that the other laser's pipe does not explain;
// empty (top > bottom) if there are none.
RowRange rows_behind_seabed(const BehindPieces& behind, const StripeProfile& other) {
    RowSpan rows = behind.rest;
    for (std::uint8_t i = 0; i < behind.count; ++i) {
        const BehindPieces::Span& span = behind.spans[i];
        if (other_pipe_explains(span, other)) continue;
        rows.add(span.rows.top);
        rows.add(span.rows.bottom);
    }
    return rows.range();
}

// The seabed's laser is not known: its centres are not emitted (the pipe's are).
void drop_seabed_columns(StripeProfile& profile) {
    std::uint16_t valid = 0;
    for (std::uint32_t u = 0; u < profile.column_class.size(); ++u) {
        if (profile.column_class[u] == ColumnClass::Seabed) {
            profile.column_class[u] = ColumnClass::None;
            profile.centre_v_q8[u] = 0;
            profile.peak[u] = 0;
        }
        valid = static_cast<std::uint16_t>(valid + (profile.column_class[u] != ColumnClass::None ? 1 : 0));
    }
    profile.valid_columns = valid;
    profile.seabed_peak_depth_mm = 0;
}

}  // namespace

SettingsCheck StripeExtractor::configure(const ExtractionSettings& settings, const SheetGeometry& geometry) {
    const SettingsCheck check = TrackingExtractor::configure(settings, geometry);
    if (check.ok) have_previous_ = false;
    return check;
}

DepthHint StripeExtractor::current_hint() const {
    DepthHint hint;
    if (external_hint_mm_ > 0) {
        hint.seabed_depth_mm[0] = hint.seabed_depth_mm[1] = external_hint_mm_;
    } else if (have_previous_ && frames_since_attributed_ < settings_.hint_max_age_frames) {
        hint.seabed_depth_mm[0] = previous_seabed_mm_[0];
        hint.seabed_depth_mm[1] = previous_seabed_mm_[1];
    }
    return hint;
}

const FrameResult& StripeExtractor::extract(const image::ImageView& frame) {
    result_ = FrameResult{};
    if (!tables_usable()) {
        result_.status = FrameStatus::NotConfigured;
        return result_;
    }
    if (!frame.is_valid() || frame.width != settings_.image_width || frame.height != settings_.image_height) {
        result_.status = FrameStatus::FrameMismatch;
        return result_;
    }
    sum_rows(frame, row_sums_.data());
    const StripeRoi roi = find_stripe_roi(row_sums_.data(), frame.height, settings_.roi_half_width);
    result_.max_sum_row = roi.max_sum_row;
    result_.roi_top = roi.rows.top;
    result_.roi_bottom = roi.rows.bottom;
    stripe::second_difference(row_sums_.data(), frame.height, roi.rows, settings_.diff_half_width, second_difference_.data());
    // -T = 2n (s(i) - mean of its 2n neighbours) >= 2n * min_peak_excess; < 2^6 * 2^19 = 2^25.
    const auto min_depth = static_cast<std::int32_t>(2U * settings_.diff_half_width * settings_.min_peak_excess);
    std::array<RowPeak, kMaxRowPeaks> peaks{};
    result_.peak_count = find_row_peaks(second_difference_.data(), roi.rows, min_depth, settings_.min_peak_separation,
                                        peaks.data(), kMaxRowPeaks);
    for (std::uint8_t i = 0; i < result_.peak_count; ++i) {
        result_.peak_rows[i] = peaks[i].row;
    }
    find_peak_footprints(frame, peaks.data(), result_.peak_count, settings_.min_contrast, footprints_);
    const PeakAttribution attribution =
        attribute_peaks(peaks.data(), result_.peak_count, footprints_, settings_, geometry_, current_hint(), &frame);
    result_.attribution = attribution.status;
    result_.peak_laser = attribution.laser_of_peak;
    result_.unattributed_peaks = attribution.unattributed_peaks;
    result_.contested_peaks = attribution.contested_peaks;
    std::uint32_t columns_behind = 0;
    bool trough = false;
    const bool seabed_ambiguous = attribution.status == Attribution::SeabedAmbiguous;
    // The pipe stripes run through each other: followed column by column, each laser's replaces
    // the centres of its region in those columns.
    const bool pipes_cross = attribution.status == Attribution::PipesCross;
    std::uint8_t track_of_laser[2] = {0, 1};
    const bool crossing_followed = pipes_cross && follow_crossing(frame, attribution.crossing, track_of_laser);
    BehindPieces behind_pieces[2];  // the pieces behind each laser's seabed line
    for (std::uint8_t laser = 0; laser < 2; ++laser) {
        StripeProfile& profile = result_.stripes[laser];
        if (pipes_cross && !crossing_followed) break;
        extract_stripe(frame, attribution.regions[laser], *geometry_.lasers[laser], profile, seabed_ambiguous,
                       crossing_followed ? &crossing_.tracks[track_of_laser[laser]] : nullptr);
        columns_behind += pipe_search_.columns_behind_first_line;
        if (seabed_ambiguous) behind_pieces[laser] = pieces_behind_seabed(pipe_search_, centres_, profile);
        trough = trough || (profile.pipe_segment_known() && segment_nearest_at_ends(pipe_search_, profile.column_class, settings_.min_pipe_height_mm));
    }
    // A stripe behind its seabed says the seabed was not what the attribution took it for: a wide
    // pipe's top read as the seabed of a mirror reading, or a converging sensor's stripes that cross
    // in the image (a pipe in front of the sheets' crossing on a seabed behind it), split by rows.
    // A pipe segment shaped like a trough is the other laser's pipe on this laser's sheet.
    // Where the stripes cross in the image, the bands of rows part the lasers only on the seabed and
    // on a free span's top: a pipe whose flank runs on towards its seabed (a resting pipe) crosses
    // the other laser's band, and its segment runs out of its own band. Only a pipe seen whole in
    // both lasers' bands is taken.
    const bool banded = attribution.regions[0].band_count > 1 || attribution.regions[1].band_count > 1;
    const bool bands_hold = !banded || (result_.stripes[0].status == StripeStatus::PipeFound &&
                                        result_.stripes[1].status == StripeStatus::PipeFound);
    // Where only the seabeds' lasers are unknown, one laser's seabed is behind the other's seabed
    // line in one of the readings: pieces behind the line are expected there, on the seabeds' rows
    // only. The pipes must keep clear of those rows.
    bool behind_refutes = columns_behind >= settings_.min_pipe_columns && attribution.other_readings > 0;
    bool pipes_clear = true;
    if (seabed_ambiguous) {
        const RowRange seabeds = seabed_rows(result_.stripes, std::int32_t{EndSettings{}.search_rows} + EndSettings{}.centre_rows);
        // A centre is the gray-gravity centre of the rows within centre_rows of its peak: a seabed
        // stripe (about 3 rows thick) more than centre_rows + 2 rows away does not reach into it.
        const std::int32_t near_rows = std::int32_t{EndSettings{}.centre_rows} + 2;
        pipes_clear = pipe_clear_of_seabeds(result_.stripes[0], result_.stripes, seabeds, near_rows) &&
                      pipe_clear_of_seabeds(result_.stripes[1], result_.stripes, seabeds, near_rows);
        drop_raised_in_seabed_rows(result_.stripes[0], seabeds);
        drop_raised_in_seabed_rows(result_.stripes[1], seabeds);
        drop_joined_columns(result_.stripes[0], seabeds);
        drop_joined_columns(result_.stripes[1], seabeds);
        const auto inside = [&](RowRange r) { return r.top > r.bottom || (r.top >= seabeds.top && r.bottom <= seabeds.bottom); };
        behind_refutes = !inside(rows_behind_seabed(behind_pieces[0], result_.stripes[1])) ||
                         !inside(rows_behind_seabed(behind_pieces[1], result_.stripes[0]));
    }
    // The hint or the pipe's cross-section chose between readings: a pipe that runs out of the
    // chosen reading's region (the other laser's pipe taken for this laser's seabed) says the frame
    // does not bear the choice out.
    const bool chosen_between = result_.attribution == Attribution::ResolvedByHint ||
                                result_.attribution == Attribution::ResolvedByCrossSection;
    const bool choice_refuted = chosen_between &&
                              (result_.stripes[0].status == StripeStatus::PipeBeyondRegion ||
                               result_.stripes[1].status == StripeStatus::PipeBeyondRegion);
    if ((chosen_between || result_.attribution == Attribution::Unique || seabed_ambiguous || pipes_cross) &&
        (behind_refutes || trough || !bands_hold || !pipes_clear || choice_refuted || (pipes_cross && !crossing_followed))) {
        result_.refused_attribution = result_.attribution;
        result_.refusal = pipes_cross && !crossing_followed ? ReadingRefusal::CrossingNotFollowed
                          : behind_refutes ? ReadingRefusal::StripeBehindSeabed
                          : trough       ? ReadingRefusal::TroughPipe
                          : !bands_hold  ? ReadingRefusal::BandsCrossed
                          : !pipes_clear ? ReadingRefusal::PipeInSeabedRows
                                         : ReadingRefusal::ChosenPipeOutside;
        result_.attribution = Attribution::Ambiguous;
        result_.stripes[0] = StripeProfile{};
        result_.stripes[1] = StripeProfile{};
    }
    if (result_.attribution == Attribution::SeabedAmbiguous) {
        drop_seabed_columns(result_.stripes[0]);
        drop_seabed_columns(result_.stripes[1]);
    }
    if (have_previous_ && frames_since_attributed_ < 0xFFFFFFFFu) {
        ++frames_since_attributed_;
    }
    if (result_.attribution == Attribution::Unique || chosen_between || result_.attribution == Attribution::PipesCross) {
        for (int laser = 0; laser < 2; ++laser) {
            previous_seabed_mm_[laser] = attribution.regions[static_cast<std::size_t>(laser)].seabed_depth_mm;
        }
        frames_since_attributed_ = 0;
        have_previous_ = true;
    }
    summarise();
    return result_;
}

bool StripeExtractor::follow_crossing(const image::ImageView& frame, const CrossingReading& reading, std::uint8_t track_of_laser[2]) {
    CrossingSettings cs;
    cs.band = reading.band;
    cs.first_column = reading.first_column;
    cs.last_column = reading.last_column;
    cs.min_excess = static_cast<std::uint8_t>(settings_.min_contrast / 2 > 4 ? settings_.min_contrast / 2 : 4);
    if (!follow_crossing_stripes(frame, cs, crossing_)) return false;
    // Of the ways to part the two tracks where they met (crossed over or not, at each merge) and to
    // give them to the lasers, exactly one must make each a pipe seen across on its laser's sheet
    // (where the other way round does not): else the shape cannot tell which stripe is whose.
    constexpr std::int32_t kToleranceMm = 3;  // depth a pipe's stripe may fall back towards its top (speckle)
    const auto pipe_on = [&](int track, int laser) {
        return track_is_pipe(crossing_.tracks[static_cast<std::size_t>(track)], *geometry_.lasers[laser], settings_.min_pipe_bulge_q8,
                             kToleranceMm);
    };
    int found = -1;
    int laser_of_track0 = 0;
    const unsigned ways = 1U << crossing_.merges;  // <= 2^kMaxMerges
    for (unsigned mask = 0; mask < ways; ++mask) {
        flip_after_merges(crossing_, mask);
        const bool as_is = pipe_on(0, 0) && pipe_on(1, 1);
        const bool swapped = pipe_on(0, 1) && pipe_on(1, 0);
        flip_after_merges(crossing_, mask);
        if (as_is && swapped) return false;  // both pipes on both sheets: the shape cannot tell
        if (!as_is && !swapped) continue;
        if (found >= 0) return false;    // two ways fit: the shape cannot tell
        found = static_cast<int>(mask);
        laser_of_track0 = as_is ? 0 : 1;
    }
    if (found < 0) return false;
    flip_after_merges(crossing_, static_cast<unsigned>(found));
    track_of_laser[laser_of_track0] = 0;
    track_of_laser[1 - laser_of_track0] = 1;
    // The columns either was followed in, and a few beyond (a flank's faint last columns that the
    // following did not take are still the other laser's light).
    constexpr int kBeyond = 4;
    const CrossingTrack& t0 = crossing_.tracks[0];
    const CrossingTrack& t1 = crossing_.tracks[1];
    const int first = (t0.first < t1.first ? t0.first : t1.first) - kBeyond;
    const int last = (t0.last > t1.last ? t0.last : t1.last) + kBeyond;
    crossing_first_ = static_cast<std::uint16_t>(first < 0 ? 0 : first);
    crossing_last_ = static_cast<std::uint16_t>(last >= frame.width ? frame.width - 1 : last);
    return true;
}

void StripeExtractor::extract_stripe(const image::ImageView& frame, const StripeRegion& region,
                                     const triangulation::CompactSheetTable& sheet, StripeProfile& profile, bool seabed_laser_open,
                                     const CrossingTrack* track) {
    profile.status = StripeStatus::NotFound;
    // The pipe search is shared by both lasers: a stripe that stops before it must not report the
    // other laser's columns behind the seabed.
    pipe_search_.columns_behind_seabed = 0;
    pipe_search_.columns_behind_first_line = 0;
    if (!region.found) {
        return;
    }
    profile.has_pipe_peak = region.has_pipe_peak;
    profile.pipe_peak_row = region.pipe_peak_row;
    profile.seabed_peak_row = region.seabed_peak_row;
    profile.region_top = region.rows.top;
    profile.region_bottom = region.rows.bottom;
    profile.seabed_peak_depth_mm = region.seabed_depth_mm > 0 ? region.seabed_depth_mm : 0;

    profile.region_bands = region.band_count;
    if (region.band_count == 2) {
        profile.band_gap_top = static_cast<std::uint16_t>(region.bands[0].bottom + 1);
        profile.band_gap_bottom = static_cast<std::uint16_t>(region.bands[1].top - 1);
    }
    // Otsu over all the region's bands (they share no rows: counts stay < 2^21), on every fourth
    // column of every otsu_row_step-th row: still some 10,000-30,000 pixels a region, at a quarter
    // of the cost (on every pixel of those rows, the histogram was the M7's second-largest stage).
    for (std::uint8_t b = 0; b < region.band_count; ++b) {
        histogram_of_rows(frame, region.bands[b], histogram_, settings_.otsu_row_step, b > 0, kOtsuColumnStep);
    }
    const OtsuResult otsu = otsu_threshold(histogram_);
    profile.threshold = otsu.threshold;
    profile.background = otsu.background_mean;
    if (!otsu.separable || otsu.foreground_mean - otsu.background_mean < settings_.min_contrast) {
        return;  // no stripe in this region, only noise
    }
    const RunThresholds thresholds = hysteresis_thresholds(otsu, settings_.low_threshold_q8, settings_.min_contrast);
    const CentreSettings centre_settings{thresholds.low, otsu.background_mean, settings_.max_stripe_thickness,
                                         settings_.centre_fringe};
    // Each band's blobs and centres; a column with a cross-section in two bands has none.
    for (std::uint8_t b = 0; b < region.band_count; ++b) {
        if (!components_.label(frame, region.bands[b], thresholds)) {
            profile.status = StripeStatus::TooFragmented;
            return;
        }
        components_.filter_by_area(settings_.min_blob_area);
        // Components per band < 2^13 (the run table), two bands: no overflow.
        profile.blobs_kept = static_cast<std::uint16_t>(profile.blobs_kept + components_.components_kept());
        profile.blobs_removed = static_cast<std::uint16_t>(profile.blobs_removed + components_.components() -
                                                           components_.components_kept());
        column_centres(frame, region.bands[b], components_, centre_settings, scratch_, centres_, b > 0);
    }
    if (track != nullptr) {
        // Where either pipe stripe was followed, only this laser's followed centres (the region
        // there holds both stripes).
        for (std::uint32_t u = crossing_first_; u <= crossing_last_; ++u) {
            const bool own = track->found && u >= track->first && u <= track->last && track->peak[u] > 0;
            centres_.state[u] = own ? ColumnState::Valid : ColumnState::Empty;
            centres_.v_q8[u] = own ? track->v_q8[u] : 0;
            centres_.peak[u] = own ? track->peak[u] : 0;
        }
    }

    PieceSettings piece_settings{settings_.piece_jump,       settings_.max_column_gap,
                                       settings_.min_pipe_columns, settings_.seabed_tolerance_mm,
                                       settings_.min_pipe_height_mm, settings_.min_depth_mm,
                                       settings_.max_depth_mm,     region.seabed_depth_mm,
                                       settings_.max_seabed_step_mm, seabed_laser_open};
    if (seabed_laser_open) {
        // Rows the walk searches and centres on around the seabed peak (as seabed_rows() widens).
        piece_settings.seabed_peak_rows =
            rows_around(region.seabed_peak_row, std::int32_t{EndSettings{}.search_rows} + EndSettings{}.centre_rows);
    }
    find_pipe_segment(centres_, frame.width, sheet, piece_settings, pipe_search_, profile.column_class);
    find_pipe_ends(frame, region, sheet, seabed_laser_open, profile);
    // Seabeds open: the other seabed peak may be this laser's seabed. Where it lies farther on this
    // sheet and the pipe was not seen whole in front of the seabed taken (a pipe in front of the
    // sheets' crossing, its flank running on behind the other laser's seabed stripe towards its
    // own), the pipe is searched again in front of that one.
    const bool whole = pipe_search_.status == StripeStatus::PipeFound && profile.pipe_end_stop[0] == PipeEndStop::Faded &&
                       profile.pipe_end_stop[1] == PipeEndStop::Faded;
    if (seabed_laser_open && !whole &&
        region.other_seabed_depth_mm > region.seabed_depth_mm + std::int32_t{settings_.min_pipe_height_mm}) {
        PieceSettings farther = piece_settings;
        farther.seabed_depth_mm = region.other_seabed_depth_mm;
        farther.seabed_level_only = true;
        farther.other_stripe = pipe_search_.seabed;
        find_pipe_segment(centres_, frame.width, sheet, farther, pipe_search_, profile.column_class);
        find_pipe_ends(frame, region, sheet, seabed_laser_open, profile);
    }
    finish_profile(frame.width, profile);
}

void StripeExtractor::find_pipe_ends(const image::ImageView& frame, const StripeRegion& region,
                                     const triangulation::CompactSheetTable& sheet, bool seabed_laser_open, StripeProfile& profile) {
    profile.pipe_end_added = {};
    profile.pipe_end_stop = {};
    const StripeStatus found = pipe_search_.status;
    if (found == StripeStatus::PipeFound || found == StripeStatus::PipeAtImageEdge || found == StripeStatus::PipeBeyondRegion) {
        // Eq. 5's boundary points at the silhouette ends: the segment's dim flank columns.
        EndSettings end_settings;
        end_settings.seabed_tolerance_mm = settings_.seabed_tolerance_mm;
        end_settings.min_depth_mm = settings_.min_depth_mm;
        end_settings.max_depth_mm = settings_.max_depth_mm;
        end_settings.seabed_open = seabed_laser_open;
        if (seabed_laser_open) {
            // The seabed stripe taken for this laser's lies within search_rows of its peak's row
            // (a pipe's arc may pass the wider seabed_peak_rows at a shallow slope).
            end_settings.seabed_rows = rows_around(region.seabed_peak_row, end_settings.search_rows);
        }
        // The threshold follows the stripe's contrast (a quarter of Otsu's margin over the
        // background, from min_excess to min_centre_excess): a dim stripe in turbid water fades to
        // a few DN before the silhouette, and a bright one spills that much into the column beyond.
        // (<algorithm>'s std::clamp is not usable here: it drags in floating-point std::abs.)
        const std::int32_t margin = (std::int32_t{profile.threshold} - std::int32_t{profile.background}) / 4;
        const std::int32_t low = end_settings.min_excess, high = end_settings.min_centre_excess;
        end_settings.min_excess = static_cast<std::uint8_t>(margin < low ? low : (margin > high ? high : margin));
        PipeEnds ends;
        // The walk stays in the band of the segment's first column (the other band's rows are the
        // other laser's stripe's).
        RowRange walk_rows = region.bands[0];
        const std::int32_t segment_row = centres_.v_q8[pipe_search_.segment.first_column] >> 8;
        if (region.band_count == 2 && segment_row >= region.bands[1].top) walk_rows = region.bands[1];
        // Seabeds open: the regions part the lasers' rows half-way between the two seabed peaks,
        // but near the sheets' crossing a flank's end can lie past that midline, a few rows
        // short of the other laser's seabed stripe (its silhouette at the pipe's mid-height). The
        // walk may go 8 rows beyond the region; its curve, the sheet's depth range and the
        // seabeds' rows (pipe_clear_of_seabeds) still keep it off the other laser's stripes.
        if (seabed_laser_open) {
            constexpr std::int32_t kOpenWalkRows = 8;
            const std::int32_t top = std::int32_t{walk_rows.top} - kOpenWalkRows;
            const std::int32_t bottom = std::int32_t{walk_rows.bottom} + kOpenWalkRows;
            walk_rows.top = static_cast<std::uint16_t>(top < 0 ? 0 : top);
            walk_rows.bottom = static_cast<std::uint16_t>(bottom >= frame.height ? frame.height - 1 : bottom);
        }
        extend_pipe_ends(frame, walk_rows, sheet, end_settings, pipe_search_, centres_, profile.column_class, ends);
        profile.pipe_end_added = ends.added;
        profile.pipe_end_stop = ends.stop;
        // The boundary points keep the silhouette columns' rows; the profile drops those centres.
        PipeSegment& walked = pipe_search_.segment;
        walked.first_v_q8 = centres_.v_q8[walked.first_column];
        walked.last_v_q8 = centres_.v_q8[walked.last_column];
        if (ends.added[0] > 0) profile.column_class[walked.first_column] = ColumnClass::None;
        if (ends.added[1] > 0) profile.column_class[walked.last_column] = ColumnClass::None;
        // An end moved up to the image border is not seen (find_pipe_segment's rule).
        const PipeSegment& segment = pipe_search_.segment;
        if (segment.first_column <= settings_.max_column_gap || segment.last_column + settings_.max_column_gap >= frame.width - 1) {
            pipe_search_.status = StripeStatus::PipeAtImageEdge;
        } else if (found == StripeStatus::PipeFound &&
                   (ends.stop[0] == PipeEndStop::RegionEdge || ends.stop[1] == PipeEndStop::RegionEdge)) {
            pipe_search_.status = StripeStatus::PipeBeyondRegion;  // the flank leaves the region: its end is not seen
        } else if (found == StripeStatus::PipeBeyondRegion && ends.stop[0] == PipeEndStop::Faded &&
                   ends.stop[1] == PipeEndStop::Faded) {
            // The search saw a clipped cross-section beside the segment's end, but the walk found
            // the stripe fading at both silhouette ends inside the region: what touched the
            // region's edge lies beyond the silhouette (a seabed stripe at a band's edge).
            pipe_search_.status = StripeStatus::PipeFound;
        }
    }
}

}  // namespace slv::stripe
