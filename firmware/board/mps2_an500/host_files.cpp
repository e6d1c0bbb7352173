#include "host_files.hpp"

#include <cstring>

#include "board.h"

namespace slv::board::mps2 {
namespace {

enum : std::uintptr_t {
    kSysOpen = 0x01,
    kSysClose = 0x02,
    kSysWrite = 0x05,
    kSysRead = 0x06,
    kSysSeek = 0x0A,
    kSysFlen = 0x0C,
    kSysGetCmdline = 0x15,
};

long call(std::uintptr_t op, const void* block) {
    return static_cast<long>(slv_board_semihost(op, reinterpret_cast<std::uintptr_t>(block)));
}

}  // namespace

bool HostFile::open(const char* path, Mode mode) {
    close();
    // ISO C fopen modes by index: 1 "rb", 5 "wb".
    const std::uintptr_t block[3] = {reinterpret_cast<std::uintptr_t>(path), mode == Mode::ReadBinary ? 1u : 5u, std::strlen(path)};
    handle_ = call(kSysOpen, block);
    return handle_ >= 0;
}

void HostFile::close() {
    if (handle_ >= 0) {
        const std::uintptr_t block[1] = {static_cast<std::uintptr_t>(handle_)};
        call(kSysClose, block);
        handle_ = -1;
    }
}

long HostFile::read(std::span<std::uint8_t> out) {
    if (handle_ < 0) {
        return -1;
    }
    const std::uintptr_t block[3] = {static_cast<std::uintptr_t>(handle_), reinterpret_cast<std::uintptr_t>(out.data()), out.size()};
    const long not_read = call(kSysRead, block);  // bytes NOT read
    if (not_read < 0 || static_cast<std::size_t>(not_read) > out.size()) {
        return -1;
    }
    return static_cast<long>(out.size()) - not_read;
}

bool HostFile::write(std::span<const std::uint8_t> bytes) {
    if (handle_ < 0) {
        return false;
    }
    const std::uintptr_t block[3] = {static_cast<std::uintptr_t>(handle_), reinterpret_cast<std::uintptr_t>(bytes.data()), bytes.size()};
    return call(kSysWrite, block) == 0;  // bytes NOT written
}

bool HostFile::seek(std::uint32_t position) {
    if (handle_ < 0) {
        return false;
    }
    const std::uintptr_t block[2] = {static_cast<std::uintptr_t>(handle_), position};
    return call(kSysSeek, block) == 0;
}

long HostFile::length() {
    if (handle_ < 0) {
        return -1;
    }
    const std::uintptr_t block[1] = {static_cast<std::uintptr_t>(handle_)};
    return call(kSysFlen, block);
}

int host_command_line(char* buffer, std::size_t capacity, const char** args, int max_args) {
    std::uintptr_t block[2] = {reinterpret_cast<std::uintptr_t>(buffer), capacity};
    if (capacity == 0 || call(kSysGetCmdline, block) != 0) {
        return 0;
    }
    const std::size_t length = block[1] < capacity ? block[1] : capacity - 1;
    buffer[length] = '\0';
    int count = 0;
    char* p = buffer;
    while (*p != '\0' && count < max_args) {
        while (*p == ' ') *p++ = '\0';
        if (*p == '\0') break;
        args[count++] = p;
        while (*p != '\0' && *p != ' ') ++p;
    }
    return count;
}

}  // namespace slv::board::mps2
