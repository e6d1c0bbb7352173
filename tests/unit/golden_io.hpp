#pragma once
// Golden vectors: a frame (binary PGM) and a text file holding the extraction settings and the
// expected result, shared by the host and the Cortex-M7 builds (the target reads the files through
// semihosting). C stdio only, so the same code runs on both.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "slv/stripe/extractor.hpp"

namespace slv::test::golden {

struct Frame {
    std::uint16_t width = 0;
    std::uint16_t height = 0;
    std::vector<std::uint8_t> pixels;
    [[nodiscard]] image::ImageView view() const { return image::ImageView{pixels.data(), width, height, width}; }
};

// Reads a binary PGM (P5, maxval 255, no comments: the golden files are written that way).
inline bool read_pgm(const std::string& path, Frame& frame) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (f == nullptr) {
        return false;
    }
    unsigned width = 0;
    unsigned height = 0;
    unsigned maxval = 0;
    const bool header = std::fscanf(f, "P5 %u %u %u", &width, &height, &maxval) == 3 && std::fgetc(f) != EOF;
    bool ok = header && maxval == 255 && width > 0 && height > 0 && width <= 1280 && height <= 1024;
    if (ok) {
        frame.width = static_cast<std::uint16_t>(width);
        frame.height = static_cast<std::uint16_t>(height);
        frame.pixels.assign(std::size_t{width} * height, 0);
        std::setvbuf(f, nullptr, _IONBF, 0);  // one semihosting read for the whole frame on the target
        ok = std::fread(frame.pixels.data(), 1, frame.pixels.size(), f) == frame.pixels.size();
    }
    std::fclose(f);
    return ok;
}

inline bool read_text(const std::string& path, std::string& text) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (f == nullptr) {
        return false;
    }
    text.clear();
    char buffer[4096];
    std::size_t n = 0;
    while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) {
        text.append(buffer, n);
    }
    std::fclose(f);
    return true;
}

inline void append(std::string& out, const char* format, long a = 0, long b = 0, long c = 0, long d = 0) {
    char line[160];
    std::snprintf(line, sizeof line, format, a, b, c, d);
    out += line;
}

// Every setting, one "setting <name> <value>" line each, in a fixed order.
#define SLV_GOLDEN_SETTINGS(X)                                                                      \
    X(image_width) X(image_height) X(roi_half_width) X(diff_half_width) X(region_half_width)        \
    X(min_peak_separation) X(min_peak_excess) X(min_depth_mm) X(max_depth_mm) X(max_seabed_step_mm)  \
    X(max_pipe_height_mm) X(ambiguity_ratio_q8) X(min_pipe_bulge_q8) X(hint_tolerance_mm) X(hint_tolerance_permille)        \
    X(hint_max_age_frames)                                                                          \
    X(min_contrast) X(otsu_row_step) X(low_threshold_q8)                                           \
    X(min_blob_area) X(max_stripe_thickness) X(centre_fringe) X(piece_jump) X(max_column_gap)        \
    X(min_pipe_columns) X(seabed_tolerance_mm) X(min_pipe_height_mm)
inline constexpr int kGoldenSettingCount = 27;

inline std::string format_settings(const stripe::ExtractionSettings& s) {
    std::string out;
#define SLV_FORMAT_SETTING(name) append(out, "setting " #name " %ld\n", static_cast<long>(s.name));
    SLV_GOLDEN_SETTINGS(SLV_FORMAT_SETTING)
#undef SLV_FORMAT_SETTING
    return out;
}

// Parses the lines written by format_settings (other lines are ignored). False if one is missing.
inline bool parse_settings(const std::string& text, stripe::ExtractionSettings& s) {
    int found = 0;
    std::size_t start = 0;
    while (start < text.size()) {
        std::size_t end = text.find('\n', start);
        end = end == std::string::npos ? text.size() : end;
        const std::string line = text.substr(start, end - start);
        start = end + 1;
        char name[64];
        long value = 0;
        if (std::sscanf(line.c_str(), "setting %63s %ld", name, &value) == 2) {
#define SLV_PARSE_SETTING(field)                                 \
    if (std::strcmp(name, #field) == 0) {                        \
        s.field = static_cast<decltype(s.field)>(value);         \
        ++found;                                                 \
    }
            SLV_GOLDEN_SETTINGS(SLV_PARSE_SETTING)
#undef SLV_PARSE_SETTING
        }
    }
    return found == kGoldenSettingCount;
}

// The names of the two sheet-table files after "tables " (golden-folder file names).
// The frame a golden case names ("frame golden:X" in the golden folder, "frame reference:X" in
// the reference folder); empty if the case names none.
inline std::string frame_path(const std::string& expected, const std::string& golden_dir, const std::string& reference_dir) {
    const std::size_t frame_at = expected.find("\nframe ");
    if (frame_at == std::string::npos) return {};
    const std::string ref = expected.substr(frame_at + 7, expected.find('\n', frame_at + 1) - frame_at - 7);
    if (ref.rfind("golden:", 0) == 0) return golden_dir + "/" + ref.substr(7);
    if (ref.rfind("reference:", 0) == 0) return reference_dir + "/" + ref.substr(10);
    return {};
}

inline bool parse_tables(const std::string& text, std::string& laser1, std::string& laser2) {
    const std::size_t at = text.find("\ntables ");
    if (at == std::string::npos) {
        return false;
    }
    char a[128];
    char b[128];
    if (std::sscanf(text.c_str() + at + 1, "tables %127s %127s", a, b) != 2) {
        return false;
    }
    laser1 = a;
    laser2 = b;
    return true;
}

// Reads a stored compact sheet table (the device's format) and checks it.
inline bool read_table(const std::string& path, triangulation::CompactSheetTable& table) {
    std::string bytes;
    if (!read_text(path, bytes)) {
        return false;
    }
    return triangulation::load_table(reinterpret_cast<const std::uint8_t*>(bytes.data()), static_cast<unsigned>(bytes.size()),
                                     table) == triangulation::CompactTableProblem::None;
}

// The result as text: frame summary, each stripe's summary and every valid column.
inline std::string format_result(const stripe::FrameResult& r, std::uint16_t width) {
    std::string out = "result\n";
    append(out, "status %ld\n", static_cast<long>(r.status));
    append(out, "eq2 max_row %ld roi %ld %ld\n", r.max_sum_row, r.roi_top, r.roi_bottom);
    out += "peaks";
    for (std::uint8_t i = 0; i < r.peak_count; ++i) {
        append(out, " %ld", r.peak_rows[i]);
    }
    out += "\n";
    append(out, "attribution %ld unattributed %ld contested %ld\n", static_cast<long>(r.attribution), r.unattributed_peaks,
           r.contested_peaks);
    const features::ImagePointQ8 points[5] = {r.boundary.p1l, r.boundary.p1r, r.boundary.p2l, r.boundary.p2r, r.centroid};
    for (const auto& p : points) {
        append(out, "point %ld %ld\n", p.u_q8, p.v_q8);
    }
    for (long laser = 0; laser < 2; ++laser) {
        const stripe::StripeProfile& s = r.stripes[static_cast<std::size_t>(laser)];
        append(out, "stripe %ld status %ld pipe_peak %ld %ld\n", laser, static_cast<long>(s.status), s.has_pipe_peak ? 1L : 0L,
               s.pipe_peak_row);
        append(out, "  seabed_peak %ld region %ld %ld\n", s.seabed_peak_row, s.region_top, s.region_bottom);
        append(out, "  threshold %ld background %ld blobs %ld removed %ld\n", s.threshold, s.background, s.blobs_kept,
               s.blobs_removed);
        append(out, "  valid %ld pipe %ld %ld\n", s.valid_columns, s.pipe.first_column, s.pipe.last_column);
        append(out, "  dropped off_sheet %ld behind_seabed %ld seabed_depth %ld\n", s.columns_off_sheet, s.pieces_behind_seabed,
               s.seabed_peak_depth_mm);
        for (std::uint16_t u = 0; u < width; ++u) {
            if (s.column_class[u] != stripe::ColumnClass::None) {
                append(out, "c %ld %ld %ld %ld\n", u, static_cast<long>(s.column_class[u]), s.centre_v_q8[u], s.peak[u]);
            }
        }
    }
    return out;
}

}  // namespace slv::test::golden
