// Writes the golden vectors of tests/golden/: synthetic frames (PGM) and, for them and for the
// reference frames beside the checkout, the extraction settings and the host build's result.
// Run once when the extraction's output is meant to change; both builds must then reproduce the
// files bit for bit (tests/unit/test_golden_vectors.cpp). Usage: slv_make_golden_vectors <golden dir>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <functional>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "../unit/golden_io.hpp"
#include "../unit/linear_sheet.hpp"
#include "pgm.hpp"
#include "reference_frame.hpp"
#include "slv/calibration/calibration_file.hpp"
#include "slv/calibration/extraction_settings.hpp"
#include "slv/triangulation/compact_table_builder.hpp"
#include "synthetic_frame.hpp"

using namespace slv;
namespace fs = std::filesystem;

namespace {

struct SyntheticCase {
    std::string name;
    std::function<void(test::SyntheticFrameParams&, stripe::ExtractionSettings&)> setup;
    std::string geometry = "linear";  // the synthetic frames' sheet geometry (tests/unit/linear_sheet.hpp)
};

// The linear test geometry of a 640 x 480 sensor with one stripe moving up and one down on a
// nearer surface: laser 1 at 290 + 20000 / z, laser 2 at 190 - 20000 / z (rows 330 and 150 at 500 mm).
test::LinearSheetModel small_opposed_model() {
    return test::LinearSheetModel{640, 480, 1250, 320, 300, 1200, {{290, 20000}, {190, -20000}}};
}

// The generator's stripe 0 is the upper one (laser 2's place in the default layout), stripe 1 laser 1's.
std::vector<SyntheticCase> synthetic_cases() {
    return {
        {"straight_pipe_noisy",
         [](auto& p, auto&) {
             p.seed = 11;
             p.marine_snow_count = 40;
         }},
        {"yawed_pipe_rolled",
         [](auto& p, auto&) {
             p.seed = 12;
             p.stripes[0].pipe.u_start = 520;
             p.stripes[0].pipe.u_end = 1090;
             p.stripes[1].pipe.u_start = 260;
             p.stripes[1].pipe.u_end = 800;
             p.stripes[0].slope = 0.01;
             p.stripes[1].slope = 0.01;
             p.stripes[0].pipe.shadow_after_px = 6;
             p.stripes[1].pipe.shadow_before_px = 6;
         }},
        {"pipe_at_left_edge",
         [](auto& p, auto&) {
             p.seed = 13;
             for (auto& s : p.stripes) {
                 s.pipe.u_start = -200;
                 s.pipe.u_end = 300;
             }
         }},
        {"no_pipe_snow",
         [](auto& p, auto&) {
             p.seed = 14;
             p.stripes[0].pipe.enabled = false;
             p.stripes[1].pipe.enabled = false;
             p.marine_snow_count = 120;
         }},
        {"one_stripe",
         [](auto& p, auto&) {
             p.seed = 15;
             p.stripes[1].enabled = false;
         }},
        {"saturated_converging_small",
         [](auto& p, auto& s) {
             p.seed = 16;
             p.width = 640;
             p.height = 480;
             p.stripes[0].v0 = 150;
             p.stripes[1].v0 = 330;
             p.stripes[0].amplitude_dn = 400;  // clipped at 255
             p.stripes[1].amplitude_dn = 400;
             for (auto& st : p.stripes) {
                 st.pipe.u_start = 200;
                 st.pipe.u_end = 420;
                 st.pipe.edge_step_px = 8;
                 st.pipe.arc_height_px = 8;
             }
             p.stripes[1].pipe.direction = test::PipeDirection::TowardsLargerV;
             s.region_half_width = 30;
         },
         "small_opposed"},
    };
}

// Writes the two tables of a sheet geometry as <stem>_laser1.table / _laser2.table; returns the
// "tables" line's file names.
std::string write_tables(const fs::path& golden, const std::string& stem, const triangulation::CompactSheetTable& t1,
                         const triangulation::CompactSheetTable& t2) {
    std::string names;
    int laser = 1;
    for (const auto* t : {&t1, &t2}) {
        const auto bytes = triangulation::serialise(*t);
        const std::string name = stem + "_laser" + std::to_string(laser++) + ".table";
        std::ofstream(golden / name, std::ios::binary)
            .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
        names += (names.empty() ? "" : " ") + name;
    }
    return names;
}

void write_expected(const fs::path& path, const std::string& frame_ref, const std::string& tables,
                    const stripe::ExtractionSettings& settings, const stripe::SheetGeometry& geometry,
                    const image::ImageView& view) {
    auto extractor = std::make_unique<stripe::StripeExtractor>();
    const auto check = extractor->configure(settings, geometry);
    if (!check.ok) {
        throw std::runtime_error(std::string("settings refused: ") + check.field + ": " + check.reason);
    }
    const stripe::FrameResult& r = extractor->extract(view);
    std::ofstream out(path, std::ios::binary);
    out << "# slv golden vector 2: settings, sheet tables and the expected extraction result\n";
    out << "frame " << frame_ref << "\n";
    out << "tables " << tables << "\n";
    out << test::golden::format_settings(settings) << test::golden::format_result(r, view.width);
    std::printf("%-40s %s\n", path.filename().c_str(), stripe::describe(r.status));
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: %s <golden dir> <reference dir>\n", argv[0]);
        return 2;
    }
    const fs::path golden = argv[1];
    const fs::path reference = argv[2];
    std::ofstream manifest(golden / "manifest.txt", std::ios::binary);
    const auto linear = std::make_unique<test::LinearSheetGeometry>();
    const auto small_opposed = std::make_unique<test::LinearSheetGeometry>(small_opposed_model());
    const std::string linear_tables = write_tables(golden, "sheets_linear", linear->table(0), linear->table(1));
    const std::string small_tables = write_tables(golden, "sheets_small_opposed", small_opposed->table(0), small_opposed->table(1));
    for (const auto& c : synthetic_cases()) {
        const test::LinearSheetGeometry& g = c.geometry == "linear" ? *linear : *small_opposed;
        test::SyntheticFrameParams params;
        stripe::ExtractionSettings settings = g.settings();
        c.setup(params, settings);
        // A stored frame is kept (its bytes are the golden input); delete it to generate it anew.
        const fs::path frame_path = golden / (c.name + ".pgm");
        if (!fs::exists(frame_path)) test::write_pgm(frame_path, test::generate_synthetic_frame(params).image);
        test::golden::Frame frame;
        if (!test::golden::read_pgm(frame_path.string(), frame)) throw std::runtime_error("cannot read " + frame_path.string());
        write_expected(golden / (c.name + ".expected"), "golden:" + c.name + ".pgm",
                       c.geometry == "linear" ? linear_tables : small_tables, settings, g.geometry(), frame.view());
        manifest << c.name << "\n";
    }
    for (const char* name : {"pb_straight_pipe_parallel", "a_flat_seabed_450", "d_plate_700"}) {
        const test::ReferenceFrame frame = test::load_reference_frame(reference / "frames" / name);
        // The calibration alone: no working distance.
        const auto setup = calibration::derive_extraction_setup(frame.geometry);
        const std::string tables = write_tables(golden, std::string("sheets_") + name, setup->tables[0], setup->tables[1]);
        for (const bool clean : {false, true}) {
            const std::string file = std::string("frames/") + name + (clean ? "/frame_0000_clean.pgm" : "/frame_0000.pgm");
            const std::string case_name = std::string("reference_") + name + (clean ? "_clean" : "_noisy");
            write_expected(golden / (case_name + ".expected"), "reference:" + file, tables, setup->settings, setup->geometry(),
                           (clean ? frame.image_clean : frame.image).view());
            manifest << case_name << "\n";
        }
    }
    // Frames of the converging sensor (sdk/data/converging-calibration.json) rendered by the
    // simulator, stored as they were rendered:
    // - converging_seabed_open_noisy: slv-envelope's altitude sweep, seed 1, case 32 (camera 641 mm
    //   above the seabed, a 62 mm pipe resting on it). Its seabed reading and the mirror beyond the
    //   sheets' crossing differ only in the seabeds' lasers: the pipe is extracted, no seabed.
    // - converging_cross_section_noisy: the slope sweep, seed 1, case 5 (camera 540 mm above the
    //   seabed, a 66 mm pipe resting on it). Its mirror reading (the lasers swapped) makes both
    //   pipes troughs: the pipes' cross-sections decide (Attribution::ResolvedByCrossSection).
    // - converging_pipes_cross_noisy: the altitude sweep, seed 1, case 38 (camera 710 mm above the
    //   seabed, behind the sheets' crossing, a 51 mm pipe resting on it whose top is in front of
    //   it): the two pipe stripes run through each other (Attribution::PipesCross).
    for (const std::string name : {"converging_seabed_open_noisy", "converging_cross_section_noisy", "converging_pipes_cross_noisy"}) {
        const fs::path source = golden.parent_path().parent_path() / "sdk" / "data" / "converging-calibration.json";
        const calibration::SensorCalibration converging = calibration::read_calibration(source);
        const auto setup = calibration::derive_extraction_setup(converging.geometry);
        // The calibration is reference frame a_flat_seabed_450's sensor: its tables are those.
        std::string tables;
        for (int laser = 0; laser < 2; ++laser) {
            const std::string table = "sheets_a_flat_seabed_450_laser" + std::to_string(laser + 1) + ".table";
            std::ifstream in(golden / table, std::ios::binary);
            const std::vector<char> stored{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
            const auto bytes = triangulation::serialise(setup->tables[static_cast<std::size_t>(laser)]);
            if (stored.size() != bytes.size() || !std::equal(bytes.begin(), bytes.end(), reinterpret_cast<const std::uint8_t*>(stored.data()))) {
                throw std::runtime_error(source.string() + " is no longer reference frame a_flat_seabed_450's sensor: " + table + " differs");
            }
            tables += (tables.empty() ? "" : " ") + table;
        }
        test::golden::Frame frame;
        if (!test::golden::read_pgm((golden / (name + ".pgm")).string(), frame)) throw std::runtime_error("cannot read " + name + ".pgm");
        write_expected(golden / (name + ".expected"), "golden:" + name + ".pgm", tables, setup->settings, setup->geometry(), frame.view());
        manifest << name << "\n";
    }
    // The device's compact triangulation tables of the default calibration, with lookups the
    // host computed: the target must reproduce them bit for bit.
    const triangulation::ExactSheetModel exact(calibration::default_calibration().geometry);
    for (int laser = 0; laser < 2; ++laser) {
        const auto table = triangulation::build_compact_table(exact, laser);
        const auto bytes = triangulation::serialise(table);
        const std::string stem = "triangulation_laser" + std::to_string(laser + 1);
        std::ofstream(golden / (stem + ".table"), std::ios::binary)
            .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
        std::ofstream expected(golden / (stem + ".expected"), std::ios::binary);
        // A lattice over the image and a little beyond it, at odd sub-pixel offsets.
        for (std::int32_t v_q8 = -300; v_q8 < 1030 * 256; v_q8 += 5501)
            for (std::int32_t u_q8 = -500; u_q8 < 1285 * 256; u_q8 += 6007) {
                features::Point3Q16 p{0, 0, 0};
                const auto status = triangulation::lookup_point(table, u_q8, v_q8, p);
                expected << u_q8 << ' ' << v_q8 << ' ' << static_cast<int>(status) << ' ' << p.x << ' ' << p.y << ' ' << p.z << '\n';
            }
    }
    return 0;
}
