#include "slv/envelope/summary.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace slv::envelope {
namespace {

void add_reasons(const char* image, const ImageScore& s, TruthClass truth_class, std::vector<std::string>& out) {
    const std::string prefix = std::string(image) + ": ";
    if (truth_class == TruthClass::Expected && !s.features_found()) out.push_back(prefix + "no features (" + stripe::describe(s.status) + ")");
    if (truth_class == TruthClass::NotVisible && s.features_found()) out.push_back(prefix + "false features");
    if (s.wrong_sheet() > 0) out.push_back(prefix + "wrong sheet " + std::to_string(s.wrong_sheet()));
    if (s.boundary) {
        double worst = 0.0;
        for (const double e : s.boundary->error_columns) worst = std::max(worst, std::abs(e));
        if (worst > 1.0) out.push_back(prefix + "boundary " + std::to_string(static_cast<int>(std::lround(worst))) + " columns off");
    }
}

void merge(std::map<std::string, int>& into, const std::map<std::string, int>& from) {
    for (const auto& [k, v] : from) into[k] += v;
}

void merge(ImageSummary& into, const ImageSummary& from) {
    into.expected_found += from.expected_found;
    into.edge_found += from.edge_found;
    into.false_features += from.false_features;
    into.wrong_sheet += from.wrong_sheet;
    for (std::size_t l = 0; l < 2; ++l) into.lasers[l].add(from.lasers[l]);
    into.boundary_points += from.boundary_points;
    into.boundary_within_1 += from.boundary_within_1;
    into.boundary_abs_sum += from.boundary_abs_sum;
    into.boundary_abs_max = std::max(into.boundary_abs_max, from.boundary_abs_max);
    into.boundary_inward_sum += from.boundary_inward_sum;
    into.lateral_frames += from.lateral_frames;
    into.lateral_abs_sum += from.lateral_abs_sum;
    into.lateral_abs_max = std::max(into.lateral_abs_max, from.lateral_abs_max);
    merge(into.expected_statuses, from.expected_statuses);
    merge(into.not_visible_statuses, from.not_visible_statuses);
}

}  // namespace

std::string frame_failures(const FrameRecord& record) {
    std::vector<std::string> reasons;
    add_reasons("clean", record.clean, record.truth.truth_class, reasons);
    add_reasons("noisy", record.noisy, record.truth.truth_class, reasons);
    std::string text;
    for (const auto& r : reasons) text += (text.empty() ? "" : ", ") + r;
    return text;
}

bool breaks_frame_bounds(const FrameRecord& record) { return !frame_failures(record).empty(); }

void ImageSummary::add(const ImageScore& score, TruthClass truth_class) {
    const bool found = score.features_found();
    switch (truth_class) {
        case TruthClass::Expected:
            expected_found += found ? 1 : 0;
            ++expected_statuses[stripe::describe(score.status)];
            break;
        case TruthClass::Edge: edge_found += found ? 1 : 0; break;
        case TruthClass::NotVisible:
            false_features += found ? 1 : 0;
            ++not_visible_statuses[stripe::describe(score.status)];
            break;
    }
    wrong_sheet += score.wrong_sheet();
    for (std::size_t l = 0; l < 2; ++l) lasers[l].add(score.lasers[l]);
    if (score.boundary) {
        for (std::size_t i = 0; i < 4; ++i) {
            const double e = std::abs(score.boundary->error_columns[i]);
            ++boundary_points;
            boundary_within_1 += e <= 1.0 ? 1 : 0;
            boundary_abs_sum += e;
            boundary_abs_max = std::max(boundary_abs_max, e);
            boundary_inward_sum += score.boundary->inward_columns(i);
        }
        if (score.boundary->lateral_effect_mm) {
            const double d = std::abs(*score.boundary->lateral_effect_mm);
            ++lateral_frames;
            lateral_abs_sum += d;
            lateral_abs_max = std::max(lateral_abs_max, d);
        }
    }
}

evaluation::StripeScore ImageSummary::centres() const {
    evaluation::StripeScore s = lasers[0];
    s.add(lasers[1]);
    return s;
}

double ImageSummary::boundary_abs_mean() const { return boundary_points > 0 ? boundary_abs_sum / boundary_points : 0.0; }
double ImageSummary::boundary_inward_mean() const { return boundary_points > 0 ? boundary_inward_sum / boundary_points : 0.0; }
double ImageSummary::boundary_within_1_fraction() const {
    return boundary_points > 0 ? static_cast<double>(boundary_within_1) / boundary_points : 1.0;
}
double ImageSummary::lateral_abs_mean() const { return lateral_frames > 0 ? lateral_abs_sum / lateral_frames : 0.0; }

void SweepSummary::add(const FrameRecord& r) {
    ++frames;
    const TruthClass c = r.truth.truth_class;
    expected += c == TruthClass::Expected ? 1 : 0;
    edge += c == TruthClass::Edge ? 1 : 0;
    not_visible += c == TruthClass::NotVisible ? 1 : 0;
    clean.add(r.clean, c);
    noisy.add(r.noisy, c);
}

double SweepSummary::found_rate(const ImageSummary& image) const {
    return expected > 0 ? static_cast<double>(image.expected_found) / expected : 1.0;
}

std::vector<SweepSummary> summarise(const std::vector<FrameRecord>& records) {
    std::vector<SweepSummary> out;
    for (const FrameRecord& r : records) {
        auto it = std::find_if(out.begin(), out.end(), [&](const SweepSummary& s) { return s.sweep == r.sweep && s.mounting == r.mounting; });
        if (it == out.end()) {
            out.push_back({});
            it = out.end() - 1;
            it->sweep = r.sweep;
            it->mounting = r.mounting;
        }
        it->add(r);
    }
    return out;
}

SweepSummary total(const std::vector<SweepSummary>& summaries, Mounting mounting) {
    SweepSummary t;
    t.sweep = "all";
    t.mounting = mounting;
    for (const SweepSummary& s : summaries) {
        if (s.mounting != mounting) continue;
        t.frames += s.frames;
        t.expected += s.expected;
        t.edge += s.edge;
        t.not_visible += s.not_visible;
        merge(t.clean, s.clean);
        merge(t.noisy, s.noisy);
    }
    return t;
}

}  // namespace slv::envelope
