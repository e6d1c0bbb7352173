// slv-envelope: the sensor's operating envelope as simulator sweeps (docs/accuracy.md): every case
// rendered, its clean and noisy images run through the sensor's extraction, scored against the
// simulator's truth; a table per sweep and mounting. Exit 0 when it ran: the numbers are the output.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "slv/envelope/frame_files.hpp"
#include "slv/envelope/report.hpp"
#include "slv/envelope/runner.hpp"
#include "slv/envelope/sweeps.hpp"
#include "slv/tools/cli_checks.hpp"
#include "slv/tools/output_file.hpp"
#include "slv/tools/progress_bar.hpp"

using namespace slv::envelope;

namespace {

std::string command_line(int argc, char** argv) {
    std::string text;
    for (int i = 0; i < argc; ++i) text += (i ? " " : "") + std::string(argv[i]);
    return text;
}

std::string sweep_names() {
    std::string names;
    for (const auto& d : sweep_definitions()) names += (names.empty() ? "" : ", ") + std::string(d.name);
    return names;
}

void print_failing_frames(const std::vector<FrameRecord>& records, int limit) {
    int shown = 0;
    for (const FrameRecord& r : records) {
        if (shown >= limit) break;
        const std::string why = frame_failures(r);
        if (why.empty()) continue;
        ++shown;
        const CaseParameters& p = r.parameters;
        std::printf("  %s %s #%d (%s): altitude %.0f, clearance %.0f, D %.0f, top %.0f, yaw %.1f, lateral %.0f, roll %.1f, "
                    "pitch %.1f, slope %.1f, bend %.1f at %.0f: %s\n",
                    r.sweep.c_str(), describe(r.mounting), r.index, describe(r.truth.truth_class), p.altitude_mm,
                    p.clearance_mm, p.diameter_mm, p.top_mm, p.yaw_deg, p.lateral_mm, p.roll_deg, p.pitch_deg, p.slope_deg,
                    p.bend_angle_deg, p.bend_position_mm, why.c_str());
    }
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Sweeps the sensor's operating envelope in the simulator and scores the stripe extraction against "
                 "the truth (docs/accuracy.md)."};
    std::vector<std::string> sweeps;
    std::string mounting = "both";
    SweepOptions sweep_options;
    RunOptions run_options;
    run_options.threads = static_cast<int>(std::max(1u, std::min(2u, std::thread::hardware_concurrency())));
    std::string json_path;
    std::string markdown_path;
    std::string frames_dir;
    int list_failures = 10;
    int frames_limit = 5;
    bool list = false;
    app.add_option("--sweep", sweeps, "a sweep to run (repeatable; default: all of them; --list shows them)");
    app.add_option("--mounting", mounting, "parallel, converging or both")
        ->check(CLI::IsMember({"parallel", "converging", "both"}));
    app.add_option("--scale", sweep_options.scale, "frames per sweep times this (1: a few minutes in all)")
        ->check(slv::tools::finite_in(0.01, 100.0));
    app.add_option("--frames-per-sweep", sweep_options.frames_per_sweep, "exactly this many frames per sweep and mounting")
        ->check(CLI::Range(1, 100000));
    app.add_option("--seed", sweep_options.seed, "seed of the drawn parameters and the images: the same seed, the same numbers");
    app.add_option("--threads", run_options.threads, "render threads (the results do not depend on it)")->check(CLI::Range(1, 64));
    app.add_option("--json", json_path, "write the summaries and every frame's record as JSON")->check(slv::tools::output_file());
    app.add_option("--markdown", markdown_path, "write a Markdown table per sweep (for docs/accuracy.md)")
        ->check(slv::tools::output_file());
    app.add_option("--frames-dir", frames_dir, "save failing frames there: noisy and clean PGM, truth and parameters JSON");
    app.add_option("--frames-limit", frames_limit, "with --frames-dir: the first this many failing frames of each sweep and "
                                                   "mounting (0: all; about 2.7 MB a frame)")
        ->check(CLI::NonNegativeNumber);
    app.add_option("--list-failures", list_failures, "print up to this many failing frames with their parameters")
        ->check(CLI::NonNegativeNumber);
    app.add_flag("--dvl-hint", run_options.dvl_hint,
                 "give the extraction the DVL's altitude as a hint (modelled: the true camera-to-seabed distance with a "
                 "DVL's 2 % scale and 10 mm offset errors)");
    app.add_flag("--list", list, "list the sweeps and exit");
    CLI11_PARSE(app, argc, argv);
    if (list) {
        for (const auto& d : sweep_definitions()) {
            std::printf("%-16s %3d frames  %s\n", d.name, d.frames, d.description);
        }
        return 0;
    }
    std::vector<const SweepDefinition*> chosen;
    for (const std::string& name : sweeps) {
        const SweepDefinition* d = find_sweep(name);
        if (!d) {
            std::fprintf(stderr, "error: no sweep called '%s'; the sweeps are: %s\n", name.c_str(), sweep_names().c_str());
            return 2;
        }
        chosen.push_back(d);
    }
    if (chosen.empty())
        for (const auto& d : sweep_definitions()) chosen.push_back(&d);
    std::vector<Mounting> mountings = all_mountings();
    if (mounting != "both") mountings = {*parse_mounting(mounting)};

    const std::string command = command_line(argc, argv);
    try {
        std::vector<Sweep> run;
        for (const SweepDefinition* d : chosen)
            for (const Mounting m : mountings) run.push_back(build_sweep(*d, m, sweep_options));
        std::size_t total = 0;
        for (const auto& s : run) total += s.cases.size();
        slv::tools::ProgressBar bar("envelope", total);
        run_options.progress = [&](std::size_t done, std::size_t) { bar.update(done); };
        const std::vector<FrameRecord> records = run_sweeps(run, run_options);
        bar.finish();
        if (!frames_dir.empty()) {
            slv::tools::ProgressBar saving("saving failing frames", 1);
            const std::size_t saved = save_failing_frames(frames_dir, run, records, frames_limit, [&](std::size_t done, std::size_t all) {
                if (done == 0) saving = slv::tools::ProgressBar("saving failing frames", all);
                saving.update(done);
            });
            saving.finish();
            std::fprintf(stderr, "%zu failing frames saved in %s\n", saved, frames_dir.c_str());
        }
        const std::vector<SweepSummary> summaries = summarise(records);
        std::printf("%s\n", text_table(summaries).c_str());
        const std::string statuses = failure_statuses(summaries);
        if (!statuses.empty()) std::printf("expected frames without features, by status:\n%s\n", statuses.c_str());
        if (list_failures > 0) {
            std::printf("failing frames (first %d):\n", list_failures);
            print_failing_frames(records, list_failures);
        }
        if (!json_path.empty()) slv::tools::write_text_file(json_path, report_json(summaries, records, command).dump(1) + "\n");
        if (!markdown_path.empty()) slv::tools::write_text_file(markdown_path, markdown_tables(summaries, command));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
    return slv::tools::finish_output(0, "slv-envelope");
}
