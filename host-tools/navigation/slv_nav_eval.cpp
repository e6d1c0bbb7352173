// slv-nav-eval: both pose estimators (the DVL's dead reckoning interpolated, and the fused
// IMU + DVL estimator) on a recording, compared with the simulator's ground truth at every frame
// time: position error at the end and its maximum, as metres and as a percentage of the distance
// travelled, and the heading error (docs/navigation.md).
//
//   slv-sim --preset long-pipeline --no-render -o /tmp/long
//   slv-nav-eval /tmp/long
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

#include <CLI/CLI.hpp>

#include "slv/evaluation/pose_drift.hpp"
#include "slv/navigation/pose/pose_estimation.hpp"
#include "slv/tools/cli_checks.hpp"
#include "slv/tools/output_file.hpp"

namespace {

using slv::navigation::PoseEstimator;

std::filesystem::path with_extension(std::string base, const char* extension) {
    for (const char* known : {".slvrec", ".slvgt"}) {
        const std::string k = known;
        if (base.size() > k.size() && base.compare(base.size() - k.size(), k.size(), k) == 0) base.resize(base.size() - k.size());
    }
    return base + extension;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Pose estimators (DVL dead reckoning, fused IMU + DVL) against a simulated recording's truth."};
    std::string base;
    bool verbose = false;
    app.add_option("recording", base, "recording path (with or without .slvrec); its .slvgt sidecar beside it")->required();
    app.add_flag("-v,--verbose", verbose, "print what the readers and estimators rejected");
    CLI11_PARSE(app, argc, argv);
    try {
        const std::filesystem::path recording = with_extension(base, ".slvrec");
        const std::filesystem::path sidecar = with_extension(base, ".slvgt");
        // The positional names either file: say which one is missing, and where it was looked for.
        for (const auto& [path, what] : {std::pair{recording, "recording"}, std::pair{sidecar, "ground-truth sidecar"}}) {
            const std::string problem = slv::tools::check_input_file(path.string());
            if (!problem.empty()) throw std::runtime_error("the " + std::string(what) + " of " + base + ": " + problem);
        }
        const std::vector<slv::evaluation::TruthPose> truth = slv::evaluation::read_truth_poses(sidecar);
        if (truth.empty()) {
            throw std::runtime_error(sidecar.string() +
                                     " holds no true pose: check it is the .slvgt sidecar slv-sim wrote with the recording");
        }

        slv::navigation::NavigationReadReport read;
        const slv::navigation::NavigationInput input = slv::navigation::read_navigation_input(recording, &read);
        std::printf("%s: %s\n", recording.string().c_str(), read.describe().c_str());
        if (verbose) {
            for (const auto& r : read.first_rejections) {
                std::printf("  rejected line at %lld us: %s: %s\n", static_cast<long long>(r.receive_time_us),
                            slv::navigation::dvl::to_string(r.kind), r.reason.c_str());
            }
        }
        struct Estimate {
            PoseEstimator kind;
            std::unique_ptr<slv::navigation::PoseTrack> track;
        };
        std::vector<Estimate> estimates;
        for (PoseEstimator kind : {PoseEstimator::DeadReckoning, PoseEstimator::Fused}) {
            slv::navigation::PoseEstimationReport report;
            estimates.push_back({kind, slv::navigation::build_pose_track(input, kind, {}, &report)});
            std::printf("%s\n", estimates.back().track->describe().c_str());
            if (kind == PoseEstimator::DeadReckoning) std::printf("%s\n", report.clock.describe().c_str());
        }
        // One anchor for both: the first frame time both estimators cover.
        std::int64_t anchor = 0;
        bool found = false;
        for (const auto& t : truth) {
            bool all = true;
            for (const auto& e : estimates) all = all && e.track->local_from_vehicle(t.time_us).has_value();
            if (all) {
                anchor = t.time_us;
                found = true;
                break;
            }
        }
        if (!found) throw std::runtime_error("no frame time is covered by both estimators");
        std::printf("anchor: frame at %.3f s after the first frame (truth position and heading), %zu truth frames\n",
                    static_cast<double>(anchor - truth.front().time_us) * 1e-6, truth.size());
        std::printf("%-15s %6s %5s %7s %8s %6s %8s %6s %7s %8s %8s %8s | %8s %8s %8s %8s\n", "estimator", "frames",
                    "refus", "dist_m", "end_m", "end_%D", "max_m", "max_%D", "rms_m", "end_hdg", "max_hdg", "max_tilt",
                    "rpe_mm", "rpe_max", "rpe_deg", "rpe_max");
        for (auto& e : estimates) {
            const auto d = slv::evaluation::evaluate_pose_drift(*e.track, truth, anchor, slv::navigation::enu_from_ned());
            if (!d) {
                std::printf("%-16s no pose at the anchor\n", slv::navigation::to_string(e.kind));
                continue;
            }
            std::printf("%-15s %6zu %5zu %7.2f %8.3f %6.2f %8.3f %6.2f %7.3f %8.3f %8.3f %8.3f | %8.2f %8.2f %8.4f %8.4f\n",
                        slv::navigation::to_string(e.kind), d->compared, d->refused, d->distance_m, d->end_error_m,
                        d->end_percent(), d->max_error_m, d->max_percent(), d->rms_error_m, d->end_heading_error_deg,
                        d->max_heading_error_deg, d->max_tilt_error_deg, d->relative_translation_rms_mm,
                        d->relative_translation_max_mm, d->relative_rotation_rms_deg, d->relative_rotation_max_deg);
        }
        std::printf("columns: position error (m, %% of the distance travelled since the anchor) at the end, max, RMS; "
                    "heading error (deg) at the end, max |.|; max tilt error (deg); relative pose error over 1 s "
                    "(translation mm RMS / max, rotation deg RMS / max)\n");
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
    return slv::tools::finish_output(0, "slv-nav-eval");
}
