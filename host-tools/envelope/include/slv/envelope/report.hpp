#pragma once
// The run's numbers for people and for programs: a text table per run, Markdown tables per sweep
// (for docs/accuracy.md), and JSON with the summaries and every frame's record.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "slv/envelope/summary.hpp"

namespace slv::envelope {

// One row per sweep, mounting and image (clean, noisy), the totals per mounting last.
[[nodiscard]] std::string text_table(const std::vector<SweepSummary>& summaries);
// A table per sweep (its description above it), rows per mounting and image, then the totals.
[[nodiscard]] std::string markdown_tables(const std::vector<SweepSummary>& summaries, const std::string& command);
// The statuses of the expected frames that found no features, per sweep and mounting (text).
[[nodiscard]] std::string failure_statuses(const std::vector<SweepSummary>& summaries);

[[nodiscard]] nlohmann::json summary_json(const SweepSummary& summary);
[[nodiscard]] nlohmann::json record_json(const FrameRecord& record);
[[nodiscard]] nlohmann::json report_json(const std::vector<SweepSummary>& summaries, const std::vector<FrameRecord>& records,
                                         const std::string& command);

}  // namespace slv::envelope
