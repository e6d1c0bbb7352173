// The tools run as a user runs them: bad options, files of the wrong kind, malformed sidecars and
// outputs that cannot be written. Each must exit non-zero with a line naming the option or the
// file; a measure that could not be computed is reported as missing (slv-evaluate exits 3).
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "slv/calibration/calibration_file.hpp"
#include "slv/pointcloud/cloud_writer.hpp"
#include "slv/recording/recording_reader.hpp"
#include "slv/recording/recording_writer.hpp"
#include "temp_dir.hpp"

namespace fs = std::filesystem;
using Catch::Contains;

namespace {

struct Run {
    int status = -1;
    std::string output;  // stdout and stderr
};

std::string quoted(const fs::path& p) {
    std::string text(1, '\'');  // built in steps: GCC 12 warns (-Wrestrict) on "'" + string
    text += p.string();
    text += '\'';
    return text;
}

// `redirect`: where stdout goes; stderr always comes back in `output`.
Run run(const std::string& command, const std::string& redirect = "2>&1") {
    Run r;
    std::FILE* pipe = ::popen((command + " " + redirect).c_str(), "r");
    REQUIRE(pipe != nullptr);
    char buffer[4096];
    std::size_t n = 0;
    while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) r.output.append(buffer, n);
    const int raw = ::pclose(pipe);
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
    UNSCOPED_INFO(command << "\n" << r.output);
    return r;
}

// A short rendered survey (straight pipe, 3 frames), made once for every test here.
const slv::test::TempDir& work() {
    static const slv::test::TempDir dir("slv_cli_tools");
    return dir;
}

const fs::path& survey() {
    static const fs::path base = [] {
        const fs::path b = work() / "survey";
        const Run r = run(std::string(SLV_SIM_TOOL) + " --preset straight-pipe --max-frames 3 -o " + quoted(b));
        INFO(r.output);
        REQUIRE(r.status == 0);
        return b;
    }();
    return base;
}

fs::path with(const fs::path& base, const char* extension) { return fs::path(base.string() + extension); }

// A copy of the survey whose sidecar's truth has been changed by `edit`; returns the .slvrec.
fs::path survey_with_edited_truth(const std::string& name, const std::function<void(nlohmann::json&)>& edit) {
    const fs::path base = work() / name;
    fs::copy_file(with(survey(), ".slvrec"), with(base, ".slvrec"), fs::copy_options::overwrite_existing);
    const auto original = slv::recording::read_all_records(with(survey(), ".slvgt"));
    slv::recording::RecordingWriter out(with(base, ".slvgt"), slv::recording::FileKind::GroundTruth);
    for (const auto& record : original.records) {
        if (record.is(slv::recording::RecordType::Metadata)) {
            out.write_metadata(record.timestamp_us, slv::recording::decode_metadata(record));
        } else if (record.is(slv::recording::RecordType::GroundTruth)) {
            auto g = slv::recording::decode_ground_truth(record);
            edit(g.truth);
            out.write_ground_truth(g.timestamp_us, g.frame_index, g.truth);
        }
    }
    out.finish();
    return with(base, ".slvrec");
}

const std::string extract = SLV_EXTRACT_TOOL;
const std::string cloud = SLV_CLOUD_TOOL;
const std::string evaluate = SLV_EVALUATE_TOOL;

}  // namespace

TEST_CASE("slv-extract replays a good recording and scores it", "[cli][extract]") {
    const Run r = run(extract + " -r " + quoted(with(survey(), ".slvrec")));
    CHECK(r.status == 0);
    CHECK_THAT(r.output, Contains("3 frames") && Contains("against the ground truth"));
}

TEST_CASE("the tools exit non-zero when their standard output cannot be written", "[cli][stdout]") {
    const std::string to_full_disk = "2>&1 >/dev/full";
    const Run r = run(extract + " -r " + quoted(with(survey(), ".slvrec")), to_full_disk);
    CHECK(r.status == 1);
    CHECK_THAT(r.output, Contains("slv-extract: cannot write the standard output: No space left on device"));
    const Run sim = run(std::string(SLV_SIM_TOOL) + " --no-render --max-frames 1 -o " + quoted(work() / "stdout"), to_full_disk);
    CHECK(sim.status == 1);
    CHECK_THAT(sim.output, Contains("slv-sim: cannot write the standard output: No space left on device"));
}

TEST_CASE("slv-extract refuses a sidecar whose point arrays are malformed, naming the file and the field", "[cli][extract]") {
    SECTION("u longer than laser") {
        const fs::path rec = survey_with_edited_truth("longer_u", [](nlohmann::json& t) { t["points"]["u"].push_back(10.0); });
        const Run r = run(extract + " -r " + quoted(rec));
        CHECK(r.status == 1);
        CHECK_THAT(r.output, Contains("longer_u.slvgt") && Contains("points.u has") && Contains("entries, points.laser"));
    }
    SECTION("a key missing") {
        const fs::path rec = survey_with_edited_truth("no_laser", [](nlohmann::json& t) { t["points"].erase("laser"); });
        const Run r = run(extract + " -r " + quoted(rec));
        CHECK(r.status == 1);
        CHECK_THAT(r.output, Contains("no_laser.slvgt") && Contains("points.laser is missing"));
    }
    SECTION("no points object") {
        const fs::path rec = survey_with_edited_truth("no_points", [](nlohmann::json& t) { t.erase("points"); });
        const Run r = run(extract + " -r " + quoted(rec));
        CHECK(r.status == 1);
        CHECK_THAT(r.output, Contains("no_points.slvgt") && Contains("no \"points\""));
    }
    SECTION("a value that is not a finite number (JSON writes NaN as null)") {
        const fs::path rec = survey_with_edited_truth("null_v", [](nlohmann::json& t) { t["points"]["v"][0] = nullptr; });
        const Run r = run(extract + " -r " + quoted(rec));
        CHECK(r.status == 1);
        CHECK_THAT(r.output, Contains("null_v.slvgt") && Contains("points.v[0] is null, not a finite number"));
    }
    SECTION("a laser number other than 1 or 2") {
        const fs::path rec = survey_with_edited_truth("laser_3", [](nlohmann::json& t) { t["points"]["laser"][0] = 3; });
        const Run r = run(extract + " -r " + quoted(rec));
        CHECK(r.status == 1);
        CHECK_THAT(r.output, Contains("laser_3.slvgt") && Contains("points.laser[0] is 3, not 1 or 2"));
    }
}

TEST_CASE("slv-extract refuses files of the wrong kind and bad options", "[cli][extract]") {
    const fs::path calibration = work() / "calibration.json";
    slv::calibration::write_calibration(calibration, slv::calibration::default_calibration());
    const Run as_recording = run(extract + " -r " + quoted(calibration));
    CHECK(as_recording.status == 1);
    CHECK_THAT(as_recording.output, Contains("calibration.json is not an SLV recording"));

    // A recording in which nothing could be read (here: empty) is an error too, not 0 frames.
    const fs::path empty_recording = work() / "empty.slvrec";
    { std::ofstream touch(empty_recording); }
    const Run empty = run(extract + " -r " + quoted(empty_recording));
    CHECK(empty.status == 1);
    CHECK_THAT(empty.output, Contains("empty.slvrec: no frame could be read"));

    const Run sidecar = run(extract + " -r " + quoted(with(survey(), ".slvgt")));
    CHECK(sidecar.status == 1);
    CHECK_THAT(sidecar.output, Contains("is a ground-truth sidecar, not a recording"));

    const Run directory = run(extract + " -r " + quoted(work().path()));
    CHECK(directory.status != 0);
    CHECK_THAT(directory.output, Contains("--recording") && Contains("is a directory"));

    const Run missing = run(extract + " -r " + quoted(work() / "none.slvrec"));
    CHECK(missing.status != 0);
    CHECK_THAT(missing.output, Contains("--recording") && Contains("no such file"));

    const Run nan_hint = run(extract + " --seabed-hint nan -r " + quoted(with(survey(), ".slvrec")));
    CHECK(nan_hint.status != 0);
    CHECK_THAT(nan_hint.output, Contains("--seabed-hint") && Contains("not finite"));
}

TEST_CASE("slv-cloud checks its outputs and refuses what gives no cloud", "[cli][cloud]") {
    const std::string rec = quoted(with(survey(), ".slvrec"));
    const std::string ply = quoted(work() / "cloud.ply");

    const Run good = run(cloud + " -q " + rec + " -o " + ply + " --report " + quoted(work() / "report.json"));
    CHECK(good.status == 0);
    CHECK(fs::file_size(work() / "report.json") > 0);

    const Run full = run(cloud + " -q " + rec + " -o " + ply + " --report /dev/full");
    CHECK(full.status == 1);
    CHECK_THAT(full.output, Contains("cannot write /dev/full: No space left on device"));

    const Run missing_dir = run(cloud + " -q " + rec + " -o " + ply + " --report " + quoted(work() / "no-dir" / "r.json"));
    CHECK(missing_dir.status != 0);
    CHECK_THAT(missing_dir.output, Contains("--report") && Contains("does not exist"));

    const Run cloud_in_missing_dir = run(cloud + " -q " + rec + " -o " + quoted(work() / "no-dir" / "c.ply"));
    CHECK(cloud_in_missing_dir.status != 0);
    CHECK_THAT(cloud_in_missing_dir.output, Contains("--output") && Contains("does not exist"));

    const fs::path calibration = work() / "cloud_calibration.json";
    slv::calibration::write_calibration(calibration, slv::calibration::default_calibration());
    const Run wrong_kind = run(cloud + " -q " + quoted(calibration) + " -o " + quoted(work() / "wrong.ply"));
    CHECK(wrong_kind.status == 1);
    CHECK_THAT(wrong_kind.output, Contains("cloud_calibration.json"));

    const Run sidecar = run(cloud + " -q " + quoted(with(survey(), ".slvgt")) + " -o " + ply);
    CHECK(sidecar.status == 1);
    CHECK_THAT(sidecar.output, Contains("is a ground-truth sidecar, not a recording"));

    // A recording whose frames give no point (black frames): an empty cloud is an error.
    const fs::path dark = work() / "dark.slvrec";
    fs::copy_file(with(survey(), ".slvgt"), work() / "dark.slvgt", fs::copy_options::overwrite_existing);
    {
        slv::recording::RecordingWriter out(dark);
        for (const auto& record : slv::recording::read_all_records(with(survey(), ".slvrec")).records) {
            if (record.is(slv::recording::RecordType::Metadata)) {
                out.write_metadata(record.timestamp_us, slv::recording::decode_metadata(record));
            } else if (record.is(slv::recording::RecordType::Frame)) {
                auto f = slv::recording::decode_frame(record);
                std::fill(f.pixels.begin(), f.pixels.end(), std::uint8_t{0});
                out.write_frame(f);
            }
        }
        out.finish();
    }
    const Run empty = run(cloud + " -q " + quoted(dark) + " -o " + quoted(work() / "dark.ply"));
    CHECK(empty.status == 1);
    CHECK_THAT(empty.output, Contains("dark.slvrec: 3 frames gave no point, the cloud is empty"));

    const Run bad_model = run(cloud + " -q " + rec + " -o " + ply + " -m cubic");
    CHECK(bad_model.status != 0);
    CHECK_THAT(bad_model.output, Contains("--model"));
}

TEST_CASE("slv-evaluate reports a measure it could not compute as missing, never as a zero", "[cli][evaluate]") {
    const std::string rec = quoted(with(survey(), ".slvrec"));
    const fs::path ply = work() / "eval.ply";
    REQUIRE(run(cloud + " -q " + rec + " -o " + quoted(ply)).status == 0);

    // Three frames cover a few millimetres of the pipe: no 100 mm station can be fitted.
    const fs::path json_path = work() / "eval.json";
    const Run r = run(evaluate + " " + quoted(ply) + " -r " + rec + " --json " + quoted(json_path));
    CHECK(r.status == 3);
    CHECK_THAT(r.output, Contains("diameter error: not computed, no station could be fitted") && Contains("incomplete"));
    CHECK_THAT(r.output, !Contains("over 0 stations"));
    std::ifstream in(json_path);
    const nlohmann::json document = nlohmann::json::parse(in);
    CHECK(document.at("complete") == false);
    const auto& pipe = document.at("objects").at(0);
    CHECK(pipe.at("type") == "pipeline");
    CHECK(pipe.at("diameter_error_mean_abs_mm").is_null());
    CHECK(pipe.at("diameter_error_max_abs_mm").is_null());
    REQUIRE(!document.at("not_computed").empty());
    CHECK(document.at("not_computed").at(0).at("measure") == "diameter error");
    CHECK(document.at("not_computed").at(0).at("reason") == "no station could be fitted");

    const Run full = run(evaluate + " " + quoted(ply) + " -r " + rec + " --json /dev/full");
    CHECK(full.status == 1);
    CHECK_THAT(full.output, Contains("cannot write /dev/full: No space left on device"));

    const Run missing_dir = run(evaluate + " " + quoted(ply) + " -r " + rec + " --json " + quoted(work() / "no-dir" / "e.json"));
    CHECK(missing_dir.status != 0);
    CHECK_THAT(missing_dir.output, Contains("--json") && Contains("does not exist"));

    const fs::path calibration = work() / "evaluate_calibration.json";
    slv::calibration::write_calibration(calibration, slv::calibration::default_calibration());
    const Run wrong_kind = run(evaluate + " " + quoted(ply) + " -r " + quoted(calibration));
    CHECK(wrong_kind.status == 1);
    CHECK_THAT(wrong_kind.output, Contains("evaluate_calibration.json is not an SLV recording"));

    const fs::path empty = work() / "empty.ply";
    slv::pointcloud::open_cloud_writer(empty, {})->close();
    const Run no_points = run(evaluate + " " + quoted(empty) + " -r " + rec);
    CHECK(no_points.status == 1);
    CHECK_THAT(no_points.output, Contains("empty.ply holds no point"));

    const Run directory = run(evaluate + " " + quoted(work().path()) + " -r " + rec);
    CHECK(directory.status != 0);
    CHECK_THAT(directory.output, Contains("cloud") && Contains("is a directory"));
}

TEST_CASE("slv-evaluate exits 0 with every measure computed when the pipe is covered", "[cli][evaluate]") {
    // 80 frames: about 0.4 m of the pipe, several 100 mm stations.
    const fs::path base = work() / "covered";
    REQUIRE(run(std::string(SLV_SIM_TOOL) + " --preset straight-pipe --max-frames 80 -o " + quoted(base)).status == 0);
    REQUIRE(run(cloud + " -q " + quoted(with(base, ".slvrec")) + " -o " + quoted(with(base, ".ply"))).status == 0);
    const fs::path json_path = with(base, ".json");
    const Run r =
        run(evaluate + " " + quoted(with(base, ".ply")) + " -r " + quoted(with(base, ".slvrec")) + " --json " + quoted(json_path));
    CHECK(r.status == 0);
    CHECK_THAT(r.output, Contains("diameter error mean |e|") && !Contains("not computed"));
    std::ifstream in(json_path);
    const nlohmann::json document = nlohmann::json::parse(in);
    CHECK(document.at("complete") == true);
    CHECK(document.at("not_computed").empty());
    CHECK(document.at("objects").at(0).at("diameter_error_mean_abs_mm").is_number());
}

TEST_CASE("slv-sim refuses non-finite and out-of-range numbers and unwritable outputs before rendering", "[cli][sim]") {
    const std::string sim = SLV_SIM_TOOL;
    // --no-render and one frame: a tool that wrongly accepts the value ends in seconds.
    const std::string out = " --no-render --max-frames 1 -o " + quoted(work() / "never");
    for (const std::string option : {"--working-distance nan", "--speed inf", "--frame-rate -nan", "--working-distance 5"}) {
        const Run r = run(sim + " " + option + out);
        INFO(option);
        CHECK(r.status != 0);
        CHECK_THAT(r.output, Contains(option.substr(0, option.find(' '))));
        CHECK_THAT(r.output, Contains("a finite number from"));
    }
    CHECK(!fs::exists(work() / "never.slvrec"));

    const Run missing_dir = run(sim + " --no-render -o " + quoted(work() / "no-dir" / "s"));
    CHECK(missing_dir.status != 0);
    CHECK_THAT(missing_dir.output, Contains("--output") && Contains("does not exist"));

    const Run preset = run(sim + " --preset no-such-preset" + out);
    CHECK(preset.status != 0);
    CHECK_THAT(preset.output, Contains("--preset") && Contains("no-such-preset"));

    const Run directory = run(sim + " --scene " + quoted(work().path()) + out);
    CHECK(directory.status != 0);
    CHECK_THAT(directory.output, Contains("--scene") && Contains("is a directory"));
}

TEST_CASE("slv-nav-eval and slv-envelope name the missing file and the bad option", "[cli][nav][envelope]") {
    const Run missing = run(std::string(SLV_NAV_EVAL_TOOL) + " " + quoted(work() / "none"));
    CHECK(missing.status == 1);
    CHECK_THAT(missing.output, Contains("the recording of") && Contains("none.slvrec") && Contains("no such file"));

    const std::string envelope = SLV_ENVELOPE_TOOL;
    // An unknown sweep: a tool that wrongly accepts the value stops there, not after a whole run.
    const Run scale = run(envelope + " --sweep no-such-sweep --scale nan");
    CHECK(scale.status != 0);
    CHECK_THAT(scale.output, Contains("--scale") && Contains("not finite"));
    const Run json = run(envelope + " --sweep no-such-sweep --json " + quoted(work() / "no-dir" / "e.json"));
    CHECK(json.status != 0);
    CHECK_THAT(json.output, Contains("--json") && Contains("does not exist"));
}
