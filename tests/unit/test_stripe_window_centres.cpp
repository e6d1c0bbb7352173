// Line streaming's centres: windows predicted per column, filled from rows as they arrive.
#include <catch2/catch.hpp>

#include <memory>
#include <string>

#include "golden_io.hpp"
#include "slv/stripe/otsu.hpp"
#include "slv/stripe/window_centres.hpp"

using namespace slv;
using namespace slv::stripe;

namespace {

// finish()'s working memory (large: not on the stack).
WindowScratch& scratch() {
    static auto memory = std::make_unique<WindowScratch>();
    return *memory;
}

struct Streamed {
    WindowStatus begun = WindowStatus::NotStarted;
    WindowStatus finished = WindowStatus::NotStarted;
    WindowCounts counts{};
};

// Streams every row of `frame` through the windows, as the camera would deliver them.
Streamed stream(WindowedCentres& windows, const image::ImageView& frame, const std::array<std::uint16_t, image::kMaxWidth>& tops,
                const CentreSettings& settings, ColumnCentres& out) {
    Streamed s;
    s.begun = windows.begin(tops, frame.width, frame.height);
    for (std::uint16_t v = 0; v < frame.height; ++v) windows.add_row(v, frame.row(v));
    s.finished = windows.finish(settings, scratch(), out, s.counts);
    return s;
}

// A synthetic frame: background 10, a stripe 5 rows thick in every column whose centre row runs
// from `first_row` with a slope of 1 row in 16 columns.
struct SyntheticFrame {
    static constexpr std::uint16_t kWidth = 640, kHeight = 256;
    std::array<std::uint8_t, kWidth * kHeight> pixels{};
    [[nodiscard]] image::ImageView view() const { return image::ImageView{pixels.data(), kWidth, kHeight, kWidth}; }
    [[nodiscard]] static int row_of(std::uint16_t u, int first_row) { return first_row + u / 16; }
    void paint(int first_row) {
        pixels.fill(10);
        constexpr std::uint8_t kProfile[5] = {60, 150, 220, 140, 50};
        for (std::uint16_t u = 0; u < kWidth; ++u) {
            for (int k = 0; k < 5; ++k) {
                pixels[static_cast<std::size_t>(row_of(u, first_row) - 2 + k) * kWidth + u] = kProfile[k];
            }
        }
    }
};

CentreSettings synthetic_settings() {
    CentreSettings s;
    s.threshold = 40;
    s.background = 10;
    s.max_thickness = 32;
    s.fringe = 2;
    return s;
}

std::array<std::uint16_t, image::kMaxWidth> tops_around(int first_row) {
    std::array<std::uint16_t, image::kMaxWidth> tops{};
    tops.fill(kNoWindow);
    for (std::uint16_t u = 0; u < SyntheticFrame::kWidth; ++u) {
        tops[u] = static_cast<std::uint16_t>(SyntheticFrame::row_of(u, first_row) - kWindowRows / 2);
    }
    return tops;
}

}  // namespace

TEST_CASE("windowed centres: a stripe that moved within its windows gives the centres of a window centred on it", "[stripe][window]") {
    auto frame = std::make_unique<SyntheticFrame>();
    auto windows = std::make_unique<WindowedCentres>();
    auto centred = std::make_unique<ColumnCentres>();
    auto moved = std::make_unique<ColumnCentres>();
    frame->paint(60);
    const Streamed a = stream(*windows, frame->view(), tops_around(60), synthetic_settings(), *centred);
    REQUIRE(a.begun == WindowStatus::Ok);
    REQUIRE(a.finished == WindowStatus::Ok);
    CHECK(a.counts.windows == SyntheticFrame::kWidth);
    CHECK(a.counts.valid == SyntheticFrame::kWidth);
    // The centre of the symmetric-ish profile: 60 + u/16 + (sum k w_k / sum w_k) - 2, w = gray - 10.
    const double offset = (0.0 * 50 + 1 * 140 + 2 * 210 + 3 * 130 + 4 * 40) / (50.0 + 140 + 210 + 130 + 40) - 2.0;
    for (std::uint16_t u = 0; u < SyntheticFrame::kWidth; u += 37) {
        INFO("column " << u);
        REQUIRE(centred->state[u] == ColumnState::Valid);
        CHECK(std::abs(centred->v_q8[u] / 256.0 - (SyntheticFrame::row_of(u, 60) + offset)) < 1.0 / 256);
        CHECK(centred->peak[u] == 220);
    }
    // Predicted 7 rows too high: the same centres, bit for bit.
    const Streamed b = stream(*windows, frame->view(), tops_around(60 - 7), synthetic_settings(), *moved);
    REQUIRE(b.finished == WindowStatus::Ok);
    CHECK(b.counts.valid == SyntheticFrame::kWidth);
    int same = 0;
    for (std::uint16_t u = 0; u < SyntheticFrame::kWidth; ++u) same += moved->v_q8[u] == centred->v_q8[u] ? 1 : 0;
    CHECK(same == SyntheticFrame::kWidth);
}

TEST_CASE("windowed centres: a stripe that left its windows is Clipped or Empty, never a centre elsewhere", "[stripe][window]") {
    auto frame = std::make_unique<SyntheticFrame>();
    auto windows = std::make_unique<WindowedCentres>();
    auto out = std::make_unique<ColumnCentres>();
    frame->paint(100);
    // Predicted 14 rows off: the cross-section (with its fringe) runs into the window's last rows.
    const Streamed near_edge = stream(*windows, frame->view(), tops_around(100 - 14), synthetic_settings(), *out);
    REQUIRE(near_edge.finished == WindowStatus::Ok);
    CHECK(near_edge.counts.clipped == SyntheticFrame::kWidth);
    CHECK(near_edge.counts.valid == 0);
    // 40 rows off: nothing of the stripe in any window.
    const Streamed away = stream(*windows, frame->view(), tops_around(100 - 40), synthetic_settings(), *out);
    REQUIRE(away.finished == WindowStatus::Ok);
    CHECK(away.counts.empty == SyntheticFrame::kWidth);
    CHECK(away.counts.valid == 0);
}

TEST_CASE("windowed centres: missed rows, an early finish and bad sizes are reported, with no centre", "[stripe][window]") {
    auto frame = std::make_unique<SyntheticFrame>();
    auto windows = std::make_unique<WindowedCentres>();
    auto out = std::make_unique<ColumnCentres>();
    frame->paint(60);
    WindowCounts counts;
    CHECK(windows->finish(synthetic_settings(), scratch(), *out, counts) == WindowStatus::NotStarted);
    const auto tops = tops_around(60);
    const image::ImageView view = frame->view();
    REQUIRE(windows->begin(tops, view.width, view.height) == WindowStatus::Ok);
    for (std::uint16_t v = 0; v < view.height; ++v) {
        if (v == 70) continue;  // a lost row
        const WindowStatus st = windows->add_row(v, view.row(v));
        CHECK(st == (v == 71 ? WindowStatus::RowSkipped : WindowStatus::Ok));
    }
    CHECK(windows->finish(synthetic_settings(), scratch(), *out, counts) == WindowStatus::RowSkipped);
    CHECK(counts.valid == 0);
    CHECK(out->state[100] == ColumnState::Empty);
    // The next frame starts clean; one that ends early says so.
    REQUIRE(windows->begin(tops, view.width, view.height) == WindowStatus::Ok);
    for (std::uint16_t v = 0; v < 80; ++v) CHECK(windows->add_row(v, view.row(v)) == WindowStatus::Ok);
    CHECK(windows->finish(synthetic_settings(), scratch(), *out, counts) == WindowStatus::RowsMissing);
    CHECK(windows->begin(tops, view.width, kWindowRows - 1) == WindowStatus::BadGeometry);
    CHECK(windows->begin(tops, image::kMaxWidth + 1, view.height) == WindowStatus::BadGeometry);
    CHECK(windows->add_row(0, view.row(0)) == WindowStatus::NotStarted);
    CHECK(std::string(describe(WindowStatus::RowSkipped)).find("missed") != std::string::npos);
}

TEST_CASE("windowed centres on the golden frames: windows around the whole-frame centres give them again", "[stripe][window][golden]") {
    // Each laser's windows centred on the whole-frame extraction's centres, with its threshold and
    // background: the fraction of those columns whose windowed centre is the same, bit for bit.
    // (Pipe-end columns walked with a local threshold, and columns where the largest component's
    // brightest pixel is not the window's brightest, may differ.)
    const std::string golden_dir = SLV_GOLDEN_DIR;
    std::string manifest;
    REQUIRE(test::golden::read_text(golden_dir + "/manifest.txt", manifest));
    auto extractor = std::make_unique<StripeExtractor>();
    auto tables = std::make_unique<triangulation::CompactSheetTable[]>(2);
    auto windows = std::make_unique<WindowedCentres>();
    auto out = std::make_unique<ColumnCentres>();
    std::size_t start = 0;
    long all_columns = 0, all_same = 0;
    int cases = 0;
    while (start < manifest.size()) {
        const std::size_t end = manifest.find('\n', start);
        const std::string name = manifest.substr(start, end - start);
        start = end == std::string::npos ? manifest.size() : end + 1;
        if (name.empty()) continue;
        std::string expected;
        REQUIRE(test::golden::read_text(golden_dir + "/" + name + ".expected", expected));
        const std::string frame_path = test::golden::frame_path(expected, golden_dir, SLV_REFERENCE_DIR);
        if (frame_path.empty()) continue;  // a table-only case
        INFO("golden case " << name);
        ExtractionSettings settings;
        REQUIRE(test::golden::parse_settings(expected, settings));
        std::string table1, table2;
        REQUIRE(test::golden::parse_tables(expected, table1, table2));
        REQUIRE(test::golden::read_table(golden_dir + "/" + table1, tables[0]));
        REQUIRE(test::golden::read_table(golden_dir + "/" + table2, tables[1]));
        REQUIRE(extractor->configure(settings, SheetGeometry{{&tables[0], &tables[1]}}).ok);
        test::golden::Frame frame;
        REQUIRE(test::golden::read_pgm(frame_path, frame));
        const FrameResult& result = extractor->extract(frame.view());
        ++cases;
        for (const StripeProfile& profile : result.stripes) {
            std::array<std::uint16_t, image::kMaxWidth> tops{};
            tops.fill(kNoWindow);
            long columns = 0;
            for (std::uint16_t u = 0; u < frame.width; ++u) {
                if (profile.column_class[u] == ColumnClass::None) continue;
                const int row = profile.centre_v_q8[u] >> 8;
                tops[u] = static_cast<std::uint16_t>(row > kWindowRows / 2 ? row - kWindowRows / 2 : 0);
                ++columns;
            }
            if (columns == 0) continue;
            // The extraction's centre threshold: the hysteresis' low one.
            OtsuResult otsu;
            otsu.threshold = profile.threshold;
            otsu.background_mean = profile.background;
            CentreSettings cs;
            cs.threshold = hysteresis_thresholds(otsu, settings.low_threshold_q8, settings.min_contrast).low;
            cs.background = profile.background;
            cs.max_thickness = settings.max_stripe_thickness;
            cs.fringe = settings.centre_fringe;
            WindowCounts counts;
            REQUIRE(windows->begin(tops, frame.width, frame.height) == WindowStatus::Ok);
            for (std::uint16_t v = 0; v < frame.height; ++v) REQUIRE(windows->add_row(v, frame.view().row(v)) == WindowStatus::Ok);
            REQUIRE(windows->finish(cs, scratch(), *out, counts) == WindowStatus::Ok);
            CHECK(counts.windows == columns);
            long same = 0;
            for (std::uint16_t u = 0; u < frame.width; ++u) {
                if (profile.column_class[u] == ColumnClass::None) continue;
                same += out->state[u] == ColumnState::Valid && out->v_q8[u] == profile.centre_v_q8[u] ? 1 : 0;
            }
            INFO("columns " << columns << " same " << same << " clipped " << counts.clipped << " thick " << counts.thick);
            CHECK(same * 100 >= columns * 90);
            all_columns += columns;
            all_same += same;
        }
    }
    INFO("all columns " << all_columns << " same " << all_same);
    CHECK(cases >= 12);
    CHECK(all_same * 1000 >= all_columns * 990);  // 33,379 of 33,588 when written
    WARN("windowed centres equal to the whole-frame ones: " << all_same << " of " << all_columns << " columns");
}
