// slv-extract: runs the sensor's stripe extraction (the code the firmware runs) on frames and
// prints what it found: both stripes, the pipe segments, eq. 5's boundary points, eq. 8's centroid
// and eq. 7's check between consecutive frames.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "slv/calibration/sensor_json.hpp"
#include "slv/evaluation/stripe_score.hpp"
#include "slv/extraction/sensor_extractor.hpp"
#include "slv/features/feature_check.hpp"
#include "slv/io/pgm.hpp"
#include "slv/recording/recording_reader.hpp"
#include "slv/stripe/extractor.hpp"
#include "slv/tools/cli_checks.hpp"
#include "slv/tools/output_file.hpp"

using namespace slv;
namespace fs = std::filesystem;

namespace {

struct Job {
    fs::path frame;
    fs::path calibration;
    double seabed_hint_mm = 0.0;  // 0: none (the extraction needs no working distance)
    fs::path ground_truth;  // reference frames: the CSV of exact stripe centres
};

// Ground-truth stripe centres of a reference frame: per laser, per column, the rows of every
// stripe piece crossing it (columns laser, piece, u, v, ...).
using TruthRows = std::array<evaluation::ColumnTruth, 2>;

TruthRows read_truth(const fs::path& csv, int width) {
    std::ifstream in(csv);
    if (!in) {
        throw std::runtime_error("cannot open " + csv.string());
    }
    TruthRows rows;
    for (auto& r : rows) {
        r.resize(static_cast<std::size_t>(width));
    }
    std::string line;
    std::getline(in, line);  // header
    int line_number = 1;
    while (std::getline(in, line)) {
        ++line_number;
        int laser = 0;
        int piece = 0;
        double u = 0.0;
        double v = 0.0;
        if (std::sscanf(line.c_str(), "%d,%d,%lf,%lf", &laser, &piece, &u, &v) != 4 || laser < 1 || laser > 2) {
            throw std::runtime_error(csv.string() + ":" + std::to_string(line_number) + ": not a ground-truth row");
        }
        const long column = std::lround(u);
        if (column >= 0 && column < width) {
            rows[static_cast<std::size_t>(laser - 1)][static_cast<std::size_t>(column)].push_back(v);
        }
    }
    return rows;
}

void print_score(const stripe::FrameResult& r, const TruthRows& truth) {
    for (std::size_t laser = 0; laser < 2; ++laser) {
        const evaluation::StripeScore sc = evaluation::score_stripe(r.stripes[laser], truth[laser]);
        std::printf("  score laser %zu: %d of %d columns found (%.2f %%), %d more than 2 px off, RMS %.3f px, worst %.3f px\n",
                    laser + 1, sc.found, sc.visible, sc.found_percent(), sc.far, sc.rms(), sc.worst);
    }
}

double px(std::int32_t q8) { return q8 / 256.0; }

const char* describe(features::FeatureVerdict verdict) {
    switch (verdict) {
        case features::FeatureVerdict::Accepted: return "accepted";
        case features::FeatureVerdict::Rejected: return "rejected (the centroid jumped)";
        case features::FeatureVerdict::NoReference: return "no previous frame with features";
    }
    return "unknown";
}

// A reference folder holds frame_0000.pgm with its calibration in frame_0000.json.
std::vector<Job> reference_jobs(const fs::path& frames_dir) {
    std::vector<Job> jobs;
    for (const char* name : {"pb_straight_pipe_parallel", "a_flat_seabed_450", "d_plate_700"}) {
        const fs::path folder = frames_dir / name;
        std::ifstream in(folder / "frame_0000.json");
        if (!in) {
            throw std::runtime_error("cannot open " + (folder / "frame_0000.json").string() +
                                     " (pass --reference with the folder holding frames/)");
        }
        jobs.push_back({folder / "frame_0000_clean.pgm", folder / "frame_0000.json", 0.0, folder / "frame_0000_gt.csv"});
        jobs.push_back({folder / "frame_0000.pgm", folder / "frame_0000.json", 0.0, folder / "frame_0000_gt.csv"});
    }
    return jobs;
}

void print_result(const stripe::FrameResult& r, double milliseconds) {
    std::printf("  frame: %s  (%.2f ms)\n", stripe::describe(r.status), milliseconds);
    std::printf("  eq. 2: row of maximum sum %u, ROI rows %u-%u; minima of T at rows", r.max_sum_row, r.roi_top,
                r.roi_bottom);
    for (std::uint8_t i = 0; i < r.peak_count; ++i) {
        std::printf(" %u", r.peak_rows[i]);
    }
    std::printf("\n  attribution: %s", stripe::describe(r.attribution));
    if (r.unattributed_peaks > 0 || r.contested_peaks > 0) {
        std::printf(" (%u peaks no laser explains, %u either could claim: dropped)", r.unattributed_peaks, r.contested_peaks);
    }
    if (r.refusal != stripe::ReadingRefusal::None) {
        std::printf("\n    the reading (%s) was refused: %s", stripe::describe(r.refused_attribution), stripe::describe(r.refusal));
    }
    std::printf("\n");
    for (int laser = 0; laser < 2; ++laser) {
        const stripe::StripeProfile& s = r.stripes[static_cast<std::size_t>(laser)];
        std::printf("  laser %d: %s\n", laser + 1, stripe::describe(s.status));
        if (s.status == stripe::StripeStatus::NotFound) {
            continue;
        }
        std::printf("    region rows %u-%u, seabed row %u", s.region_top, s.region_bottom, s.seabed_peak_row);
        if (r.attribution == stripe::Attribution::SeabedAmbiguous) {
            std::printf(" (either laser's: its centres dropped)");
        } else {
            std::printf(" (%d mm on this sheet)", static_cast<int>(s.seabed_peak_depth_mm));
        }
        if (s.has_pipe_peak) {
            std::printf(", pipe row %u", s.pipe_peak_row);
        }
        if (s.region_bands == 2) {
            std::printf("; rows %u-%u skipped (the other laser's stripe crosses this one)", s.band_gap_top, s.band_gap_bottom);
        }
        std::printf("; Otsu threshold %u over background %u; blobs kept %u, removed %u\n", s.threshold, s.background,
                    s.blobs_kept, s.blobs_removed);
        int on_pipe = 0;
        for (const auto c : s.column_class) {
            on_pipe += c == stripe::ColumnClass::Pipe ? 1 : 0;
        }
        std::printf("    centres in %u columns (%d on the pipe)", s.valid_columns, on_pipe);
        if (s.columns_off_sheet > 0 || s.pieces_behind_seabed > 0) {
            std::printf("; dropped: %u centres off this sheet, %u pieces behind the seabed", s.columns_off_sheet,
                        s.pieces_behind_seabed);
        }
        if (s.columns_in_open_seabeds > 0) {
            std::printf("; dropped: %u raised centres in the open seabeds' rows", s.columns_in_open_seabeds);
        }
        if (s.columns_mixed > 0) {
            std::printf("; no centre: %u columns that mix two surfaces", s.columns_mixed);
        }
        if (s.pipe_segment_known()) {
            std::printf("; pipe segment columns %u-%u (ends: %s, %s)", s.pipe.first_column, s.pipe.last_column,
                        stripe::describe(s.pipe_end_stop[0]), stripe::describe(s.pipe_end_stop[1]));
        }
        std::printf("\n");
    }
    if (r.status == stripe::FrameStatus::FeaturesFound) {
        const auto& b = r.boundary;
        std::printf("  eq. 5 boundary points (u, v): p1l (%.2f, %.2f) p1r (%.2f, %.2f) p2l (%.2f, %.2f) p2r (%.2f, %.2f)\n",
                    px(b.p1l.u_q8), px(b.p1l.v_q8), px(b.p1r.u_q8), px(b.p1r.v_q8), px(b.p2l.u_q8), px(b.p2l.v_q8),
                    px(b.p2r.u_q8), px(b.p2r.v_q8));
        std::printf("  eq. 8 centroid: (%.2f, %.2f)\n", px(r.centroid.u_q8), px(r.centroid.v_q8));
    }
}

// The sidecar's stripe points of one frame ("points": equal-length arrays "laser", "u", "v") as
// rows per laser and column. The sidecar is outside data: every array is checked before it is
// indexed, and a malformed one is refused with the file, the frame and the field named.
// Replays a recording: extracts every frame and, if the ground-truth sidecar is beside it, scores
// the centres against it. Prints a summary (statuses, columns found, RMS error).
int replay(const fs::path& recording_path, double seabed_hint_mm) {
    recording::RecordingReader reader(recording_path);
    if (reader.has_file_header() && reader.kind() == recording::FileKind::GroundTruth) {
        throw std::runtime_error(recording_path.string() + " is a ground-truth sidecar, not a recording: give the .slvrec beside it");
    }
    std::optional<recording::RecordingReader> truth_reader;
    const fs::path truth_path = fs::path(recording_path).replace_extension(".slvgt");
    if (fs::exists(truth_path)) {
        truth_reader.emplace(truth_path);
        if (truth_reader->kind() != recording::FileKind::GroundTruth) {
            throw std::runtime_error(
                truth_path.string() +
                " is not a ground-truth sidecar (its file header does not say so): move it away or regenerate it with slv-sim");
        }
    }
    std::unique_ptr<extraction::SensorExtractor> extractor;
    std::optional<recording::RecordingMetadata> metadata;
    std::map<std::string, int> statuses;
    evaluation::StripeScore total;
    int frames = 0;
    int features = 0;
    while (auto record = reader.next()) {
        if (record->is(recording::RecordType::Metadata)) {
            metadata = recording::decode_metadata(*record);
            extractor = std::make_unique<extraction::SensorExtractor>(metadata->calibration.geometry);
            if (seabed_hint_mm > 0.0) extractor->set_altitude_hint(seabed_hint_mm);
            continue;
        }
        if (!record->is(recording::RecordType::Frame)) {
            continue;
        }
        if (!metadata) {
            throw std::runtime_error("the recording has no metadata before its first frame");
        }
        const recording::FrameRecord frame = recording::decode_frame(*record);
        const image::ImageView view{frame.pixels.data(), frame.width, frame.height, frame.width};
        const stripe::FrameResult& r = extractor->extract(view);
        ++frames;
        ++statuses[stripe::describe(r.status)];
        features += r.status == stripe::FrameStatus::FeaturesFound ? 1 : 0;
        // The ground truth of the same frame (the sidecar holds them in frame order).
        while (truth_reader) {
            auto t = truth_reader->next();
            if (!t) {
                truth_reader.reset();
                break;
            }
            if (!t->is(recording::RecordType::GroundTruth)) {
                continue;
            }
            const recording::GroundTruthRecord g = recording::decode_ground_truth(*t);
            if (g.frame_index != frame.frame_index) {
                continue;
            }
            const TruthRows truth = evaluation::truth_stripe_rows(
                g.truth, frame.width, truth_path.string() + ": ground truth of frame " + std::to_string(g.frame_index));
            for (std::size_t laser = 0; laser < 2; ++laser) {
                total.add(evaluation::score_stripe(r.stripes[laser], truth[laser]));
            }
            break;
        }
    }
    if (frames == 0) {
        // Nothing to show: a calibration or a sidecar given as a recording, or a recording
        // damaged before its first frame. Exit non-zero, not a report of zeros.
        std::string why = metadata ? "it has metadata but no frame" : "it has no metadata and no frame";
        if (!reader.has_file_header()) why += ", and no recording header";
        throw std::runtime_error(recording_path.string() + ": no frame could be read (" + why +
                                 "): check it is a recording (.slvrec) from slv-sim or the sensor, not a calibration or a .slvgt sidecar");
    }
    std::printf("%s: %d frames, %d with the four pipe features\n", recording_path.c_str(), frames, features);
    for (const auto& [status, count] : statuses) {
        std::printf("  %5d  %s\n", count, status.c_str());
    }
    if (total.visible > 0) {
        std::printf("  against the ground truth: %d of %d stripe columns found (%.2f %%), %d more than 2 px off, RMS %.3f px\n",
                    total.found, total.visible, total.found_percent(), total.far, total.rms());
    }
    for (const auto& d : reader.damage()) {
        std::printf("  damage: %s\n", d.describe().c_str());
    }
    if (!reader.complete()) {
        std::printf("  the recording is incomplete (cut short or damaged): the records above are what it held\n");
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Runs the SLV sensor's stripe extraction on frames and prints what it found."};
    std::vector<std::string> frames;
    std::string calibration;
    double seabed_hint = 0.0;
    std::string reference = SLV_DEFAULT_REFERENCE_DIR;
    app.add_option("frames", frames, "PGM frames (8-bit, P5); without any, the reference frames are used")->check(tools::input_file());
    app.add_option("-c,--calibration", calibration, "sensor calibration JSON (needed with frames)")->check(tools::input_file());
    app.add_option("--seabed-hint", seabed_hint,
                   "camera to seabed along the optical axis, mm (e.g. from the DVL): only decides frames whose stripes fit "
                   "either laser; the extraction needs no working distance")
        ->check(tools::finite_in(50.0, 5000.0));
    app.add_option("--reference", reference, "folder with the reference material (holds frames/)")->check(CLI::ExistingDirectory);
    std::string recording_path;
    app.add_option("-r,--recording", recording_path, "replay a recording (.slvrec), scored against its .slvgt if present")
        ->check(tools::input_file());
    CLI11_PARSE(app, argc, argv);

    try {
        if (!recording_path.empty()) {
            return tools::finish_output(replay(recording_path, seabed_hint), "slv-extract");
        }
        std::vector<Job> jobs;
        if (frames.empty()) {
            std::printf("No frames given: running on the reference frames in %s/frames\n", reference.c_str());
            jobs = reference_jobs(fs::path(reference) / "frames");
        } else {
            if (calibration.empty()) {
                std::fprintf(stderr, "error: frames need --calibration (the sensor JSON they were taken with)\n");
                return 2;
            }
            for (const auto& f : frames) {
                jobs.push_back({f, calibration, seabed_hint, {}});
            }
        }
        features::FeatureCheck check;
        std::unique_ptr<extraction::SensorExtractor> extractor;
        fs::path configured_for;
        for (const Job& job : jobs) {
            if (!extractor || configured_for != job.calibration) {
                extractor = std::make_unique<extraction::SensorExtractor>(calibration::read_sensor_geometry(job.calibration));
                configured_for = job.calibration;
                const auto& both = extractor->setup().depth_range;
                const auto& range = extractor->setup().stripe_range;
                std::printf("\n%s: both stripes in the image from %.0f to %.0f mm, either from %.0f mm (the extraction's depth range: "
                            "%.0f-%.0f mm)\n",
                            job.calibration.c_str(), both.min_mm, both.max_mm, range.min_mm, range.min_mm, range.max_mm);
            }
            extractor->set_altitude_hint(job.seabed_hint_mm > 0.0 ? std::optional<double>(job.seabed_hint_mm) : std::nullopt);
            const io::GrayImage image = io::read_pgm(job.frame);
            std::printf("\n%s\n", job.frame.c_str());
            const auto start = std::chrono::steady_clock::now();
            const stripe::FrameResult& r = extractor->extract(image.view());
            const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
            print_result(r, ms);
            if (!job.ground_truth.empty()) {
                print_score(r, read_truth(job.ground_truth, image.width));
            }
            if (r.status == stripe::FrameStatus::FeaturesFound) {
                const auto verdict = check.check(r.boundary);
                std::printf("  eq. 7 against the previous frame: %s (du %.2f, dv %.2f px)\n", describe(verdict.verdict),
                            px(verdict.du_q8), px(verdict.dv_q8));
            } else {
                check.mark_missing();
            }
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
    return tools::finish_output(0, "slv-extract");
}
