#include "host_table_storage.hpp"

#include "host_files.hpp"

namespace slv::board::mps2 {

void HostTableStorage::init(const char* laser1_path, const char* laser2_path) {
    paths_[0] = laser1_path;
    paths_[1] = laser2_path;
}

StorageStatus HostTableStorage::read_table(int laser, std::span<std::uint8_t> out, std::size_t& size) {
    if (laser < 0 || laser > 1 || paths_[laser] == nullptr) {
        return StorageStatus::Empty;
    }
    HostFile file;
    if (!file.open(paths_[laser], HostFile::Mode::ReadBinary)) {
        return StorageStatus::Empty;
    }
    const long length = file.length();
    if (length < 0) {
        return StorageStatus::Error;
    }
    if (static_cast<std::size_t>(length) > out.size()) {
        return StorageStatus::TooLarge;
    }
    if (file.read(out.first(static_cast<std::size_t>(length))) != length) {
        return StorageStatus::Error;
    }
    size = static_cast<std::size_t>(length);
    return StorageStatus::Ok;
}

StorageStatus HostTableStorage::write_table(int laser, std::span<const std::uint8_t> bytes) {
    if (laser < 0 || laser > 1 || paths_[laser] == nullptr) {
        return StorageStatus::Error;
    }
    HostFile file;
    if (!file.open(paths_[laser], HostFile::Mode::WriteBinary) || !file.write(bytes)) {
        return StorageStatus::Error;
    }
    return StorageStatus::Ok;
}

}  // namespace slv::board::mps2
