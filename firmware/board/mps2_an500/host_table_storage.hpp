#pragma once
// Table storage on QEMU: each laser's stored compact table is a host file (semihosting).
#include "../board.hpp"

namespace slv::board::mps2 {

class HostTableStorage final : public TableStorage {
public:
    // paths[0], paths[1]: laser 1's and laser 2's files (kept by the caller; nullptr: none stored).
    void init(const char* laser1_path, const char* laser2_path);
    StorageStatus read_table(int laser, std::span<std::uint8_t> out, std::size_t& size) override;
    StorageStatus write_table(int laser, std::span<const std::uint8_t> bytes) override;

private:
    const char* paths_[2] = {nullptr, nullptr};
};

}  // namespace slv::board::mps2
