#include "slv/protocol/table_upload.hpp"

#include <cstring>

#include "slv/checksum/crc32.hpp"

namespace slv::protocol {

const char* describe(UploadStatus status) {
    switch (status) {
        case UploadStatus::Ok: return "ok";
        case UploadStatus::NotStarted: return "no table upload in progress (send a begin first)";
        case UploadStatus::BadLaser: return "laser must be 0 or 1, and the commit's laser the begin's";
        case UploadStatus::BadTotalSize: return "total size must be a table header's 28 bytes up to the largest table's";
        case UploadStatus::EmptyChunk: return "a chunk must carry at least one byte";
        case UploadStatus::OutOfOrder: return "chunk starts past the bytes received so far (a chunk is missing)";
        case UploadStatus::Overlap: return "chunk starts before the end of the bytes received so far (already received)";
        case UploadStatus::Oversize: return "chunk runs past the total size given at begin";
        case UploadStatus::Incomplete: return "commit before all bytes of the table arrived";
        case UploadStatus::WrongCrc: return "the bytes received do not have the CRC-32 given at begin";
        case UploadStatus::TableRefused: return "the table loader refused the uploaded table";
        case UploadStatus::WrongTableLaser: return "the uploaded table is the other laser's";
    }
    return "unknown upload status";
}

UploadStatus TableReceiver::begin(std::uint8_t laser, std::uint32_t total_bytes, std::uint32_t crc32) {
    active_ = false;
    table_problem_ = triangulation::CompactTableProblem::None;
    if (laser > 1) return UploadStatus::BadLaser;
    if (total_bytes < triangulation::kCompactTableHeaderBytes || total_bytes > kMaxTableBytes) return UploadStatus::BadTotalSize;
    active_ = true;
    laser_ = laser;
    total_ = total_bytes;
    crc32_ = crc32;
    received_ = 0;
    return UploadStatus::Ok;
}

UploadStatus TableReceiver::chunk(std::uint32_t offset, std::span<const std::uint8_t> bytes) {
    if (!active_) return UploadStatus::NotStarted;
    if (bytes.empty()) return UploadStatus::EmptyChunk;
    if (offset > received_) return UploadStatus::OutOfOrder;
    if (offset < received_) return UploadStatus::Overlap;
    // offset == received_ <= total_, so total_ - offset does not wrap.
    if (bytes.size() > total_ - offset) return UploadStatus::Oversize;
    std::memcpy(bytes_ + offset, bytes.data(), bytes.size());
    received_ += static_cast<std::uint32_t>(bytes.size());
    return UploadStatus::Ok;
}

UploadStatus TableReceiver::commit(std::uint8_t laser, triangulation::CompactSheetTable* const tables[2]) {
    if (!active_) return UploadStatus::NotStarted;
    if (laser != laser_) return UploadStatus::BadLaser;
    if (received_ != total_) return UploadStatus::Incomplete;
    active_ = false;  // from here on the upload ends, whatever the outcome
    if (checksum::crc32(std::span<const std::uint8_t>(bytes_, total_)) != crc32_) return UploadStatus::WrongCrc;
    table_problem_ = triangulation::load_table(bytes_, total_, staging_);
    if (table_problem_ != triangulation::CompactTableProblem::None) return UploadStatus::TableRefused;
    if (staging_.laser != laser_) return UploadStatus::WrongTableLaser;
    if (tables == nullptr || tables[laser_] == nullptr) return UploadStatus::BadLaser;
    *tables[laser_] = staging_;
    return UploadStatus::Ok;
}

}  // namespace slv::protocol
