// Recordings (sdk recording/, docs/recording.md): round trip of every record type, the ground-truth
// sidecar, and damage: cuts at every byte, a flipped byte anywhere, garbage, unknown types, absurd
// lengths. The reader must never crash, and must lose no more than the damaged record.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "slv/calibration/calibration_file.hpp"
#include "slv/evaluation/stripe_score.hpp"
#include "slv/navigation/pose/navigation_input.hpp"
#include "slv/pointcloud/cloud_writer.hpp"
#include "slv/reconstruction/recording_cloud.hpp"
#include "slv/recording/crc32.hpp"
#include "slv/recording/recording_reader.hpp"
#include "slv/recording/recording_writer.hpp"
#include "temp_dir.hpp"

using namespace slv::recording;

namespace {

using Bytes = std::vector<std::uint8_t>;

const std::filesystem::path kDvlLines = std::filesystem::path(SLV_REFERENCE_DIR) / "vectors" / "dvl-a50.txt";

// The device lines of the DVL vector file (comments and blank lines dropped), each with the LF the
// device sends.
std::vector<std::string> real_dvl_lines() {
    std::ifstream in(kDvlLines);
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) {
        if (line.empty() || line[0] == '#') continue;
        lines.push_back(line + "\n");
    }
    return lines;
}

Bytes read_bytes(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return Bytes(std::istreambuf_iterator<char>(in), {});
}

void write_bytes(const std::filesystem::path& path, const Bytes& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

// Deterministic pixels (a small LCG), so that frames differ and contain every byte value.
Bytes pixels(std::size_t count, std::uint32_t seed) {
    Bytes out(count);
    for (auto& p : out) {
        seed = seed * 1664525u + 1013904223u;
        p = static_cast<std::uint8_t>(seed >> 24);
    }
    return out;
}

constexpr std::int64_t t0 = kSimulatorEpochUs;

// A small recording: metadata, 3 frames of 16 x 8, the DVL lines interleaved, an End.
void write_small_recording(const std::filesystem::path& path) {
    RecordingWriter writer(path);
    RecordingMetadata meta;
    meta.creator = "test_recording";
    meta.clock_source = kClockSimulated;
    meta.scene = {{"preset", "straight-pipe"}, {"seed", 42}};
    writer.write_metadata(t0, meta);
    const auto lines = real_dvl_lines();
    std::size_t next_line = 0;
    for (std::uint32_t i = 0; i < 3; ++i) {
        const std::int64_t start = t0 + 1000 + 50'000 * std::int64_t{i};
        writer.write_frame(start, 1000, i, 16, 8, pixels(16 * 8, i + 1));
        for (int k = 0; k < 2 && next_line < lines.size(); ++k, ++next_line) {
            writer.write_dvl_line(start + 10'000 + 4'000 * k, lines[next_line]);
        }
    }
    writer.finish();
}

// The records of a file, as (offset, type, payload) for comparisons.
struct Seen {
    std::uint64_t offset;
    std::uint16_t type;
    Bytes payload;
    bool operator==(const Seen&) const = default;
};

std::vector<Seen> seen(const std::vector<Record>& records) {
    std::vector<Seen> out;
    for (const Record& r : records) out.push_back({r.offset, r.type, r.payload});
    return out;
}

std::uint64_t record_end(const Record& r) { return r.offset + kRecordHeaderSize + r.payload.size() + kRecordTrailerSize; }

}  // namespace

TEST_CASE("CRC-32 is the IEEE one", "[recording]") {
    const std::string check = "123456789";
    CHECK(crc32({reinterpret_cast<const std::uint8_t*>(check.data()), check.size()}) == 0xCBF43926u);
    CHECK(crc32({}) == 0u);
}

TEST_CASE("A recording round-trips metadata, frames and DVL lines verbatim", "[recording]") {
    slv::test::TempDir dir("slv_recording");
    const auto path = dir / "small.slvrec";
    write_small_recording(path);

    RecordingReader reader(path);
    CHECK(reader.has_file_header());
    CHECK(reader.kind() == FileKind::Recording);
    CHECK(reader.format_version() == 1);
    std::vector<Record> records;
    while (auto r = reader.next()) records.push_back(std::move(*r));
    CHECK(reader.damage().empty());
    CHECK(reader.complete());
    REQUIRE(reader.end().has_value());
    CHECK(reader.end()->frame_count == 3);

    REQUIRE(records.size() >= 5);
    REQUIRE(records.front().is(RecordType::Metadata));
    const RecordingMetadata meta = decode_metadata(records.front());
    CHECK(meta.creator == "test_recording");
    CHECK(meta.clock_source == kClockSimulated);
    CHECK(meta.software_version == "0.1.0");
    CHECK(meta.scene.at("preset") == "straight-pipe");
    CHECK(slv::calibration::same_calibration(meta.calibration, slv::calibration::default_calibration()));
    CHECK(decode_metadata_json(records.front()).at("clock").at("unit") == "microseconds");

    const auto lines = real_dvl_lines();
    REQUIRE(lines.size() >= 6);
    std::vector<FrameRecord> frames;
    std::vector<DvlLineRecord> dvl;
    for (const Record& r : records) {
        if (r.is(RecordType::Frame)) frames.push_back(decode_frame(r));
        if (r.is(RecordType::DvlLine)) dvl.push_back(decode_dvl_line(r));
    }
    REQUIRE(frames.size() == 3);
    for (std::uint32_t i = 0; i < 3; ++i) {
        CHECK(frames[i].frame_index == i);
        CHECK(frames[i].exposure_start_us == t0 + 1000 + 50'000 * std::int64_t{i});
        CHECK(frames[i].exposure_duration_us == 1000);
        CHECK(frames[i].width == 16);
        CHECK(frames[i].height == 8);
        CHECK(frames[i].pixels == pixels(16 * 8, i + 1));
    }
    REQUIRE(dvl.size() == 6);
    for (std::size_t k = 0; k < dvl.size(); ++k) CHECK(dvl[k].line == lines[k]);
    CHECK(dvl[1].receive_time_us == t0 + 1000 + 14'000);
    CHECK(records.back().is(RecordType::End));
}

TEST_CASE("A full-size frame round-trips", "[recording]") {
    slv::test::TempDir dir("slv_recording");
    const auto path = dir / "big.slvrec";
    const Bytes image = pixels(1280 * 1024, 7);
    {
        RecordingWriter writer(path);
        writer.write_frame(t0, 800, kNoFrameIndex, 1280, 1024, image);
    }  // the destructor finishes the file
    const ReadResult result = read_all_records(path);
    CHECK(result.complete);
    REQUIRE(result.records.size() == 2);
    const FrameRecord frame = decode_frame(result.records[0]);
    CHECK(frame.frame_index == kNoFrameIndex);
    CHECK(frame.pixels == image);
}

TEST_CASE("Ground truth travels in a sidecar of the same framing", "[recording]") {
    slv::test::TempDir dir("slv_recording");
    const auto path = dir / "small.slvgt";
    {
        RecordingWriter writer(path, FileKind::GroundTruth);
        RecordingMetadata meta;
        meta.creator = "test_recording";
        meta.scene = {{"recording", "small.slvrec"}};
        writer.write_metadata(t0, meta);
        for (std::uint32_t i = 0; i < 3; ++i) {
            writer.write_ground_truth(t0 + 1000 + 50'000 * std::int64_t{i}, i,
                                      {{"lateral_mm", 1.5 * i}, {"points", {{1.0, 2.0, 450.25}}}});
        }
        writer.finish();
    }
    RecordingReader reader(path);
    CHECK(reader.kind() == FileKind::GroundTruth);
    std::vector<GroundTruthRecord> truths;
    while (auto r = reader.next()) {
        if (r->is(RecordType::Metadata)) CHECK(decode_metadata_json(*r).at("content") == "ground truth");
        if (r->is(RecordType::GroundTruth)) truths.push_back(decode_ground_truth(*r));
    }
    CHECK(reader.complete());
    REQUIRE(truths.size() == 3);
    CHECK(truths[2].frame_index == 2);
    CHECK(truths[2].timestamp_us == t0 + 101'000);
    CHECK(truths[2].truth.at("lateral_mm") == 3.0);
    CHECK(truths[1].truth.at("points")[0][2] == 450.25);
    REQUIRE(reader.end().has_value());
    CHECK(reader.end()->ground_truth_count == 3);
}

TEST_CASE("A recording cut at any byte yields every record before the cut", "[recording]") {
    slv::test::TempDir dir("slv_recording");
    write_small_recording(dir / "full.slvrec");
    const Bytes full = read_bytes(dir / "full.slvrec");
    const std::vector<Record> all = read_all_records(dir / "full.slvrec").records;
    REQUIRE(all.size() == 11);

    for (std::size_t cut = 0; cut < full.size(); ++cut) {
        INFO("cut at " << cut);
        const auto path = dir / "cut.slvrec";
        write_bytes(path, Bytes(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(cut)));
        ReadResult result;
        REQUIRE_NOTHROW(result = read_all_records(path));
        std::vector<Record> expected;
        for (const Record& r : all)
            if (record_end(r) <= cut) expected.push_back(r);
        CHECK(seen(result.records) == seen(expected));
        CHECK_FALSE(result.complete);
        const bool at_boundary = cut == 0 || cut == kFileHeaderSize ||
                                 std::any_of(all.begin(), all.end(), [&](const Record& r) { return record_end(r) == cut; });
        CHECK(result.damage.empty() == at_boundary);
    }
}

TEST_CASE("A flipped byte anywhere loses at most the record that holds it", "[recording]") {
    slv::test::TempDir dir("slv_recording");
    write_small_recording(dir / "full.slvrec");
    const Bytes full = read_bytes(dir / "full.slvrec");
    const std::vector<Record> all = read_all_records(dir / "full.slvrec").records;

    for (std::size_t at = 0; at < full.size(); ++at) {
        INFO("flipped byte " << at);
        Bytes damaged = full;
        damaged[at] ^= 0x5A;
        const auto path = dir / "flip.slvrec";
        write_bytes(path, damaged);
        ReadResult result;
        REQUIRE_NOTHROW(result = read_all_records(path));
        std::vector<Record> expected;
        for (const Record& r : all)
            if (at < r.offset || at >= record_end(r)) expected.push_back(r);
        CHECK(seen(result.records) == seen(expected));
        CHECK(result.damage.size() == 1);
        CHECK_FALSE(result.complete);
        if (at >= kFileHeaderSize && !result.damage.empty()) {
            // Reported where the damaged record starts.
            const auto hit = std::find_if(all.begin(), all.end(), [&](const Record& r) { return at < record_end(r); });
            CHECK(result.damage[0].offset == hit->offset);
        }
    }
}

TEST_CASE("Garbage before and after a recording is skipped and reported", "[recording]") {
    slv::test::TempDir dir("slv_recording");
    write_small_recording(dir / "full.slvrec");
    const Bytes full = read_bytes(dir / "full.slvrec");
    const std::vector<Record> all = read_all_records(dir / "full.slvrec").records;

    // Garbage with sync words in it, so that the scan has false starts to reject.
    Bytes garbage = pixels(3000, 99);
    for (std::size_t i = 0; i + 4 < garbage.size(); i += 97) {
        std::copy(kRecordSync.begin(), kRecordSync.end(), garbage.begin() + static_cast<std::ptrdiff_t>(i));
    }
    Bytes damaged = garbage;
    damaged.insert(damaged.end(), full.begin(), full.end());
    damaged.insert(damaged.end(), garbage.begin(), garbage.end());
    write_bytes(dir / "wrapped.slvrec", damaged);

    const ReadResult result = read_all_records(dir / "wrapped.slvrec");
    REQUIRE(result.records.size() == all.size());
    for (std::size_t i = 0; i < all.size(); ++i) {
        CHECK(result.records[i].offset == all[i].offset + garbage.size());
        CHECK(result.records[i].payload == all[i].payload);
    }
    REQUIRE(result.damage.size() == 2);
    CHECK(result.damage[0].kind == DamageKind::MissingFileHeader);
    CHECK(result.damage[0].offset == 0);
    CHECK(result.damage[0].bytes_skipped == garbage.size() + kFileHeaderSize);
    CHECK(result.damage[1].offset == garbage.size() + full.size());
    CHECK(result.damage[1].bytes_skipped == garbage.size());
    CHECK(result.end.has_value());
    CHECK_FALSE(result.complete);
}

TEST_CASE("Records of unknown types are passed over by readers that do not know them", "[recording]") {
    slv::test::TempDir dir("slv_recording");
    const auto path = dir / "future.slvrec";
    {
        RecordingWriter writer(path);
        writer.write_dvl_line(t0, "{\"type\": \"velocity\"}\n");
        const Bytes packet = pixels(40, 3);
        writer.write_record(200, t0 + 5, {packet}, 0x0001);
        writer.write_dvl_line(t0 + 10, "wrz,0.120\n");
        writer.finish();
    }
    const ReadResult result = read_all_records(path);
    CHECK(result.complete);
    REQUIRE(result.records.size() == 4);
    CHECK(result.records[1].type == 200);
    CHECK(result.records[1].flags == 1);
    CHECK(result.records[1].payload == pixels(40, 3));
    CHECK(decode_dvl_line(result.records[2]).line == "wrz,0.120\n");
}

TEST_CASE("A corrupted length never makes the reader allocate beyond the limit", "[recording]") {
    slv::test::TempDir dir("slv_recording");
    write_small_recording(dir / "full.slvrec");
    const Bytes full = read_bytes(dir / "full.slvrec");
    const std::vector<Record> all = read_all_records(dir / "full.slvrec").records;

    // A header with a valid header CRC but a 4 GiB length, inserted before the second record.
    const auto huge = encode_record_header({static_cast<std::uint16_t>(RecordType::Frame), 0, 0xFFFFFFF0u, t0});
    // One within the limit (60 MiB) but far beyond the end of the file.
    const auto long_one = encode_record_header({static_cast<std::uint16_t>(RecordType::Frame), 0, 60u << 20, t0});
    Bytes damaged(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(all[1].offset));
    damaged.insert(damaged.end(), huge.begin(), huge.end());
    damaged.insert(damaged.end(), long_one.begin(), long_one.end());
    damaged.insert(damaged.end(), full.begin() + static_cast<std::ptrdiff_t>(all[1].offset), full.end());
    write_bytes(dir / "huge.slvrec", damaged);

    const ReadResult result = read_all_records(dir / "huge.slvrec");
    CHECK(result.records.size() == all.size());
    REQUIRE(result.damage.size() == 2);
    CHECK(result.damage[0].kind == DamageKind::LengthTooLarge);
    CHECK(result.damage[0].offset == all[1].offset);
    CHECK(result.damage[1].kind == DamageKind::TruncatedRecord);
    CHECK(result.damage[1].offset == all[1].offset + kRecordHeaderSize);
    CHECK_FALSE(result.complete);
    CHECK_FALSE(result.damage[0].describe().empty());
}

TEST_CASE("A newer format version is refused, an empty file is damage", "[recording]") {
    slv::test::TempDir dir("slv_recording");
    write_small_recording(dir / "full.slvrec");
    Bytes bytes = read_bytes(dir / "full.slvrec");
    bytes[8] = 2;  // format version, little endian; the header's CRC made to match
    const std::uint32_t crc = crc32(std::span<const std::uint8_t>(bytes).first(12));
    for (int i = 0; i < 4; ++i) bytes[12 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(crc >> (8 * i));
    write_bytes(dir / "v2.slvrec", bytes);
    CHECK_THROWS_WITH(RecordingReader(dir / "v2.slvrec"), Catch::Contains("this build reads version 1"));

    write_bytes(dir / "empty.slvrec", {});
    const ReadResult empty = read_all_records(dir / "empty.slvrec");
    CHECK(empty.records.empty());
    CHECK_FALSE(empty.complete);
    CHECK_THROWS_WITH(RecordingReader(dir / "absent.slvrec"), Catch::Contains("cannot open"));
}

TEST_CASE("The writer refuses a frame whose pixels do not match its size", "[recording]") {
    slv::test::TempDir dir("slv_recording");
    RecordingWriter writer(dir / "w.slvrec");
    CHECK_THROWS(writer.write_frame(t0, 1000, 0, 16, 8, pixels(10, 1)));
    writer.finish();
    CHECK_THROWS(writer.write_dvl_line(t0, "late\n"));
}

TEST_CASE("A damaged full-size frame is lost alone, the records after it are read", "[recording]") {
    slv::test::TempDir dir("slv_recording");
    const auto path = dir / "frames.slvrec";
    {
        RecordingWriter writer(path);
        for (std::uint32_t i = 0; i < 3; ++i) {
            writer.write_frame(t0 + 50'000 * std::int64_t{i}, 1000, i, 1280, 1024, pixels(1280 * 1024, i));
        }
        writer.write_dvl_line(t0 + 120'000, "wrp,49056.809,0.41,0.15,1.23,0.4,53.9,13.0,19.3,0*de\r\n");
        writer.finish();
    }
    Bytes bytes = read_bytes(path);
    const std::size_t record_size = kRecordHeaderSize + kFramePayloadHeaderSize + 1280 * 1024 + kRecordTrailerSize;
    bytes[kFileHeaderSize + record_size + 700'000] ^= 0x01;  // a pixel of frame 1
    write_bytes(path, bytes);
    const ReadResult result = read_all_records(path);
    REQUIRE(result.records.size() == 4);
    CHECK(decode_frame(result.records[0]).frame_index == 0);
    CHECK(decode_frame(result.records[1]).frame_index == 2);
    CHECK(decode_frame(result.records[1]).pixels == pixels(1280 * 1024, 2));
    CHECK(decode_dvl_line(result.records[2]).line.ends_with("*de\r\n"));
    REQUIRE(result.damage.size() == 1);
    CHECK(result.damage[0].kind == DamageKind::PayloadCrcMismatch);
    CHECK(result.damage[0].offset == kFileHeaderSize + record_size);
    CHECK(result.damage[0].bytes_skipped == record_size);
    CHECK_FALSE(result.complete);
}

// ---- hostile input (issue 9) -----------------------------------------------------------------

namespace {

// A recording of `good` DVL lines with, before every one of the first `bad` of them, a plausible
// header (valid header CRC) claiming a payload that runs to the end of the file, its CRC wrong.
struct HostileFile {
    Bytes bytes;
    std::vector<std::string> lines;  // the good records' payloads, in order
};

HostileFile many_plausible_bad_headers(std::size_t good, std::size_t bad) {
    HostileFile file;
    std::vector<std::uint8_t> header(kFileMagic.begin(), kFileMagic.end());
    put_u16(header, kFormatVersion);
    put_u16(header, static_cast<std::uint16_t>(FileKind::Recording));
    put_u32(header, crc32(header));
    file.bytes = header;
    std::vector<std::size_t> bad_at;
    for (std::size_t i = 0; i < good; ++i) {
        if (i < bad) {
            bad_at.push_back(file.bytes.size());
            file.bytes.resize(file.bytes.size() + kRecordHeaderSize);  // filled in below
        }
        const std::string line = "wrz," + std::to_string(i) + ",0.1,0.2,y,1.3,0.004,1e-07;0;1.4;0;1.2;0;0.2;0;1e+09,7,8,9\r\n" +
                                 std::string(1000, 'x');  // a longer payload makes re-reading visible
        file.lines.push_back(line);
        const auto record_header = encode_record_header(
            {static_cast<std::uint16_t>(RecordType::DvlLine), 0, static_cast<std::uint32_t>(line.size()), t0 + std::int64_t(i)});
        Crc32 crc;
        crc.update(record_header);
        crc.update({reinterpret_cast<const std::uint8_t*>(line.data()), line.size()});
        file.bytes.insert(file.bytes.end(), record_header.begin(), record_header.end());
        file.bytes.insert(file.bytes.end(), line.begin(), line.end());
        put_u32(file.bytes, crc.value());
    }
    for (const std::size_t at : bad_at) {
        const auto length = static_cast<std::uint32_t>(file.bytes.size() - at - kRecordHeaderSize - kRecordTrailerSize);
        const auto plausible = encode_record_header({static_cast<std::uint16_t>(RecordType::Frame), 0, length, t0});
        std::copy(plausible.begin(), plausible.end(), file.bytes.begin() + static_cast<std::ptrdiff_t>(at));
    }
    return file;
}

}  // namespace

TEST_CASE("Resynchronisation stays linear: 1,000 plausible bad headers cost a few reads of the file", "[recording][robustness]") {
    const HostileFile file = many_plausible_bad_headers(3000, 1000);
    RecordingReader reader(std::span<const std::uint8_t>(file.bytes), "hostile.slvrec");
    std::vector<std::string> delivered;
    while (auto record = reader.next()) delivered.push_back(decode_dvl_line(*record).line);
    CHECK(delivered == file.lines);
    REQUIRE(reader.damage().size() == 1000);
    for (const Damage& d : reader.damage()) {
        CHECK(d.kind == DamageKind::PayloadCrcMismatch);
        CHECK(d.bytes_skipped == kRecordHeaderSize);
    }
    // Re-reading each bad header's claimed payload (the old way) costs ~500 times the file.
    INFO("bytes read " << reader.bytes_read() << " for a file of " << file.bytes.size());
    CHECK(reader.bytes_read() <= 4 * file.bytes.size());
}

TEST_CASE("An intact recording is read exactly once", "[recording][robustness]") {
    const HostileFile file = many_plausible_bad_headers(200, 0);
    RecordingReader reader(std::span<const std::uint8_t>(file.bytes), "clean.slvrec");
    std::size_t records = 0;
    while (reader.next()) ++records;
    CHECK(records == 200);
    CHECK(reader.damage().empty());
    CHECK(reader.bytes_read() == file.bytes.size());
}

TEST_CASE("Checking candidate records by register checkpoints agrees with the direct CRC", "[recording][robustness]") {
    const Bytes bytes = pixels(5000, 7);
    for (const auto& [begin, end] :
         std::vector<std::pair<std::size_t, std::size_t>>{{0, 0}, {0, 5000}, {17, 18}, {129, 4097}, {3000, 4999}}) {
        const std::uint32_t at_begin = crc32_register_update(0, std::span<const std::uint8_t>(bytes).first(begin));
        const std::uint32_t at_end = crc32_register_update(0, std::span<const std::uint8_t>(bytes).first(end));
        CHECK(crc32_between(at_begin, at_end, end - begin) == crc32(std::span<const std::uint8_t>(bytes).subspan(begin, end - begin)));
    }
}

TEST_CASE("A file of another kind is refused, not read as an empty recording", "[recording][robustness]") {
    slv::test::TempDir dir("slv_recording");
    slv::calibration::write_calibration(dir / "calibration.json", slv::calibration::default_calibration());
    CHECK_THROWS_WITH(RecordingReader(dir / "calibration.json"),
                      Catch::Contains("calibration.json") && Catch::Contains("not an SLV recording") && Catch::Contains("no header magic"));

    // A sidecar where a recording belongs (and the reverse): the file header's kind tells them apart.
    {
        RecordingWriter truth(dir / "run.slvgt", FileKind::GroundTruth);
        truth.finish(t0);
        RecordingWriter recording(dir / "run.slvrec");
        recording.finish(t0);
    }
    CHECK_THROWS_WITH(RecordingReader(dir / "run.slvgt", FileKind::Recording),
                      Catch::Contains("run.slvgt") && Catch::Contains("is a ground-truth sidecar"));
    CHECK_THROWS_WITH(RecordingReader(dir / "run.slvrec", FileKind::GroundTruth),
                      Catch::Contains("run.slvrec") && Catch::Contains("not a ground-truth sidecar"));
    CHECK_NOTHROW(RecordingReader(dir / "run.slvrec", FileKind::Recording));

    // A recording cut inside its file header is still a (damaged) recording.
    Bytes cut = read_bytes(dir / "run.slvrec");
    cut.resize(5);
    write_bytes(dir / "cut.slvrec", cut);
    const ReadResult result = read_all_records(dir / "cut.slvrec");
    CHECK(result.records.empty());
    CHECK(result.damage.size() == 1);
}

TEST_CASE("An End record with a short payload is damage, and the records around it are read", "[recording][robustness]") {
    slv::test::TempDir dir("slv_recording");
    const auto path = dir / "short_end.slvrec";
    {
        RecordingWriter writer(path);
        writer.write_dvl_line(t0, "before\n");
        const Bytes short_end(12, 0);
        writer.write_record(static_cast<std::uint16_t>(RecordType::End), t0 + 1, {short_end});
        writer.write_dvl_line(t0 + 2, "after\n");
        writer.finish();
    }
    ReadResult result;
    REQUIRE_NOTHROW(result = read_all_records(path));
    REQUIRE(result.records.size() == 3);  // two lines, the writer's own End
    CHECK(decode_dvl_line(result.records[0]).line == "before\n");
    CHECK(decode_dvl_line(result.records[1]).line == "after\n");
    CHECK(result.records[2].is(RecordType::End));
    REQUIRE(result.damage.size() == 1);
    CHECK(result.damage[0].kind == DamageKind::MalformedEnd);
    CHECK(result.damage[0].bytes_skipped == kRecordHeaderSize + 12 + kRecordTrailerSize);
    CHECK(result.end.has_value());
    CHECK_FALSE(result.complete);
}

TEST_CASE("Metadata nested 200,000 levels deep is refused with a message, not a stack overflow", "[recording][robustness]") {
    const std::size_t depth = 200'000;
    const std::string text = R"({"format":"slv-recording-metadata","scene":)" + std::string(depth, '[') + std::string(depth, ']') + "}";
    Record record;
    record.type = static_cast<std::uint16_t>(RecordType::Metadata);
    record.offset = 16;
    record.payload.assign(text.begin(), text.end());
    CHECK_THROWS_WITH(decode_metadata(record),
                      Catch::Contains("offset 16") && Catch::Contains("nested deeper than 64") && Catch::Contains("scene"));
}

TEST_CASE("A frame stamped near INT64_MAX is refused before its mid-exposure is computed", "[recording][robustness]") {
    slv::test::TempDir dir("slv_recording");
    const auto path = dir / "late.slvrec";
    {
        RecordingWriter writer(path);
        writer.write_frame(std::numeric_limits<std::int64_t>::max() - 100, 1'000'000, 0, 4, 2, pixels(8, 1));
        writer.write_frame(t0, 1000, 1, 4, 2, pixels(8, 2));
        writer.finish();
    }
    const ReadResult result = read_all_records(path);
    REQUIRE(result.records.size() == 3);
    // The error names the file the record came from, not just its offset.
    CHECK_THROWS_WITH(decode_frame(result.records[0]), Catch::Contains("out of range") && Catch::Contains("late.slvrec: record at offset"));
    const FrameRecord frame = decode_frame(result.records[1]);
    CHECK(mid_exposure_us(frame) == t0 + 500);
}

TEST_CASE("A failed write names the file and the system's reason", "[recording][robustness]") {
    RecordingWriter writer("/dev/full");
    CHECK_THROWS_WITH(writer.write_frame(t0, 1000, 0, 1024, 1024, pixels(1024 * 1024, 1)),
                      Catch::Contains("/dev/full") && Catch::Contains("No space left on device"));
}

TEST_CASE("The cloud and navigation jobs refuse a sidecar given as the recording", "[recording][robustness]") {
    slv::test::TempDir dir("slv_recording");
    {
        RecordingWriter truth(dir / "run.slvgt", FileKind::GroundTruth);
        truth.finish(t0);
    }
    slv::pointcloud::MultiCloudWriter writer;
    CHECK_THROWS_WITH(slv::reconstruction::recording_to_cloud(dir / "run.slvgt", {}, writer),
                      Catch::Contains("run.slvgt") && Catch::Contains("is a ground-truth sidecar"));
    CHECK_THROWS_WITH(slv::navigation::read_navigation_input(dir / "run.slvgt"),
                      Catch::Contains("run.slvgt") && Catch::Contains("is a ground-truth sidecar"));
}

TEST_CASE("A sidecar's true pose and stripe points are checked before they are used", "[recording][robustness]") {
    const nlohmann::json identity = {{0.0, -1.0, 0.0, 10.0}, {1.0, 0.0, 0.0, 20.0}, {0.0, 0.0, 1.0, 30.0}, {0.0, 0.0, 0.0, 1.0}};
    const Eigen::Isometry3d pose = slv::reconstruction::true_camera_pose({{"T_world_cam", identity}}, "gt.slvgt: frame 3");
    CHECK(pose.translation().isApprox(Eigen::Vector3d(10.0, 20.0, 30.0)));

    const auto refused = [](const nlohmann::json& truth) {
        try {
            (void)slv::reconstruction::true_camera_pose(truth, "gt.slvgt: frame 3");
        } catch (const std::runtime_error& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    CHECK_THAT(refused(nlohmann::json::object()), Catch::StartsWith("gt.slvgt: frame 3: no T_world_cam"));
    CHECK_THAT(refused({{"T_world_cam", {{1.0, 0.0, 0.0, 0.0}}}}), Catch::Contains("not 4 rows"));
    nlohmann::json scaled = identity;
    scaled[0][1] = -2.0;  // a rotation scaled by 2 along one axis would stretch the frame's points
    CHECK_THAT(refused({{"T_world_cam", scaled}}), Catch::Contains("not a rigid transform"));
    nlohmann::json text = identity;
    text[2][3] = "30";
    CHECK_THAT(refused({{"T_world_cam", text}}), Catch::Contains("T_world_cam[2][3] is \"30\", not a finite number"));
    nlohmann::json projective = identity;
    projective[3][0] = 0.5;
    CHECK_THAT(refused({{"T_world_cam", projective}}), Catch::Contains("not a rigid transform"));

    // Stripe points: one length for laser, u and v, lasers 1 or 2; other columns are ignored.
    const nlohmann::json points = {{"points", {{"laser", {1, 2, 2}}, {"u", {3.4, 4.6, 99.0}}, {"v", {7.0, 8.0, 9.0}}}}};
    const auto rows = slv::evaluation::truth_stripe_rows(points, 10, "gt.slvgt: frame 3");
    CHECK(rows[0][3] == std::vector<double>{7.0});
    CHECK(rows[1][5] == std::vector<double>{8.0});
    nlohmann::json longer_u = points;
    longer_u["points"]["u"].push_back(1.0);
    CHECK_THROWS_WITH(slv::evaluation::truth_stripe_rows(longer_u, 10, "gt.slvgt: frame 3"),
                      Catch::StartsWith("gt.slvgt: frame 3: points.u has 4 entries, points.laser 3"));
    nlohmann::json laser_three = points;
    laser_three["points"]["laser"][0] = 3;
    CHECK_THROWS_WITH(slv::evaluation::truth_stripe_rows(laser_three, 10, "f"), Catch::Contains("points.laser[0] is 3, not 1 or 2"));
}
