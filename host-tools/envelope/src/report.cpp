#include "slv/envelope/report.hpp"

#include <algorithm>
#include <cstdarg>
#include <cstdio>

#include "slv/envelope/sweeps.hpp"

namespace slv::envelope {
namespace {

std::string format(const char* pattern, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* pattern, ...) {
    char buffer[512];
    va_list args;
    va_start(args, pattern);
    std::vsnprintf(buffer, sizeof buffer, pattern, args);
    va_end(args);
    return buffer;
}

struct ImageRow {
    const char* image;
    const ImageSummary* summary;
};

std::vector<ImageRow> image_rows(const SweepSummary& s) { return {{"clean", &s.clean}, {"noisy", &s.noisy}}; }

std::string percent(double fraction) { return format("%.1f %%", 100.0 * fraction); }

std::string found_cell(const SweepSummary& s, const ImageSummary& i) {
    if (s.expected == 0) return "-";
    return format("%d/%d %s", i.expected_found, s.expected, percent(s.found_rate(i)).c_str());
}

std::string boundary_cell(const ImageSummary& i) {
    if (i.boundary_points == 0) return "-";
    return format("%.2f / %.0f", i.boundary_abs_mean(), i.boundary_abs_max);
}

std::string within_cell(const ImageSummary& i) {
    return i.boundary_points == 0 ? "-" : percent(i.boundary_within_1_fraction());
}

std::string lateral_cell(const ImageSummary& i) {
    if (i.lateral_frames == 0) return "-";
    return format("%.2f / %.2f", i.lateral_abs_mean(), i.lateral_abs_max);
}

std::string rms_cell(const ImageSummary& i) {
    const evaluation::StripeScore c = i.centres();
    return c.found - c.far > 0 ? format("%.3f", c.rms()) : "-";
}

std::vector<SweepSummary> with_totals(const std::vector<SweepSummary>& summaries) {
    std::vector<SweepSummary> rows = summaries;
    for (const Mounting m : all_mountings()) {
        const SweepSummary t = total(summaries, m);
        if (t.frames > 0) rows.push_back(t);
    }
    return rows;
}

nlohmann::json image_json(const SweepSummary& s, const ImageSummary& i) {
    nlohmann::json lasers = nlohmann::json::array();
    for (const auto& l : i.lasers) {
        lasers.push_back({{"truth_columns", l.visible}, {"found", l.found}, {"far", l.far}, {"wrong_sheet", l.wrong_sheet},
                          {"rms_px", l.rms()}, {"worst_px", l.worst}});
    }
    const evaluation::StripeScore c = i.centres();
    return {{"features_found_expected", i.expected_found},
            {"features_found_rate", s.found_rate(i)},
            {"features_found_edge", i.edge_found},
            {"false_features", i.false_features},
            {"wrong_sheet_centres", i.wrong_sheet},
            {"centre_rms_px", c.rms()},
            {"columns_far", c.far},
            {"truth_columns", c.visible},
            {"truth_columns_found", c.found},
            {"lasers", lasers},
            {"boundary_points", i.boundary_points},
            {"boundary_abs_mean_columns", i.boundary_abs_mean()},
            {"boundary_abs_max_columns", i.boundary_abs_max},
            {"boundary_inward_mean_columns", i.boundary_inward_mean()},
            {"boundary_within_1_column", i.boundary_within_1_fraction()},
            {"lateral_frames", i.lateral_frames},
            {"lateral_effect_abs_mean_mm", i.lateral_abs_mean()},
            {"lateral_effect_abs_max_mm", i.lateral_abs_max},
            {"expected_statuses", i.expected_statuses},
            {"not_visible_statuses", i.not_visible_statuses}};
}

nlohmann::json image_score_json(const ImageScore& s) {
    nlohmann::json lasers = nlohmann::json::array();
    for (const auto& l : s.lasers) {
        lasers.push_back({{"truth_columns", l.visible}, {"found", l.found}, {"far", l.far}, {"wrong_sheet", l.wrong_sheet},
                          {"rms_px", l.rms()}});
    }
    nlohmann::json j = {{"status", stripe::describe(s.status)}, {"attribution", stripe::describe(s.attribution)}, {"lasers", lasers}};
    if (s.refusal != stripe::ReadingRefusal::None) j["refusal"] = stripe::describe(s.refusal);
    if (s.boundary) {
        j["boundary_error_columns"] = s.boundary->error_columns;
        if (s.boundary->lateral_effect_mm) j["lateral_effect_mm"] = *s.boundary->lateral_effect_mm;
    }
    return j;
}

}  // namespace

std::string text_table(const std::vector<SweepSummary>& summaries) {
    std::string out = format("%-16s %-10s %-5s %6s %12s %16s %5s %7s %7s %7s %7s %12s %7s %13s\n", "sweep", "mounting",
                             "image", "frames", "exp/edge/nv", "found on exp", "false", "wrong", "RMS px", ">2px", "cols",
                             "bnd mean/max", "<=1 col", "eq5 mean/max");
    for (const SweepSummary& s : with_totals(summaries)) {
        for (const ImageRow& row : image_rows(s)) {
            const bool first = row.summary == &s.clean;
            const std::string classes = first ? format("%d/%d/%d", s.expected, s.edge, s.not_visible) : "";
            out += format("%-16s %-10s %-5s %6s %12s %16s %5d %7d %7s %7d %7s %12s %7s %13s\n", first ? s.sweep.c_str() : "",
                          first ? describe(s.mounting) : "", row.image, first ? std::to_string(s.frames).c_str() : "",
                          classes.c_str(), found_cell(s, *row.summary).c_str(), row.summary->false_features,
                          row.summary->wrong_sheet, rms_cell(*row.summary).c_str(), row.summary->centres().far,
                          percent(row.summary->centres().found / std::max(1.0, static_cast<double>(row.summary->centres().visible))).c_str(),
                          boundary_cell(*row.summary).c_str(), within_cell(*row.summary).c_str(),
                          lateral_cell(*row.summary).c_str());
        }
    }
    return out;
}

std::string markdown_tables(const std::vector<SweepSummary>& summaries, const std::string& command) {
    std::string out = "Command: `" + command + "`\n";
    const std::string header =
        "| mounting | image | frames | expected / edge / not visible | features found (expected) | false features | "
        "wrong-sheet centres | centre RMS | columns > 2 px off | truth columns found | boundary error mean / max "
        "(columns) | boundary points within 1 column | eq. 5 lateral effect mean / max |\n"
        "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
    std::string current;
    for (const SweepSummary& s : with_totals(summaries)) {
        if (s.sweep != current) {
            current = s.sweep;
            const SweepDefinition* d = find_sweep(s.sweep);
            out += "\n#### " + s.sweep + (d ? std::string(": ") + d->description : std::string(": every sweep together")) + "\n\n" + header;
        }
        for (const ImageRow& row : image_rows(s)) {
            const bool first = row.summary == &s.clean;
            const ImageSummary& i = *row.summary;
            const std::string lateral = i.lateral_frames > 0 ? lateral_cell(i) + " mm" : "-";
            const std::string rms = rms_cell(i) == "-" ? "-" : rms_cell(i) + " px";
            const std::string classes = first ? format("%d / %d / %d", s.expected, s.edge, s.not_visible) : "";
            out += format("| %s | %s | %s | %s | %s | %d | %d | %s | %d | %s | %s | %s | %s |\n", first ? describe(s.mounting) : "",
                          row.image, first ? std::to_string(s.frames).c_str() : "",
                          classes.c_str(), found_cell(s, i).c_str(), i.false_features, i.wrong_sheet, rms.c_str(),
                          i.centres().far,
                          percent(i.centres().found / std::max(1.0, static_cast<double>(i.centres().visible))).c_str(),
                          boundary_cell(i).c_str(), within_cell(i).c_str(), lateral.c_str());
        }
    }
    return out;
}

std::string failure_statuses(const std::vector<SweepSummary>& summaries) {
    std::string out;
    for (const SweepSummary& s : summaries) {
        for (const ImageRow& row : image_rows(s)) {
            std::string line;
            for (const auto& [status, count] : row.summary->expected_statuses) {
                if (status == stripe::describe(stripe::FrameStatus::FeaturesFound)) continue;
                line += format("%s%d x %s", line.empty() ? "" : ", ", count, status.c_str());
            }
            if (!line.empty()) out += format("  %s %s %s: %s\n", s.sweep.c_str(), describe(s.mounting), row.image, line.c_str());
        }
    }
    return out;
}

nlohmann::json summary_json(const SweepSummary& s) {
    return {{"sweep", s.sweep},        {"mounting", describe(s.mounting)}, {"frames", s.frames},
            {"expected", s.expected},  {"edge", s.edge},                   {"not_visible", s.not_visible},
            {"clean", image_json(s, s.clean)}, {"noisy", image_json(s, s.noisy)}};
}

nlohmann::json record_json(const FrameRecord& r) {
    nlohmann::json lasers = nlohmann::json::array();
    for (const LaserTruth& t : r.truth.lasers) {
        lasers.push_back({{"pipe_columns", t.pipe_columns}, {"pipe_runs", t.pipe_runs}, {"first_column", t.first_column},
                          {"last_column", t.last_column}, {"first_row", t.first_row}, {"last_row", t.last_row}});
    }
    return {{"sweep", r.sweep},
            {"mounting", describe(r.mounting)},
            {"index", r.index},
            {"parameters", parameters_json(r.parameters)},
            {"truth", {{"class", describe(r.truth.truth_class)}, {"lasers", lasers}}},
            {"failures", frame_failures(r)},
            {"saturated_pixels", r.saturated_pixels},
            {"dvl_hint_mm", r.dvl_hint_mm},
            {"clean", image_score_json(r.clean)},
            {"noisy", image_score_json(r.noisy)}};
}

nlohmann::json report_json(const std::vector<SweepSummary>& summaries, const std::vector<FrameRecord>& records,
                           const std::string& command) {
    nlohmann::json j = {{"command", command}, {"summaries", nlohmann::json::array()}, {"frames", nlohmann::json::array()}};
    for (const SweepSummary& s : with_totals(summaries)) j["summaries"].push_back(summary_json(s));
    for (const FrameRecord& r : records) j["frames"].push_back(record_json(r));
    return j;
}

}  // namespace slv::envelope
