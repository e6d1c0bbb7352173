#pragma once
// Host files through semihosting (QEMU -semihosting-config enable=on, or a debugger on a board):
// what the QEMU port reads frames and tables from. No C library: the calls go straight to the host.
#include <cstddef>
#include <cstdint>
#include <span>

namespace slv::board::mps2 {

class HostFile {
public:
    enum class Mode : std::uint8_t { ReadBinary, WriteBinary };

    HostFile() = default;
    HostFile(const HostFile&) = delete;
    HostFile& operator=(const HostFile&) = delete;
    ~HostFile() { close(); }

    bool open(const char* path, Mode mode);
    void close();
    [[nodiscard]] bool is_open() const { return handle_ >= 0; }
    // Bytes read (fewer at the end of the file), or -1 on an error.
    long read(std::span<std::uint8_t> out);
    // True if every byte was written.
    bool write(std::span<const std::uint8_t> bytes);
    bool seek(std::uint32_t position);
    // The file's length, or -1.
    long length();

private:
    long handle_ = -1;
};

// The program's command line as the host gives it (SYS_GET_CMDLINE): argv[0] then the arguments,
// separated by spaces. Splits it in place into at most `max_args` words; returns their count.
int host_command_line(char* buffer, std::size_t capacity, const char** args, int max_args);

}  // namespace slv::board::mps2
