// Runs the stripe extraction (or the memory-read floor) on one golden-vector frame a given number
// of times, on the Cortex-M7 under QEMU. scripts/m7-instructions-per-frame.sh counts the
// instructions of two runs with different repetition counts: their difference over the extra
// repetitions is the cost of one frame, without the set-up (loading the file through semihosting).
// usage: slv_extract_instructions_m7.elf <case.expected> <repetitions> [extract|floor|rows|histogram|runs|track|acquire_rows|acquire]
// rows, histogram and runs repeat one stage alone (on the regions of a first extraction); track is
// line streaming's frame (LineTracker: windows from a first extraction, every row, the tracked result);
// acquire_rows is line streaming's first acquisition frame, acquire both (LineAcquisition).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "../../unit/golden_io.hpp"
#include "slv/stripe/line_acquisition.hpp"
#include "slv/stripe/line_tracker.hpp"
#include "slv/stripe/row_sums.hpp"

namespace {

slv::stripe::StripeExtractor extractor;  // static: about 150 KiB
slv::triangulation::CompactSheetTable sheet_tables[2];
slv::stripe::LineTracker tracker;  // static: about 190 KiB
slv::stripe::LineAcquisition acquisition;
slv::stripe::FrameResult seed;

// The floor: read every byte of the frame once and add it up.
[[gnu::noinline]] std::uint32_t sum_all_bytes(const std::uint8_t* p, std::size_t n) {
    std::uint32_t sum = 0;
    for (std::size_t i = 0; i < n; ++i) {
        sum += p[i];
    }
    return sum;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 3) {
        std::printf("usage: %s <case.expected> <repetitions> [extract|floor]\n", argv[0]);
        return 2;
    }
    const std::string expected_path = argv[1];
    const int repetitions = std::atoi(argv[2]);
    const std::string mode = argc > 3 ? argv[3] : "extract";
    std::string expected;
    slv::stripe::ExtractionSettings settings;
    if (!slv::test::golden::read_text(expected_path, expected) || !slv::test::golden::parse_settings(expected, settings)) {
        std::printf("cannot read settings from %s\n", expected_path.c_str());
        return 1;
    }
    const std::string dir = expected_path.substr(0, expected_path.rfind('/'));
    const std::string frame_path = slv::test::golden::frame_path(expected, dir, SLV_REFERENCE_DIR);
    slv::test::golden::Frame frame;
    std::string table1;
    std::string table2;
    const bool tables = slv::test::golden::parse_tables(expected, table1, table2) &&
                        slv::test::golden::read_table(dir + "/" + table1, sheet_tables[0]) &&
                        slv::test::golden::read_table(dir + "/" + table2, sheet_tables[1]);
    const slv::stripe::SheetGeometry geometry{{&sheet_tables[0], &sheet_tables[1]}};
    if (!tables || !slv::test::golden::read_pgm(frame_path, frame) || !extractor.configure(settings, geometry).ok) {
        std::printf("cannot read %s or configure\n", frame_path.c_str());
        return 1;
    }
    const auto view = frame.view();
    const slv::stripe::FrameResult first = extractor.extract(view);  // the regions for the stage modes
    static std::uint32_t sums[slv::image::kMaxHeight];
    static slv::stripe::Histogram histogram;
    static slv::stripe::RunComponents components;
    std::uint32_t checksum = 0;
    for (int i = 0; i < repetitions; ++i) {
        if (mode == "floor") {
            checksum += sum_all_bytes(frame.pixels.data(), frame.pixels.size());
        } else if (mode == "rows") {
            slv::stripe::sum_rows(view, sums);
            checksum += sums[0];
        } else if (mode == "histogram" || mode == "runs") {
            for (const auto& s : first.stripes) {
                if (s.status == slv::stripe::StripeStatus::NotFound) {
                    continue;
                }
                const slv::stripe::RowRange rows{s.region_top, s.region_bottom};
                if (mode == "histogram") {
                    slv::stripe::histogram_of_rows(view, rows, histogram, settings.otsu_row_step, false,
                                                      slv::stripe::kOtsuColumnStep);
                    checksum += histogram[s.threshold];
                } else {
                    components.label(view, rows, slv::stripe::RunThresholds{s.threshold, s.threshold});
                    checksum += components.run_count();
                }
            }
        } else if (mode == "acquire_rows" || mode == "acquire") {
            // acquire: both acquisition frames (rows, then columns); the columns' frame alone is
            // the difference to acquire_rows.
            acquisition.begin_rows(extractor);
            for (std::uint16_t v = 0; v < view.height; ++v) acquisition.add_row(v, view.row(v));
            const slv::stripe::AcquireStatus rows = acquisition.finish_rows({});
            if (rows != slv::stripe::AcquireStatus::Ok) {
                std::printf("acquisition: %s\n", slv::stripe::describe(rows));
                return 1;
            }
            if (mode == "acquire") {
                acquisition.begin_columns();
                for (std::uint16_t v = 0; v < view.height; ++v) acquisition.add_row(v, view.row(v));
                checksum += static_cast<std::uint32_t>(acquisition.finish_columns(seed));
            }
        } else if (mode == "track") {
            if (tracker.begin(first, settings) != slv::stripe::TrackStatus::Tracked) {
                std::printf("not trackable: %s\n", slv::stripe::describe(first.status));
                return 1;
            }
            for (std::uint16_t v = 0; v < view.height; ++v) tracker.add_row(v, view.row(v));
            const slv::stripe::FrameResult* tracked = nullptr;
            slv::stripe::TrackCounts counts;
            checksum += static_cast<std::uint32_t>(tracker.finish(extractor, tracked, counts));
            checksum += tracked != nullptr ? static_cast<std::uint32_t>(tracked->status) : 0U;
        } else {
            checksum += static_cast<std::uint32_t>(extractor.extract(view).status);
        }
    }
    std::printf("%s x%d: %s (checksum %lu)\n", mode.c_str(), repetitions, slv::stripe::describe(first.status),
                static_cast<unsigned long>(checksum));
    return 0;
}
