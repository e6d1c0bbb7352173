// Writes the fuzzers' seed corpora (tests/fuzz/corpus/<target>/): small, valid inputs of every
// reader, made by the product's own writers, so that the fuzzers start from files a user has.
// Run by hand when a format changes:  slv_make_fuzz_seeds tests/fuzz/corpus
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "slv/calibration/calibration_file.hpp"
#include "slv/checksum/crc32.hpp"
#include "slv/io/pgm.hpp"
#include "slv/pointcloud/cloud_writer.hpp"
#include "slv/protocol/feature_packet.hpp"
#include "slv/protocol/profile_packet.hpp"
#include "slv/protocol/telemetry_packet.hpp"
#include "slv/protocol/command_types.hpp"
#include "slv/protocol/commands.hpp"
#include "slv/protocol/framing.hpp"
#include "slv/recording/recording_writer.hpp"
#include "slv/sim/navigation/dvl_protocol.hpp"
#include "slv/sim/scene/scene_builder.hpp"
#include "slv/triangulation/compact_table_builder.hpp"

namespace fs = std::filesystem;

namespace {

void write_text(const fs::path& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out.flush()) {
        throw std::runtime_error("cannot write " + path.string());
    }
}

void write_bytes(const fs::path& path, const std::vector<std::uint8_t>& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!out.flush()) {
        throw std::runtime_error("cannot write " + path.string());
    }
}

fs::path folder(const fs::path& root, const char* target) {
    const fs::path dir = root / target;
    fs::create_directories(dir);
    return dir;
}

slv::sim::DvlVelocityReport velocity_report() {
    slv::sim::DvlVelocityReport report;
    report.time_ms = 66.7;
    report.velocity = Eigen::Vector3d(0.31, -0.02, 0.005);
    report.fom = 0.002;
    report.covariance = Eigen::Matrix3d::Identity() * 1e-6;
    report.altitude = 1.2;
    for (int i = 0; i < 4; ++i) {
        auto& beam = report.transducers[static_cast<std::size_t>(i)];
        beam.id = i;
        beam.velocity = 0.1 * i;
        beam.distance = 1.3;
        beam.rssi = -35.0;
        beam.nsd = -90.0;
        beam.beam_valid = true;
    }
    report.velocity_valid = true;
    report.time_of_validity_us = 1'767'225'600'000'000;
    report.time_of_transmission_us = 1'767'225'600'020'000;
    return report;
}

void recordings(const fs::path& root) {
    const fs::path dir = folder(root, "recording");
    const std::int64_t t0 = 1'767'225'600'000'000;
    {
        slv::recording::RecordingWriter writer(dir / "survey.slvrec");
        slv::recording::RecordingMetadata metadata;
        metadata.creator = "slv_make_fuzz_seeds";
        writer.write_metadata(t0, metadata);
        std::vector<std::uint8_t> pixels(32 * 16);
        for (std::size_t i = 0; i < pixels.size(); ++i) {
            pixels[i] = static_cast<std::uint8_t>((i * 37u) & 0xFFu);
        }
        writer.write_frame(t0 + 1000, 500, 0, 32, 16, pixels);
        writer.write_dvl_line(t0 + 2000, slv::sim::velocityReportJsonLine(velocity_report(), slv::sim::DvlJsonFormat::V3_2) + "\n");
        slv::recording::ImuSampleRecord imu;
        imu.time_us = t0 + 3000;
        imu.specific_force_mps2 = {0.01, -0.02, -9.81};
        writer.write_imu_sample(imu);
        writer.write_frame(t0 + 12000, 500, 1, 32, 16, pixels);
        writer.finish();
    }
    {
        slv::recording::RecordingWriter writer(dir / "survey.slvgt", slv::recording::FileKind::GroundTruth);
        // As the simulator writes it (survey_runner.cpp), cut to two stripe points.
        const nlohmann::json points = {{"laser", {1, 2}},
                                       {"piece", {0, 0}},
                                       {"u", {10.5, 11.5}},
                                       {"v", {3.25, 9.75}},
                                       {"surface", {"seabed", "pipe"}},
                                       {"object_type", {"seabed", "pipe"}},
                                       {"x_cam", {-1.0, 2.0}},
                                       {"y_cam", {30.0, -20.0}},
                                       {"z_cam", {700.0, 640.0}},
                                       {"x_world", {1.0, 1.1}},
                                       {"y_world", {2.0, 2.1}},
                                       {"z_world", {-0.7, -0.6}}};
        const nlohmann::json pose = {{0.0, -1.0, 0.0, 100.0}, {1.0, 0.0, 0.0, 200.0}, {0.0, 0.0, 1.0, 900.0}, {0.0, 0.0, 0.0, 1.0}};
        writer.write_ground_truth(t0 + 1000, 0, {{"T_world_cam", pose}, {"points", points}});
        writer.finish();
    }
    const fs::path sidecar_dir = folder(root, "sidecar");
    fs::copy_file(dir / "survey.slvgt", sidecar_dir / "survey.slvgt", fs::copy_options::overwrite_existing);
}

void calibrations(const fs::path& root) {
    const fs::path dir = folder(root, "calibration");
    slv::calibration::write_calibration(dir / "default.json", slv::calibration::default_calibration());
}

void images(const fs::path& root) {
    const fs::path dir = folder(root, "pgm");
    slv::io::GrayImage image(24, 8);
    for (std::size_t i = 0; i < image.pixels.size(); ++i) {
        image.pixels[i] = static_cast<std::uint8_t>((i * 11u) & 0xFFu);
    }
    write_bytes(dir / "binary.pgm", slv::io::encode_pgm(image));
    write_text(dir / "ascii.pgm", "P2\n# a comment\n3 2\n255\n0 128 255\n7 8 9\n");
}

void dvl_lines(const fs::path& root) {
    const fs::path json_dir = folder(root, "dvl_json");
    const fs::path serial_dir = folder(root, "dvl_serial");
    slv::sim::DvlDeadReckoningReport dead_reckoning;
    dead_reckoning.ts_s = 1767225600.25;
    dead_reckoning.position = Eigen::Vector3d(1.5, -0.25, 0.125);
    dead_reckoning.yaw_deg = 12.5;
    int n = 0;
    for (const auto format : {slv::sim::DvlJsonFormat::V3, slv::sim::DvlJsonFormat::V3_1, slv::sim::DvlJsonFormat::V3_2}) {
        write_text(json_dir / ("velocity-" + std::to_string(n) + ".txt"),
                   slv::sim::velocityReportJsonLine(velocity_report(), format) + "\n");
        write_text(json_dir / ("dead-reckoning-" + std::to_string(n) + ".txt"),
                   slv::sim::deadReckoningReportJsonLine(dead_reckoning, format) + "\n");
        ++n;
    }
    write_text(json_dir / "response.txt",
               "{\"response_to\": \"get_config\", \"success\": true, \"error_message\": \"\", \"result\": "
               "{\"speed_of_sound\": 1475.0, \"acoustic_enabled\": true, \"dark_mode_enabled\": false, "
               "\"mounting_rotation_offset\": 0.0, \"range_mode\": \"auto\"}, \"format\": \"json_v3.1\", \"type\": \"response\"}\n");
    write_text(serial_dir / "velocity.txt", slv::sim::velocityReportSerialLine(velocity_report()) + "\r\n");
    write_text(serial_dir / "dead-reckoning.txt", slv::sim::deadReckoningReportSerialLine(dead_reckoning) + "\r\n");
}

void clouds(const fs::path& root) {
    const fs::path dir = folder(root, "cloud");
    for (const char* name : {"points.ply", "points.pcd"}) {
        auto writer = slv::pointcloud::open_cloud_writer(dir / name);
        for (int i = 0; i < 3; ++i) {
            slv::pointcloud::CloudPoint point;
            point.position_m = Eigen::Vector3d(0.1 * i, -0.2, 1.5);
            point.time_us = 1'767'225'600'000'000 + i;
            point.intensity = 200.0f;
            point.frame_index = static_cast<std::uint32_t>(i);
            point.laser = slv::pointcloud::kLaser1;
            point.surface = slv::pointcloud::SurfaceClass::Pipe;
            writer->add(point);
        }
        writer->close();
    }
}

void compact_tables(const fs::path& root) {
    const fs::path dir = folder(root, "compact_table");
    const slv::triangulation::ExactSheetModel model(slv::calibration::default_calibration().geometry);
    slv::triangulation::CompactTableSettings coarse;  // a coarse grid keeps the seed small
    coarse.step_u_log2 = 6;
    coarse.step_v_log2 = 6;
    for (int laser = 0; laser < 2; ++laser) {
        std::vector<std::uint8_t> bytes = slv::triangulation::serialise(slv::triangulation::build_compact_table(model, laser, coarse));
        // The fuzz target's last byte: even, the table as stored; odd, its CRC resealed first.
        bytes.push_back(static_cast<std::uint8_t>(laser));
        write_bytes(dir / ("laser" + std::to_string(laser + 1) + ".bin"), bytes);
    }
}

// The packet parser's inputs (fuzz_packet_parser.cpp): first byte even, a byte stream of framed
// feature, profile and telemetry packets with garbage and a false header between them; first byte
// odd, the same payloads as records (type u8, length u16, payload) the target frames itself.
void packet_streams(const fs::path& root) {
    namespace p = slv::protocol;
    const fs::path dir = folder(root, "packet_parser");
    std::vector<std::pair<p::PacketType, std::vector<std::uint8_t>>> payloads;
    p::FeaturePacket feature;
    feature.frame_sequence = 12;
    feature.exposure_start_us = 1'000'000'133'332;
    feature.exposure_us = 2000;
    feature.frame_status = slv::stripe::FrameStatus::FeaturesFound;
    feature.stripe_status = {slv::stripe::StripeStatus::PipeFound, slv::stripe::StripeStatus::PipeFound};
    feature.boundary = {{300 * 256, 420 * 256}, {900 * 256, 424 * 256}, {310 * 256, 610 * 256}, {905 * 256, 612 * 256}};
    feature.centroid = {604 * 256, 516 * 256};
    feature.pose_present = true;
    feature.pose = {12 << 16, -3 << 16, 700 << 16, 1000};
    std::vector<std::uint8_t> bytes(p::kMaxPayloadSize);
    payloads.emplace_back(p::PacketType::Feature,
                          std::vector<std::uint8_t>(
                              bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(p::encode_feature_payload(feature, bytes).size)));
    auto profile = std::make_unique<p::ProfilePacket>();
    profile->frame_sequence = 12;
    profile->stripe_status = slv::stripe::StripeStatus::PipeFound;
    for (int u = 100; u < 700; ++u) {
        profile->column_class[static_cast<std::size_t>(u)] =
            u > 300 && u < 500 ? slv::stripe::ColumnClass::Pipe : slv::stripe::ColumnClass::Seabed;
        profile->centre_v_q8[static_cast<std::size_t>(u)] = 420 * 256 + (u - 100) * 9 + (u > 300 && u < 500 ? -900 : 0);
        profile->peak[static_cast<std::size_t>(u)] = static_cast<std::uint8_t>(120 + u % 100);
    }
    payloads.emplace_back(p::PacketType::Profile,
                          std::vector<std::uint8_t>(
                              bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(p::encode_profile_payload(*profile, bytes).size)));
    p::TelemetryPacket telemetry;
    telemetry.frames_seen = 900;
    telemetry.frames_extracted = 899;
    telemetry.frames_dropped[1] = 1;
    telemetry.tables[0] = {p::TableState::Loaded, slv::triangulation::CompactTableProblem::None, 0x1234ABCDu};
    telemetry.tables[1] = {p::TableState::Refused, slv::triangulation::CompactTableProblem::BadChecksum, 0};
    payloads.emplace_back(
        p::PacketType::Telemetry,
        std::vector<std::uint8_t>(bytes.begin(),
                                  bytes.begin() + static_cast<std::ptrdiff_t>(p::encode_telemetry_payload(telemetry, bytes).size)));

    std::vector<std::uint8_t> stream = {0};
    std::vector<std::uint8_t> records = {1};
    std::vector<std::uint8_t> frame(p::kMaxFrameSize);
    std::uint32_t sequence = 0;
    for (const auto& [type, payload] : payloads) {
        const p::EncodeResult r = p::encode_frame(static_cast<std::uint8_t>(type), sequence++, payload, frame);
        stream.insert(stream.end(), {0x13, 0xA5, 0x5A, 0x01, 0x02, 0x40, 0x00});  // garbage and a false header
        stream.insert(stream.end(), frame.begin(), frame.begin() + static_cast<std::ptrdiff_t>(r.size));
        records.insert(records.end(), {static_cast<std::uint8_t>(static_cast<std::uint8_t>(type) | 0x80),
                                       static_cast<std::uint8_t>(payload.size()), static_cast<std::uint8_t>(payload.size() >> 8)});
        records.insert(records.end(), payload.begin(), payload.end());
    }
    write_bytes(dir / "stream.bin", stream);
    write_bytes(dir / "records.bin", records);
}

// The SDK stream decoder's input (fuzz_stream_decoder.cpp): a chunk-size byte, then the device's
// bytes: replies to GetDeviceInfo and a time sync (host sequence 1, as the target notes it sent),
// a feature packet, garbage and a false header between them.
void decoder_streams(const fs::path& root) {
    namespace p = slv::protocol;
    const fs::path dir = folder(root, "stream_decoder");
    std::vector<std::uint8_t> stream = {37};
    std::vector<std::uint8_t> frame(p::kMaxFrameSize);
    std::vector<std::uint8_t> payload(p::kMaxPayloadSize);
    std::uint32_t sequence = 0;
    const auto add = [&](std::uint8_t type, std::size_t size) {
        const p::EncodeResult r = p::encode_frame(type, sequence++, std::span(payload).first(size), frame);
        stream.insert(stream.end(), {0x13, 0xA5, 0x5A, 0x01, 0x02, 0x40, 0x00});  // garbage and a false header
        stream.insert(stream.end(), frame.begin(), frame.begin() + static_cast<std::ptrdiff_t>(r.size));
    };
    p::Reply info;
    info.command = p::CommandType::GetDeviceInfo;
    info.device_info.serial_length = p::set_text(info.device_info.serial, p::kMaxSerialBytes, "SEED-1");
    info.device_info.protocol_version = p::kProtocolVersion;
    add(p::reply_type(info.command), p::encode_reply(info, payload));
    p::Reply sync;
    sync.command = p::CommandType::TimeSync;
    sync.time_sync = {1, 5'000'000, 5'000'020};
    add(p::reply_type(sync.command), p::encode_reply(sync, payload));
    p::FeaturePacket feature;
    feature.frame_sequence = 3;
    feature.exposure_start_us = 5'011'111;
    feature.frame_status = slv::stripe::FrameStatus::FeaturesFound;
    feature.stripe_status = {slv::stripe::StripeStatus::PipeFound, slv::stripe::StripeStatus::PipeFound};
    feature.boundary = {{300 * 256, 420 * 256}, {900 * 256, 424 * 256}, {310 * 256, 610 * 256}, {905 * 256, 612 * 256}};
    feature.centroid = {604 * 256, 516 * 256};
    add(static_cast<std::uint8_t>(p::PacketType::Feature), p::encode_feature_payload(feature, payload).size);
    write_bytes(dir / "session.bin", stream);
}

// Command packets as the fuzz target reads them: type, u16 length, payload; a session that sets a
// setting, uploads a small table in chunks and syncs time.
void commands(const fs::path& root) {
    using namespace slv::protocol;
    const fs::path dir = folder(root, "commands");
    const auto packet = [](std::vector<std::uint8_t>& out, const Command& command) {
        std::uint8_t payload[kMaxCommandPayload];
        const std::size_t n = encode_command(command, payload);
        out.push_back(static_cast<std::uint8_t>(command.type));
        out.push_back(static_cast<std::uint8_t>(n));
        out.push_back(static_cast<std::uint8_t>(n >> 8));
        out.insert(out.end(), payload, payload + n);
    };
    std::vector<std::uint8_t> session;
    Command c;
    c.type = CommandType::GetDeviceInfo;
    packet(session, c);
    c.type = CommandType::SetSetting;
    c.set_setting = SetSettingCommand{static_cast<std::uint8_t>(SettingId::MinContrast), 20};
    packet(session, c);
    c.type = CommandType::GetAllSettings;
    packet(session, c);
    c.type = CommandType::StartStreaming;
    c.start_streaming.streams = kStreamFeatures;
    packet(session, c);
    c.type = CommandType::TimeSync;
    c.time_sync.host_sequence = 1;
    packet(session, c);
    write_bytes(dir / "session.bin", session);

    slv::triangulation::CompactTableSettings coarse;
    coarse.step_u_log2 = 6;
    coarse.step_v_log2 = 6;
    const slv::triangulation::ExactSheetModel model(slv::calibration::default_calibration().geometry);
    const std::vector<std::uint8_t> table = slv::triangulation::serialise(slv::triangulation::build_compact_table(model, 0, coarse));
    std::vector<std::uint8_t> upload;
    c.type = CommandType::TableBegin;
    c.table_begin = TableBeginCommand{0, static_cast<std::uint32_t>(table.size()), slv::checksum::crc32(table)};
    packet(upload, c);
    for (std::size_t at = 0; at < table.size(); at += kMaxChunkBytes) {
        c.type = CommandType::TableChunk;
        c.table_chunk.offset = static_cast<std::uint32_t>(at);
        c.table_chunk.length = static_cast<std::uint16_t>(std::min(kMaxChunkBytes, table.size() - at));
        std::copy(table.begin() + static_cast<std::ptrdiff_t>(at), table.begin() + static_cast<std::ptrdiff_t>(at + c.table_chunk.length),
                  c.table_chunk.bytes);
        packet(upload, c);
    }
    c.type = CommandType::TableCommit;
    c.table_commit.laser = 0;
    packet(upload, c);
    write_bytes(dir / "upload.bin", upload);
}

void scenes(const fs::path& root) {
    const fs::path dir = folder(root, "scene");
    for (const auto& name : slv::sim::scene::preset_names()) {
        write_text(dir / (name + ".json"), slv::sim::scene::preset_scene_json(name).dump(1) + "\n");
    }
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::cerr << "usage: slv_make_fuzz_seeds CORPUS_DIR   (tests/fuzz/corpus)\n";
        return 2;
    }
    try {
        const fs::path root = argv[1];
        recordings(root);
        calibrations(root);
        images(root);
        dvl_lines(root);
        clouds(root);
        compact_tables(root);
        packet_streams(root);
        decoder_streams(root);
        commands(root);
        scenes(root);
    } catch (const std::exception& e) {
        std::cerr << "slv_make_fuzz_seeds: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
