// The compact table uploaded in chunks (protocol/table_upload.hpp) through the device's dispatcher:
// chunks of several sizes give the same table as loading it directly, and the extractor the same
// result; out-of-order, overlapping and oversize chunks, a wrong CRC, a truncated or refused table
// each get their own status and leave the table in use as it was. Same source on host and M7.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "golden_io.hpp"
#include "slv/checksum/crc32.hpp"
#include "slv/protocol/command_dispatcher.hpp"
#include "slv/protocol/table_upload.hpp"
#include "slv/stripe/extractor.hpp"

using namespace slv;
using namespace slv::protocol;
using triangulation::CompactSheetTable;

namespace {

std::vector<std::uint8_t> golden_bytes(const std::string& name) {
    std::string text;
    REQUIRE(test::golden::read_text(std::string(SLV_GOLDEN_DIR) + "/" + name, text));
    return std::vector<std::uint8_t>(text.begin(), text.end());
}

bool same_table(const CompactSheetTable& a, const CompactSheetTable& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

struct Device {
    std::unique_ptr<TableReceiver> receiver = std::make_unique<TableReceiver>();
    std::unique_ptr<CompactSheetTable[]> tables = std::make_unique<CompactSheetTable[]>(2);
    DeviceState state;
    Device() {
        state.receiver = receiver.get();
        state.tables[0] = &tables[0];
        state.tables[1] = &tables[1];
    }
    Reply send(const Command& command) {
        std::array<std::uint8_t, kMaxCommandPayload> payload{};
        const std::size_t n = encode_command(command, payload);
        REQUIRE(n > 0);
        std::array<std::uint8_t, kMaxReplyPayload> out{};
        std::uint8_t type = 0;
        const std::size_t m = handle_packet(static_cast<std::uint8_t>(command.type), std::span(payload.data(), n), 0, state, out, type);
        REQUIRE(m > 0);
        Reply reply;
        REQUIRE(decode_reply(type, std::span(out.data(), m), reply) == PayloadProblem::None);
        return reply;
    }
    Reply begin(std::uint8_t laser, std::size_t total, std::uint32_t crc) {
        Command c;
        c.type = CommandType::TableBegin;
        c.table_begin = TableBeginCommand{laser, static_cast<std::uint32_t>(total), crc};
        return send(c);
    }
    Reply chunk(std::size_t offset, std::span<const std::uint8_t> bytes) {
        REQUIRE(bytes.size() <= kMaxChunkBytes);
        auto c = std::make_unique<Command>();
        c->type = CommandType::TableChunk;
        c->table_chunk.offset = static_cast<std::uint32_t>(offset);
        c->table_chunk.length = static_cast<std::uint16_t>(bytes.size());
        std::copy(bytes.begin(), bytes.end(), c->table_chunk.bytes);
        return send(*c);
    }
    Reply commit(std::uint8_t laser) {
        Command c;
        c.type = CommandType::TableCommit;
        c.table_commit.laser = laser;
        return send(c);
    }
    // Bytes from `offset` on in full chunks; all must be taken.
    void chunks(std::size_t offset, std::span<const std::uint8_t> bytes) {
        for (std::size_t at = 0; at < bytes.size(); at += kMaxChunkBytes) {
            REQUIRE(chunk(offset + at, bytes.subspan(at, std::min(kMaxChunkBytes, bytes.size() - at))).status == ReplyStatus::Ok);
        }
    }
    // A whole upload in chunks of `chunk_bytes`; the commit's reply.
    Reply upload(std::uint8_t laser, const std::vector<std::uint8_t>& bytes, std::size_t chunk_bytes, std::uint32_t crc) {
        REQUIRE(begin(laser, bytes.size(), crc).status == ReplyStatus::Ok);
        for (std::size_t at = 0; at < bytes.size(); at += chunk_bytes) {
            const std::size_t n = std::min(chunk_bytes, bytes.size() - at);
            const Reply reply = chunk(at, std::span(bytes.data() + at, n));
            REQUIRE(reply.status == ReplyStatus::Ok);
            REQUIRE(reply.upload_progress.received == at + n);
        }
        return commit(laser);
    }
};

void check_upload_refused(const Reply& reply, UploadStatus status) {
    CHECK(reply.status == ReplyStatus::Refused);
    CHECK(reply.upload == status);
    CHECK(reply.reason_length > 0);
}

}  // namespace

TEST_CASE("table upload: chunks of any size give the table loaded directly", "[protocol][triangulation]") {
    const std::vector<std::uint8_t> bytes = golden_bytes("triangulation_laser1.table");
    REQUIRE(bytes.size() <= kMaxTableBytes);
    auto direct = std::make_unique<CompactSheetTable>();
    REQUIRE(triangulation::load_table(bytes.data(), bytes.size(), *direct) == triangulation::CompactTableProblem::None);
    const std::uint32_t crc = checksum::crc32(bytes);
    for (std::size_t chunk_bytes : {kMaxChunkBytes, std::size_t{500}, std::size_t{97}, std::size_t{12}}) {
        INFO("chunks of " << chunk_bytes);
        Device device;
        const Reply reply = device.upload(0, bytes, chunk_bytes, crc);
        REQUIRE(reply.status == ReplyStatus::Ok);
        CHECK(reply.upload_progress.received == bytes.size());
        CHECK(reply.upload_progress.total == bytes.size());
        CHECK(same_table(device.tables[0], *direct));
        CHECK(device.state.table_changed[0]);
        CHECK_FALSE(device.state.table_changed[1]);
        CHECK_FALSE(device.receiver->active());
    }
    // One byte a chunk, straight into the receiver (32 k commands through the dispatcher are slow on QEMU).
    auto receiver = std::make_unique<TableReceiver>();
    auto tables = std::make_unique<CompactSheetTable[]>(2);
    CompactSheetTable* const in_use[2] = {&tables[0], &tables[1]};
    REQUIRE(receiver->begin(0, static_cast<std::uint32_t>(bytes.size()), crc) == UploadStatus::Ok);
    for (std::size_t at = 0; at < bytes.size(); ++at) {
        REQUIRE(receiver->chunk(static_cast<std::uint32_t>(at), std::span(bytes.data() + at, 1)) == UploadStatus::Ok);
    }
    REQUIRE(receiver->commit(0, in_use) == UploadStatus::Ok);
    CHECK(same_table(tables[0], *direct));
}

TEST_CASE("table upload: bad chunks, a wrong CRC and refused tables leave the table in use", "[protocol][triangulation]") {
    const std::vector<std::uint8_t> bytes1 = golden_bytes("triangulation_laser1.table");
    const std::vector<std::uint8_t> bytes2 = golden_bytes("triangulation_laser2.table");
    const std::uint32_t crc1 = checksum::crc32(bytes1);
    Device device;
    // Laser 1's table in use: every failure below must leave it so.
    REQUIRE(device.upload(0, bytes1, kMaxChunkBytes, crc1).status == ReplyStatus::Ok);
    auto in_use = std::make_unique<CompactSheetTable>(device.tables[0]);
    device.state.table_changed[0] = false;
    const auto unchanged = [&] { return same_table(device.tables[0], *in_use) && !device.state.table_changed[0]; };

    // Chunks and commits without a begin.
    check_upload_refused(device.chunk(0, std::span(bytes1.data(), 16)), UploadStatus::NotStarted);
    check_upload_refused(device.commit(0), UploadStatus::NotStarted);
    // Sizes a table cannot have.
    check_upload_refused(device.begin(0, 0, crc1), UploadStatus::BadTotalSize);
    check_upload_refused(device.begin(0, 27, crc1), UploadStatus::BadTotalSize);
    check_upload_refused(device.begin(0, kMaxTableBytes + 1, crc1), UploadStatus::BadTotalSize);
    CHECK(unchanged());

    // Out of order, overlapping, oversize: each refused, the upload goes on from where it was.
    REQUIRE(device.begin(0, bytes1.size(), crc1).status == ReplyStatus::Ok);
    REQUIRE(device.chunk(0, std::span(bytes1.data(), 100)).status == ReplyStatus::Ok);
    check_upload_refused(device.chunk(101, std::span(bytes1.data() + 101, 50)), UploadStatus::OutOfOrder);
    check_upload_refused(device.chunk(99, std::span(bytes1.data() + 99, 50)), UploadStatus::Overlap);
    check_upload_refused(device.chunk(0, std::span(bytes1.data(), 100)), UploadStatus::Overlap);
    check_upload_refused(device.commit(0), UploadStatus::Incomplete);
    device.chunks(100, std::span(bytes1.data() + 100, bytes1.size() - 100 - 10));
    const std::vector<std::uint8_t> past_end(11, 0);
    check_upload_refused(device.chunk(bytes1.size() - 10, past_end), UploadStatus::Oversize);
    check_upload_refused(device.commit(1), UploadStatus::BadLaser);
    Reply reply = device.chunk(bytes1.size() - 10, std::span(bytes1.data() + bytes1.size() - 10, 10));
    REQUIRE(reply.status == ReplyStatus::Ok);
    CHECK(reply.upload_progress.received == bytes1.size());
    CHECK(unchanged());  // nothing is in use before the commit
    REQUIRE(device.commit(0).status == ReplyStatus::Ok);
    CHECK(same_table(device.tables[0], *in_use));
    device.state.table_changed[0] = false;

    // A byte damaged in transit: the CRC of the begin does not match, and the upload has ended.
    std::vector<std::uint8_t> damaged = bytes1;
    damaged[5000] ^= 0x01;
    check_upload_refused(device.upload(0, damaged, kMaxChunkBytes, crc1), UploadStatus::WrongCrc);
    CHECK_FALSE(device.receiver->active());
    check_upload_refused(device.commit(0), UploadStatus::NotStarted);
    CHECK(unchanged());

    // Damaged before it was sent (CRC of the damaged bytes): the loader refuses it, and says why.
    reply = device.upload(0, damaged, kMaxChunkBytes, checksum::crc32(damaged));
    check_upload_refused(reply, UploadStatus::TableRefused);
    CHECK(device.receiver->table_problem() == triangulation::CompactTableProblem::BadChecksum);
    CHECK(std::string(reply.reason, reply.reason_length) == triangulation::describe(triangulation::CompactTableProblem::BadChecksum));
    CHECK(unchanged());

    // Truncated: fewer bytes than its header's nodes (the transfer's own CRC matches them).
    const std::vector<std::uint8_t> truncated(bytes1.begin(), bytes1.end() - 12);
    check_upload_refused(device.upload(0, truncated, 97, checksum::crc32(truncated)), UploadStatus::TableRefused);
    CHECK(device.receiver->table_problem() == triangulation::CompactTableProblem::BadSize);
    CHECK(unchanged());

    // Laser 2's table offered as laser 1's.
    check_upload_refused(device.upload(0, bytes2, kMaxChunkBytes, checksum::crc32(bytes2)), UploadStatus::WrongTableLaser);
    CHECK(unchanged());

    // A begin abandons an unfinished upload; then a good upload of laser 2 goes through.
    REQUIRE(device.begin(1, bytes2.size(), checksum::crc32(bytes2)).status == ReplyStatus::Ok);
    REQUIRE(device.chunk(0, std::span(bytes2.data(), 200)).status == ReplyStatus::Ok);
    reply = device.upload(1, bytes2, 300, checksum::crc32(bytes2));
    REQUIRE(reply.status == ReplyStatus::Ok);
    CHECK(device.state.table_changed[1]);
    auto direct2 = std::make_unique<CompactSheetTable>();
    REQUIRE(triangulation::load_table(bytes2.data(), bytes2.size(), *direct2) == triangulation::CompactTableProblem::None);
    CHECK(same_table(device.tables[1], *direct2));
    CHECK(unchanged());
}

TEST_CASE("table upload: the extractor on uploaded tables gives the result of tables loaded directly", "[protocol][stripe]") {
    const std::string golden_dir = SLV_GOLDEN_DIR;
    std::string expected;
    REQUIRE(test::golden::read_text(golden_dir + "/straight_pipe_noisy.expected", expected));
    stripe::ExtractionSettings settings;
    REQUIRE(test::golden::parse_settings(expected, settings));
    std::string name1, name2;
    REQUIRE(test::golden::parse_tables(expected, name1, name2));
    const std::vector<std::uint8_t> bytes[2] = {golden_bytes(name1), golden_bytes(name2)};
    test::golden::Frame frame;
    REQUIRE(test::golden::read_pgm(golden_dir + "/straight_pipe_noisy.pgm", frame));

    auto direct = std::make_unique<CompactSheetTable[]>(2);
    Device device;
    for (std::uint8_t laser = 0; laser < 2; ++laser) {
        REQUIRE(triangulation::load_table(bytes[laser].data(), bytes[laser].size(), direct[laser]) ==
                triangulation::CompactTableProblem::None);
        REQUIRE(device.upload(laser, bytes[laser], 333, checksum::crc32(bytes[laser])).status == ReplyStatus::Ok);
    }
    auto from_direct = std::make_unique<stripe::StripeExtractor>();
    auto from_upload = std::make_unique<stripe::StripeExtractor>();
    REQUIRE(from_direct->configure(settings, stripe::SheetGeometry{{&direct[0], &direct[1]}}).ok);
    REQUIRE(from_upload->configure(settings, stripe::SheetGeometry{{device.state.tables[0], device.state.tables[1]}}).ok);
    const stripe::FrameResult& a = from_direct->extract(frame.view());
    const stripe::FrameResult& b = from_upload->extract(frame.view());
    REQUIRE(a.status == stripe::FrameStatus::FeaturesFound);
    CHECK(b.status == a.status);
    CHECK(std::memcmp(&a.boundary, &b.boundary, sizeof a.boundary) == 0);
    CHECK(std::memcmp(&a.centroid, &b.centroid, sizeof a.centroid) == 0);
    for (std::size_t k = 0; k < 2; ++k) {
        CHECK(b.stripes[k].status == a.stripes[k].status);
    }
    CHECK(std::memcmp(&a, &b, sizeof a) == 0);
}
