// Line streaming's tracking: a frame extracted from windows the previous frame placed.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "golden_io.hpp"
#include "slv/stripe/line_acquisition.hpp"
#include "slv/stripe/line_tracker.hpp"

using namespace slv;
using namespace slv::stripe;

namespace {

struct GoldenCase {
    std::string name;
    ExtractionSettings settings;
    test::golden::Frame frame;
};

// The golden cases with a frame, their tables loaded into `tables` when `load` is called.
struct GoldenSet {
    std::string golden_dir = SLV_GOLDEN_DIR;
    std::vector<std::string> names;
    GoldenSet() {
        std::string manifest;
        REQUIRE(test::golden::read_text(golden_dir + "/manifest.txt", manifest));
        std::size_t start = 0;
        while (start < manifest.size()) {
            const std::size_t end = manifest.find('\n', start);
            const std::string name = manifest.substr(start, end - start);
            start = end == std::string::npos ? manifest.size() : end + 1;
            if (!name.empty()) names.push_back(name);
        }
    }
    // False for a case without a frame.
    bool load(const std::string& name, GoldenCase& c, triangulation::CompactSheetTable* tables) const {
        std::string expected;
        REQUIRE(test::golden::read_text(golden_dir + "/" + name + ".expected", expected));
        const std::string frame_path = test::golden::frame_path(expected, golden_dir, SLV_REFERENCE_DIR);
        if (frame_path.empty()) return false;
        c.name = name;
        REQUIRE(test::golden::parse_settings(expected, c.settings));
        std::string table1, table2;
        REQUIRE(test::golden::parse_tables(expected, table1, table2));
        REQUIRE(test::golden::read_table(golden_dir + "/" + table1, tables[0]));
        REQUIRE(test::golden::read_table(golden_dir + "/" + table2, tables[1]));
        REQUIRE(test::golden::read_pgm(frame_path, c.frame));
        return true;
    }
};

// Streams the frame's rows, each moved down by `shift` rows (rows above the top are background).
TrackStatus track(LineTracker& tracker, StripeExtractor& extractor, const FrameResult& previous, const GoldenCase& c, int shift,
                  const FrameResult*& result, TrackCounts& counts) {
    const TrackStatus begun = tracker.begin(previous, c.settings);
    if (begun != TrackStatus::Tracked) return begun;
    const image::ImageView view = c.frame.view();
    std::vector<std::uint8_t> row(view.width);
    for (std::uint16_t v = 0; v < view.height; ++v) {
        const int source = v - shift;
        if (source >= 0 && source < view.height) {
            std::copy(view.row(static_cast<std::uint16_t>(source)), view.row(static_cast<std::uint16_t>(source)) + view.width, row.begin());
        } else {
            std::fill(row.begin(), row.end(), view.row(0)[0]);
        }
        REQUIRE(tracker.add_row(v, row.data()) == WindowStatus::Ok);
    }
    return tracker.finish(extractor, result, counts);
}

int column_of(const features::ImagePointQ8& p) { return p.u_q8 >> 8; }

// What the golden-frame cases share (large: on the heap).
struct Rig {
    const GoldenSet set;
    std::unique_ptr<StripeExtractor> extractor = std::make_unique<StripeExtractor>();
    std::unique_ptr<triangulation::CompactSheetTable[]> tables = std::make_unique<triangulation::CompactSheetTable[]>(2);
    std::unique_ptr<LineTracker> tracker = std::make_unique<LineTracker>();
    std::unique_ptr<FrameResult> whole = std::make_unique<FrameResult>();
    std::unique_ptr<GoldenCase> c = std::make_unique<GoldenCase>();
    // Loads a case and extracts its frame whole into `whole`; false for a case without a frame.
    bool load(const std::string& name) {
        if (!set.load(name, *c, tables.get())) return false;
        REQUIRE(extractor->configure(c->settings, SheetGeometry{{&tables[0], &tables[1]}}).ok);
        *whole = extractor->extract(c->frame.view());
        return true;
    }
};

}  // namespace

TEST_CASE("line tracking on the golden frames: what the whole-frame extraction found, from windows alone", "[stripe][track][golden]") {
    Rig rig;
    auto& [set, extractor, tables, tracker, whole, c] = rig;
    int trackable = 0, same_status = 0, features = 0;
    long centred = 0, same_centre = 0;
    int worst_boundary_columns = 0;
    for (const std::string& name : set.names) {
        if (!rig.load(name)) continue;
        INFO("golden case " << name);
        const FrameResult* tracked = nullptr;
        TrackCounts counts;
        const TrackStatus status = track(*tracker, *extractor, *whole, *c, 0, tracked, counts);
        if (!TrackingExtractor::trackable(*whole)) {
            CHECK(status == TrackStatus::NotTrackable);
            continue;
        }
        ++trackable;
        INFO("track status " << describe(status));
        REQUIRE(status == TrackStatus::Tracked);
        REQUIRE(tracked != nullptr);
        same_status += tracked->status == whole->status ? 1 : 0;
        INFO("whole " << describe(whole->status) << " tracked " << describe(tracked->status));
        CHECK(tracked->status == whole->status);
        for (std::size_t laser = 0; laser < 2; ++laser) {
            const StripeProfile& a = whole->stripes[laser];
            const StripeProfile& b = tracked->stripes[laser];
            for (std::uint16_t u = 0; u < c->frame.width; ++u) {
                if (a.column_class[u] == ColumnClass::None) continue;
                ++centred;
                same_centre += b.column_class[u] == a.column_class[u] && b.centre_v_q8[u] == a.centre_v_q8[u] ? 1 : 0;
            }
        }
        if (whole->status == FrameStatus::FeaturesFound && tracked->status == FrameStatus::FeaturesFound) {
            ++features;
            const features::ImagePointQ8 wa[4] = {whole->boundary.p1l, whole->boundary.p1r, whole->boundary.p2l, whole->boundary.p2r};
            const features::ImagePointQ8 ta[4] = {tracked->boundary.p1l, tracked->boundary.p1r, tracked->boundary.p2l,
                                                  tracked->boundary.p2r};
            for (int k = 0; k < 4; ++k) {
                const int d = std::abs(column_of(wa[k]) - column_of(ta[k]));
                worst_boundary_columns = d > worst_boundary_columns ? d : worst_boundary_columns;
            }
        }
    }
    INFO("trackable " << trackable << " same status " << same_status << " features " << features << " centres " << centred << " same "
                      << same_centre << " worst boundary " << worst_boundary_columns << " columns");
    CHECK(trackable >= 10);
    CHECK(features >= 4);
    CHECK(same_centre * 100 >= centred * 97);
    CHECK(same_status == trackable);
    CHECK(worst_boundary_columns <= 6);  // 4 when written: no walk to the silhouette ends
    WARN("line tracking vs whole frame: " << same_status << " of " << trackable << " trackable frames with the same status, " << same_centre
                                          << " of " << centred << " centres bit for bit, boundary points within " << worst_boundary_columns
                                          << " columns");
}

TEST_CASE("line tracking: a stripe that moved a few rows is tracked; one that jumped is Lost", "[stripe][track][golden]") {
    Rig rig;
    auto& [set, extractor, tables, tracker, whole, c] = rig;
    REQUIRE(rig.load("straight_pipe_noisy"));
    REQUIRE(whole->status == FrameStatus::FeaturesFound);
    const FrameResult* tracked = nullptr;
    TrackCounts counts;
    REQUIRE(track(*tracker, *extractor, *whole, *c, 5, tracked, counts) == TrackStatus::Tracked);
    CHECK(tracked->status == FrameStatus::FeaturesFound);
    // Every centre moved down by the 5 rows (within the centre's noise: the same pixels, 5 rows on).
    int moved = 0, centres = 0;
    for (std::uint16_t u = 0; u < c->frame.width; ++u) {
        if (whole->stripes[0].column_class[u] == ColumnClass::None || tracked->stripes[0].column_class[u] == ColumnClass::None) continue;
        ++centres;
        moved += tracked->stripes[0].centre_v_q8[u] - whole->stripes[0].centre_v_q8[u] == 5 * 256 ? 1 : 0;
    }
    CHECK(moved * 100 >= centres * 97);
    // 20 rows: out of the 32-row windows.
    CHECK(track(*tracker, *extractor, *whole, *c, 20, tracked, counts) == TrackStatus::Lost);
    CHECK(counts.lasers[0].clipped + counts.lasers[0].empty > counts.lasers[0].windows / 2);
}

TEST_CASE("line tracking: nothing to track, and missed rows, are reported", "[stripe][track]") {
    auto tracker = std::make_unique<LineTracker>();
    auto extractor = std::make_unique<StripeExtractor>();
    auto previous = std::make_unique<FrameResult>();
    ExtractionSettings settings;
    previous->attribution = Attribution::Ambiguous;
    CHECK(tracker->begin(*previous, settings) == TrackStatus::NotTrackable);
    const FrameResult* result = nullptr;
    TrackCounts counts;
    CHECK(tracker->finish(*extractor, result, counts) == TrackStatus::NotTrackable);
    CHECK(result == nullptr);
    CHECK(tracker->add_row(0, nullptr) == WindowStatus::NotStarted);
    // A trackable previous frame, a row missed.
    previous->attribution = Attribution::Unique;
    settings.image_width = 64;
    settings.image_height = 64;
    for (std::uint16_t u = 0; u < 64; ++u) {
        previous->stripes[0].column_class[u] = ColumnClass::Seabed;
        previous->stripes[0].centre_v_q8[u] = 30 * 256;
    }
    previous->stripes[0].valid_columns = 64;
    REQUIRE(tracker->begin(*previous, settings) == TrackStatus::Tracked);
    std::array<std::uint8_t, 64> row{};
    for (std::uint16_t v = 0; v < 64; ++v) {
        if (v != 20) tracker->add_row(v, row.data());
    }
    CHECK(tracker->finish(*extractor, result, counts) == TrackStatus::RowsIncomplete);
    CHECK(result == nullptr);
    CHECK(std::string(describe(TrackStatus::Lost)).find("acquire") != std::string::npos);
}

TEST_CASE("line acquisition on the golden frames: rows, then columns, then a tracked frame like the whole-frame one",
          "[stripe][track][acquire][golden]") {
    // Three frames of a still scene (the golden frame three times): row sums, the regions'
    // brightest pixels and Otsu, then the first tracked frame, against extract() on the same frame.
    Rig rig;
    auto& [set, extractor, tables, tracker, whole, c] = rig;
    auto acquisition = std::make_unique<LineAcquisition>();
    auto seed = std::make_unique<FrameResult>();
    int acquired = 0, same_status = 0, refused = 0, trackable = 0;
    long centred = 0, same_centre = 0;
    for (const std::string& name : set.names) {
        if (!rig.load(name)) continue;
        INFO("golden case " << name);
        trackable += TrackingExtractor::trackable(*whole) ? 1 : 0;
        const image::ImageView view = c->frame.view();
        REQUIRE(acquisition->begin_rows(*extractor) == AcquireStatus::Ok);
        for (std::uint16_t v = 0; v < view.height; ++v) REQUIRE(acquisition->add_row(v, view.row(v)) == AcquireStatus::Ok);
        const AcquireStatus rows = acquisition->finish_rows(DepthHint{});
        if (rows != AcquireStatus::Ok) {
            INFO("rows: " << describe(rows) << "; whole frame " << describe(whole->status));
            CHECK(rows == AcquireStatus::NoStripes);
            ++refused;
            continue;
        }
        REQUIRE(acquisition->begin_columns() == AcquireStatus::Ok);
        for (std::uint16_t v = 0; v < view.height; ++v) REQUIRE(acquisition->add_row(v, view.row(v)) == AcquireStatus::Ok);
        const AcquireStatus columns = acquisition->finish_columns(*seed);
        INFO("columns: " << describe(columns));
        if (columns != AcquireStatus::Ok) {
            ++refused;
            continue;
        }
        for (std::size_t laser = 0; laser < 2; ++laser) {
            INFO("laser " << laser);
            CHECK(seed->stripes[laser].threshold == whole->stripes[laser].threshold);
        }
        const FrameResult* tracked = nullptr;
        TrackCounts counts;
        const TrackStatus status = track(*tracker, *extractor, *seed, *c, 0, tracked, counts);
        INFO("track: " << describe(status));
        REQUIRE(status == TrackStatus::Tracked);
        ++acquired;
        INFO("whole " << describe(whole->status) << " tracked " << describe(tracked->status));
        CHECK(tracked->status == whole->status);
        same_status += tracked->status == whole->status ? 1 : 0;
        for (std::size_t laser = 0; laser < 2; ++laser) {
            for (std::uint16_t u = 0; u < view.width; ++u) {
                if (whole->stripes[laser].column_class[u] == ColumnClass::None) continue;
                ++centred;
                same_centre += tracked->stripes[laser].column_class[u] == whole->stripes[laser].column_class[u] &&
                                       tracked->stripes[laser].centre_v_q8[u] == whole->stripes[laser].centre_v_q8[u]
                                   ? 1
                                   : 0;
            }
        }
    }
    INFO("acquired " << acquired << " of " << trackable << " trackable; refused " << refused << "; same status " << same_status
                     << "; centres " << same_centre << " of " << centred);
    CHECK(acquired >= trackable - 1);
    CHECK(same_centre * 100 >= centred * 97);
    WARN("line acquisition: " << acquired << " acquired (whole-frame trackable " << trackable << "), " << same_status
                              << " with the whole frame's status, centres " << same_centre << " of " << centred << " as the whole frame's");
}
