// The host side of the end-to-end test of the firmware (firmware/qemu_image/tests/e2e_survey.sh,
// docs/firmware.md "End to end"):
//   prepare <survey.slvrec> <work dir> <frames>
//       writes the recording's first <frames> frames as PGM files (frame_NNN.pgm), the firmware's
//       case file (case.expected: the SDK's settings from the recording's calibration, table
//       storage in files that do not exist yet) and the host's command bytes (commands.bin):
//       GetDeviceInfo, the upload of both compact tables in chunks with their CRC, SetSetting for
//       every setting the case file cannot carry, three time syncs, StartStreaming (features and
//       profiles)
//   check <work dir> <uart.bin> [--no-upload | --line]
//       decodes UART0's bytes with the SDK's StreamDecoder and checks: the replies; the data
//       packets equal bit for bit what this host build of the shared code encodes from the same
//       frames and tables; the features equal the SDK extraction's; eq. 5 equals the host's
//       fixed point and is within 0.05 mm / 0.01 deg of the SDK's double eq. 5. --no-upload: the
//       run without the upload, whose frames must all be dropped unconfigured (no feature packet)
// Exit status 0 when every check passed, 1 when one failed (each is printed), 2 for bad usage.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "../../firmware/core/frame_extraction.hpp"
#include "../unit/golden_io.hpp"
#include "../unit/protocol_golden.hpp"
#include "slv/calibration/extraction_settings.hpp"
#include "slv/device/command_writer.hpp"
#include "slv/device/stream_decoder.hpp"
#include "slv/extraction/sensor_extractor.hpp"
#include "slv/features/pipe_pose_exact.hpp"
#include "slv/protocol/setting_ids.hpp"
#include "slv/recording/recording_reader.hpp"
#include "slv/recording/records.hpp"
#include "slv/triangulation/compact_table_builder.hpp"
#include "slv/triangulation/exact_sheet_model.hpp"

using namespace slv;
namespace fs = std::filesystem;

namespace {

// The exposure stamps the test gives the firmware (--stamp): the survey 11.6 days into the device clock.
constexpr std::uint64_t kFirstExposureUs = 1'000'000'000'000ull;
constexpr std::uint32_t kFrameIntervalUs = 11'111;
constexpr std::uint32_t kExposureUs = 2'000;
constexpr int kTimeSyncs = 3;
constexpr std::size_t kChunkBytes = 512;

int failures = 0;
void check(bool ok, const std::string& what) {
    std::printf("%s %s\n", ok ? "ok  " : "FAIL", what.c_str());
    failures += ok ? 0 : 1;
}

std::vector<std::uint8_t> read_bytes(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& path, const std::vector<std::uint8_t>& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!out) throw std::runtime_error("cannot write " + path.string());
}

std::string frame_name(int k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%03d.pgm", k);
    return name;
}

// What the work directory holds: the calibration (from the recording) and the frame count.
struct Survey {
    calibration::SensorCalibration calibration = calibration::default_calibration();
    int frames = 0;
};

void write_survey(const fs::path& dir, const nlohmann::json& calibration_json, int frames) {
    std::ofstream out(dir / "survey.json");
    out << nlohmann::json{{"calibration", calibration_json}, {"frames", frames}}.dump(1);
}

// The settings the firmware's case file can carry (tests/unit/golden_io.hpp's list), the rest
// defaulted as the firmware leaves them: what the device runs before any SetSetting.
stripe::ExtractionSettings as_case_file_carries(const stripe::ExtractionSettings& s) {
    stripe::ExtractionSettings d{};
#define SLV_COPY_SETTING(name) d.name = s.name;
    SLV_GOLDEN_SETTINGS(SLV_COPY_SETTING)
#undef SLV_COPY_SETTING
    return d;
}

struct CommandPlan {
    std::vector<std::uint8_t> bytes;
    std::vector<protocol::CommandType> types;  // in order: the replies must answer them so
    std::vector<std::string> settings_set;     // names of the settings sent with SetSetting
};

CommandPlan command_plan(const calibration::ExtractionSetup& setup) {
    CommandPlan plan;
    device::CommandWriter writer;
    auto add = [&](const protocol::Command& c) {
        const auto f = writer.frame(c);
        plan.bytes.insert(plan.bytes.end(), f.begin(), f.end());
        plan.types.push_back(c.type);
    };
    protocol::Command c;
    c.type = protocol::CommandType::GetDeviceInfo;
    add(c);
    for (int laser = 0; laser < 2; ++laser) {
        const auto table = triangulation::serialise(setup.tables[static_cast<std::size_t>(laser)]);
        for (const auto& f : writer.table_upload(laser, table, kChunkBytes)) plan.bytes.insert(plan.bytes.end(), f.begin(), f.end());
        plan.types.push_back(protocol::CommandType::TableBegin);
        for (std::size_t at = 0; at < table.size(); at += kChunkBytes) plan.types.push_back(protocol::CommandType::TableChunk);
        plan.types.push_back(protocol::CommandType::TableCommit);
    }
    const stripe::ExtractionSettings on_device = as_case_file_carries(setup.settings);
    for (const protocol::SettingField& field : protocol::setting_fields()) {
        if (field.get(on_device) == field.get(setup.settings)) continue;
        c.type = protocol::CommandType::SetSetting;
        c.set_setting = {static_cast<std::uint8_t>(field.id), field.get(setup.settings)};
        add(c);
        plan.settings_set.emplace_back(field.name);
    }
    for (int k = 0; k < kTimeSyncs; ++k) {
        c.type = protocol::CommandType::TimeSync;
        c.time_sync.host_sequence = 1000u + static_cast<std::uint32_t>(k);
        add(c);
    }
    c.type = protocol::CommandType::StartStreaming;
    c.start_streaming.streams = protocol::kStreamFeatures | protocol::kStreamProfiles;
    add(c);
    return plan;
}

int prepare(const fs::path& recording_path, const fs::path& dir, int max_frames) {
    fs::create_directories(dir);
    const recording::ReadResult read = recording::read_all_records(recording_path);
    nlohmann::json calibration_json;
    calibration::SensorCalibration calibration = calibration::default_calibration();
    int frames = 0;
    for (const auto& record : read.records) {
        if (record.is(recording::RecordType::Metadata)) {
            calibration = recording::decode_metadata(record).calibration;
            calibration_json = calibration::calibration_to_json(calibration);
        } else if (record.is(recording::RecordType::Frame) && frames < max_frames) {
            const recording::FrameRecord frame = recording::decode_frame(record);
            std::ofstream out(dir / frame_name(frames), std::ios::binary);
            out << "P5 " << frame.width << " " << frame.height << " 255\n";
            out.write(reinterpret_cast<const char*>(frame.pixels.data()), static_cast<std::streamsize>(frame.pixels.size()));
            if (!out) throw std::runtime_error("cannot write " + (dir / frame_name(frames)).string());
            ++frames;
        }
    }
    if (frames < max_frames) throw std::runtime_error(recording_path.string() + ": only " + std::to_string(frames) + " frames");
    write_survey(dir, calibration_json, frames);
    const auto setup = calibration::derive_extraction_setup(calibration.geometry);
    // Table storage: files the upload writes (they must not exist before it).
    fs::remove(dir / "device_laser1.table");
    fs::remove(dir / "device_laser2.table");
    std::string case_text = "# slv end-to-end case: the SDK's settings; tables in the device's storage (written by the upload)\n";
    case_text += "frame golden:" + frame_name(0) + "\ntables device_laser1.table device_laser2.table\n";
    case_text += test::golden::format_settings(setup->settings);
    write_bytes(dir / "case.expected", std::vector<std::uint8_t>(case_text.begin(), case_text.end()));
    // The bytes uploaded, to compare with what the device stores.
    write_bytes(dir / "upload_laser1.table", triangulation::serialise(setup->tables[0]));
    write_bytes(dir / "upload_laser2.table", triangulation::serialise(setup->tables[1]));
    const CommandPlan plan = command_plan(*setup);
    write_bytes(dir / "commands.bin", plan.bytes);
    // Only StartStreaming: the run without the upload.
    protocol::Command start;
    start.type = protocol::CommandType::StartStreaming;
    start.start_streaming.streams = protocol::kStreamFeatures | protocol::kStreamProfiles;
    write_bytes(dir / "commands_no_upload.bin", device::CommandWriter{}.frame(start));
    std::printf("prepared %d frames, tables %zu + %zu bytes, %zu commands (%zu bytes), settings set: %zu\n", frames,
                triangulation::serialised_size(setup->tables[0]), triangulation::serialised_size(setup->tables[1]), plan.types.size(),
                plan.bytes.size(), plan.settings_set.size());
    std::printf("commands %zu\n", plan.types.size());
    return 0;
}

double wrap_deg(double d) {
    while (d > 180.0) d -= 360.0;
    while (d < -180.0) d += 360.0;
    return d;
}

// The survey's PGM frames row by row, as a camera in line streaming hands them out.
class RowCamera final : public board::Camera {
public:
    explicit RowCamera(const std::vector<test::golden::Frame>& frames) : frames_(frames) {}
    board::CameraStatus frame_ready(board::FrameInfo&, image::ImageView&) override { return board::CameraStatus::Error; }
    void release_frame() override {}
    board::CameraStatus row_ready(board::RowView& row) override {
        if (next_ >= frames_.size()) return board::CameraStatus::EndOfStream;
        const test::golden::Frame& f = frames_[next_];
        row.frame = board::FrameInfo{static_cast<std::uint32_t>(next_), 0, 0, f.width, f.height};
        row.v = row_;
        row.pixels = f.view().row(row_);
        if (++row_ == f.height) {
            row_ = 0;
            ++next_;
        }
        return board::CameraStatus::Ready;
    }

private:
    const std::vector<test::golden::Frame>& frames_;
    std::size_t next_ = 0;
    std::uint16_t row_ = 0;
};

int check_run(const fs::path& dir, const fs::path& uart_path, bool no_upload, bool line_streaming) {
    std::ifstream survey_in(dir / "survey.json");
    const nlohmann::json survey = nlohmann::json::parse(survey_in);
    const calibration::SensorCalibration calibration = calibration::parse_calibration(survey.at("calibration"));
    const int frames = survey.at("frames").get<int>();
    const auto setup = calibration::derive_extraction_setup(calibration.geometry);
    const CommandPlan plan = command_plan(*setup);
    const std::vector<std::uint8_t> uart = read_bytes(uart_path);

    // The SDK's decoder, fed in uneven chunks as a host read loop would get them.
    // No time_sync_sent(): under QEMU's -icount the device clock counts instructions, not host
    // time, so host stamps of the exchanges would map nothing real (the mapping's accuracy is
    // tested against a simulated clock, tests/host/test_stream_decoder.cpp).
    device::StreamDecoder decoder;
    std::vector<device::Record> records;
    for (std::size_t at = 0, n = 1; at < uart.size(); at += n, n = n * 7 % 4093 + 1) {
        n = std::min(n, uart.size() - at);
        decoder.feed(std::span(uart).subspan(at, n), 0);
    }
    decoder.finish();
    records = decoder.take();
    const device::DecoderCounters& c = decoder.counters();
    check(c.bytes_skipped == 0 && c.packets_rejected == 0 && c.payloads_refused == 0 && c.unknown_types == 0,
          "decoder: " + std::to_string(uart.size()) + " bytes, none skipped, no packet rejected or refused");

    std::vector<const device::ReplyRecord*> replies;
    std::vector<const device::FeatureRecord*> features;
    std::vector<const device::ProfileRecord*> profiles;
    for (const auto& r : records) {
        if (const auto* p = std::get_if<device::ReplyRecord>(&r)) replies.push_back(p);
        if (const auto* p = std::get_if<device::FeatureRecord>(&r)) features.push_back(p);
        if (const auto* p = std::get_if<device::ProfileRecord>(&r)) profiles.push_back(p);
    }
    if (no_upload) {
        check(replies.size() == 1 && replies[0]->reply.command == protocol::CommandType::StartStreaming &&
                  replies[0]->reply.status == protocol::ReplyStatus::Ok,
              "without the upload: StartStreaming answered Ok");
        // The frame is not extracted, but it goes out: a feature packet saying NotConfigured with
        // the 3D fields absent (and its two empty profiles).
        check(features.size() == 1 && features[0]->packet.frame_status == stripe::FrameStatus::NotConfigured &&
                  !features[0]->packet.pose_present,
              "without the upload: one feature packet, status NotConfigured, 3D fields absent (" +
                  std::to_string(features.size()) + " feature packets)");
        bool empty_profiles = profiles.size() <= 2;
        for (const auto* p : profiles) {
            for (const stripe::ColumnClass column : p->packet.column_class) empty_profiles = empty_profiles && column == stripe::ColumnClass::None;
        }
        check(empty_profiles, "without the upload: at most two profile packets, with no column (" + std::to_string(profiles.size()) + ")");
        return failures == 0 ? 0 : 1;
    }

    // The replies: one for every command, in order, all Ok.
    bool replies_ok = replies.size() == plan.types.size();
    for (std::size_t i = 0; replies_ok && i < replies.size(); ++i) {
        replies_ok = replies[i]->reply.command == plan.types[i] && replies[i]->reply.status == protocol::ReplyStatus::Ok &&
                     replies[i]->header.sequence == i;
        if (!replies_ok) {
            std::printf("reply %zu: %s status %s reason '%.*s'\n", i, describe(replies[i]->reply.command),
                        describe(replies[i]->reply.status), replies[i]->reply.reason_length, replies[i]->reply.reason);
        }
    }
    check(replies_ok, std::to_string(plan.types.size()) + " replies, one per command in order, all Ok (sequence numbers 0.." +
                          std::to_string(plan.types.size() - 1) + ")");
    const std::size_t command_count = plan.types.size();
    for (const auto* r : replies) {
        if (r->reply.command == protocol::CommandType::TableCommit) {
            const int laser = r->reply.upload_progress.laser;
            const auto size = triangulation::serialised_size(setup->tables[static_cast<std::size_t>(laser == 0 ? 0 : 1)]);
            check(r->reply.upload_progress.received == size && r->reply.upload_progress.total == size,
                  "table commit of laser " + std::to_string(laser + 1) + ": all " + std::to_string(size) + " bytes received");
        }
        if (r->reply.command == protocol::CommandType::GetDeviceInfo) {
            check(std::string(r->reply.device_info.serial, r->reply.device_info.serial_length) == "QEMU-MPS2-AN500" &&
                      r->reply.device_info.protocol_version == protocol::kProtocolVersion,
                  "device info: serial QEMU-MPS2-AN500, protocol version 1");
        }
    }
    // Time syncs: each reply names its host sequence, the device stamps receipt then reply, both
    // run forwards from one exchange to the next (commands read in one chunk share a receipt stamp).
    std::vector<const device::ReplyRecord*> syncs;
    for (const auto* r : replies) {
        if (r->reply.command == protocol::CommandType::TimeSync) syncs.push_back(r);
    }
    bool sync_ok = syncs.size() == kTimeSyncs;
    for (std::size_t k = 0; sync_ok && k < syncs.size(); ++k) {
        const protocol::TimeSyncReply& t = syncs[k]->reply.time_sync;
        sync_ok = t.host_sequence == 1000u + k && t.device_receive_us <= t.device_reply_us && t.device_receive_us > 0 &&
                  (k == 0 || (t.device_receive_us >= syncs[k - 1]->reply.time_sync.device_receive_us &&
                              t.device_reply_us > syncs[k - 1]->reply.time_sync.device_reply_us));
        std::printf("time sync %zu: host_sequence %u device_receive_us %llu device_reply_us %llu (reply - receive %llu us)\n", k,
                    t.host_sequence, static_cast<unsigned long long>(t.device_receive_us),
                    static_cast<unsigned long long>(t.device_reply_us),
                    static_cast<unsigned long long>(t.device_reply_us - t.device_receive_us));
    }
    check(sync_ok, "3 time-sync replies: host sequence echoed, receive <= reply, receipts and replies in device time order");

    // The host build of the same shared code on the same frames and tables: the data packets it
    // encodes, byte for byte, after the replies (link sequence numbers continue from them).
    extraction::SensorExtractor sdk(calibration);
    bool same_settings = true;
    for (const protocol::SettingField& field : protocol::setting_fields()) {
        same_settings = same_settings && field.get(sdk.settings()) == field.get(setup->settings);
    }
    check(same_settings, "the SDK extractor runs the settings the device was given");
    const triangulation::ExactSheetModel exact(calibration.geometry);
    features::FeatureCheck feature_check;
    std::vector<std::uint8_t> expected;
    std::vector<protocol::FeaturePacket> expected_features;
    std::uint32_t link_sequence = static_cast<std::uint32_t>(command_count);
    double worst_xyz = 0.0;
    double worst_heading = 0.0;
    int poses = 0;
    int features_found = 0;
    std::vector<std::uint8_t> payload(protocol::kMaxPayloadSize);
    std::vector<test::golden::Frame> pgm(static_cast<std::size_t>(frames));
    for (int k = 0; k < frames; ++k) {
        if (!test::golden::read_pgm((dir / frame_name(k)).string(), pgm[static_cast<std::size_t>(k)])) {
            throw std::runtime_error("cannot read " + frame_name(k));
        }
    }
    // Line streaming (--line): the host build of the line image's extraction on the same rows.
    RowCamera rows(pgm);
    auto line_state = std::make_unique<firmware::LineStreamingState>();
    auto line_extraction = std::make_unique<firmware::LineExtraction>(*line_state);
    if (line_streaming) {
        check(line_extraction->configure(setup->settings, stripe::SheetGeometry{{&setup->tables[0], &setup->tables[1]}}).ok,
              "line streaming: the host build takes the device's settings and tables");
    }
    int tracked = 0, tracked_same_status = 0;
    for (int k = 0; k < frames; ++k) {
        const test::golden::Frame& frame = pgm[static_cast<std::size_t>(k)];
        const stripe::FrameResult& whole = sdk.extract(frame.view());
        protocol::LineMode line_mode = protocol::LineMode::WholeFrame;
        const stripe::FrameResult* result = &whole;
        if (line_streaming) {
            board::FrameInfo info{};
            if (line_extraction->acquire(rows, info) != board::CameraStatus::Ready) throw std::runtime_error("row camera: no frame");
            result = &line_extraction->extract(line_mode);
            std::printf("frame %d: %s; whole frame %s, line %s (track %s, acquisition %s)\n", k, describe(line_mode),
                        describe(whole.status), describe(result->status), describe(line_extraction->last_track()),
                        describe(line_extraction->last_acquire()));
            if (line_mode == protocol::LineMode::Tracked) {
                ++tracked;
                tracked_same_status += result->status == whole.status ? 1 : 0;
            }
        }
        const stripe::FrameResult& r = *result;
        features::FeatureCheckResult verdict{};
        const bool has_features = r.status == stripe::FrameStatus::FeaturesFound;
        features_found += has_features ? 1 : 0;
        if (has_features) {
            verdict = feature_check.check(r.boundary);
        } else {
            feature_check.mark_missing();
        }
        features::PipePoseResult pose{};
        const bool has_pose = test::protocol_golden::camera_pose(r, setup->tables.data(), pose) &&
                              pose.status != features::PipePoseStatus::CoordinateOutOfRange;
        const auto seq = static_cast<std::uint32_t>(k);
        const protocol::FeaturePacket f =
            protocol::make_feature_packet(seq, {kFirstExposureUs + std::uint64_t{seq} * kFrameIntervalUs, kExposureUs}, r,
                                          has_features ? &verdict : nullptr, has_pose ? &pose : nullptr, line_mode);
        expected_features.push_back(f);
        const auto fp = protocol::encode_feature_payload(f, payload);
        test::protocol_golden::append_frame(protocol::PacketType::Feature, link_sequence++, std::span(payload).first(fp.size), expected);
        for (std::uint8_t laser = 0; laser < 2; ++laser) {
            const auto pp = protocol::encode_profile_payload(seq, laser, r.stripes[laser], frame.width, payload);
            test::protocol_golden::append_frame(protocol::PacketType::Profile, link_sequence++, std::span(payload).first(pp.size),
                                                expected);
        }
        if (has_pose && pose.status == features::PipePoseStatus::Ok) {
            const features::ExactPoseResult e = features::exact_pipe_pose(exact, r.boundary);
            if (e.status == features::ExactPoseStatus::Ok) {
                ++poses;
                worst_xyz =
                    std::max({worst_xyz, std::abs(pose.pose.x_mm_q16 / 65536.0 - e.pose.x_mm),
                              std::abs(pose.pose.y_mm_q16 / 65536.0 - e.pose.y_mm), std::abs(pose.pose.z_mm_q16 / 65536.0 - e.pose.z_mm)});
                worst_heading =
                    std::max(worst_heading, std::abs(wrap_deg((pose.pose.heading_rad_q16 / 65536.0 - e.pose.heading_rad) * 180.0 / M_PI)));
            }
        }
    }
    const std::size_t data_at = uart.size() >= expected.size() ? uart.size() - expected.size() : 0;
    check(
        uart.size() >= expected.size() && std::equal(expected.begin(), expected.end(), uart.begin() + static_cast<std::ptrdiff_t>(data_at)),
        "the data packets after the replies equal the host build's " + std::to_string(expected.size()) + " bytes bit for bit");
    check(features.size() == static_cast<std::size_t>(frames) && profiles.size() == 2u * static_cast<std::size_t>(frames),
          std::to_string(frames) + " feature and " + std::to_string(2 * frames) + " profile packets decoded");
    bool same = features.size() == expected_features.size();
    for (std::size_t k = 0; same && k < features.size(); ++k) same = features[k]->packet == expected_features[k];
    check(same, "the decoded features equal the SDK extraction's (statuses, boundary points, centroid, eq. 7, eq. 5 in fixed point)");
    if (!line_streaming) {
        check(features_found >= frames / 2, std::to_string(features_found) + " of " + std::to_string(frames) + " frames have features");
    } else {
        // The moving survey: the first two frames acquire; a frame whose stripes left their windows
        // (the pipe coming into the second laser's view) is Lost and two more acquire; the rest are
        // tracked, each with the whole frame's status. (Measured: 5 of 10 tracked, frame 4 Lost.)
        check(tracked >= frames / 2, "line streaming: " + std::to_string(tracked) + " of " + std::to_string(frames) + " frames tracked");
        check(tracked_same_status == tracked, "line streaming: " + std::to_string(tracked_same_status) + " of " + std::to_string(tracked) +
                                                  " tracked frames have the whole frame's status");
        check(features_found > 0, "line streaming: " + std::to_string(features_found) + " tracked frames have features");
    }
    int device_poses = 0;
    for (const auto* f : features) device_poses += f->packet.pose_present ? 1 : 0;
    check(device_poses == poses && poses > 0, std::to_string(device_poses) + " feature packets carry eq. 5 after the upload");
    char line[200];
    std::snprintf(line, sizeof line,
                  "eq. 5 on the device vs the SDK's double precision: worst |dx|,|dy|,|dz| %.4f mm (< 0.05), |dphi| %.5f deg (< 0.01)",
                  worst_xyz, worst_heading);
    check(worst_xyz < 0.05 && worst_heading < 0.01, line);
    return failures == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        if (argc == 5 && std::strcmp(argv[1], "prepare") == 0) return prepare(argv[2], argv[3], std::stoi(argv[4]));
        if ((argc == 4 || argc == 5) && std::strcmp(argv[1], "check") == 0) {
            const bool no_upload = argc == 5 && std::strcmp(argv[4], "--no-upload") == 0;
            const bool line = argc == 5 && std::strcmp(argv[4], "--line") == 0;
            if (argc == 5 && !no_upload && !line) return 2;
            return check_run(argv[2], argv[3], no_upload, line);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "slv_e2e_device_stream: %s\n", e.what());
        return 1;
    }
    std::fprintf(stderr, "usage: %s prepare <survey.slvrec> <work dir> <frames> | check <work dir> <uart.bin> [--no-upload | --line]\n",
                 argv[0]);
    return 2;
}
