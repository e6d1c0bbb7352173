#include "slv/tools/output_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

namespace slv::tools {

namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const char* step, int error) {
    throw std::runtime_error("cannot " + std::string(step) + " " + path.string() + ": " + std::strerror(error));
}

}  // namespace

void write_text_file(const std::filesystem::path& path, std::string_view text) {
    // C stdio rather than ofstream: errno is set at each step, so the reason can be reported.
    errno = 0;
    std::FILE* file = std::fopen(path.c_str(), "wb");
    if (file == nullptr) fail(path, "create", errno);
    const std::size_t written = text.empty() ? 0 : std::fwrite(text.data(), 1, text.size(), file);
    if (written != text.size()) {
        const int error = errno;
        std::fclose(file);
        fail(path, "write", error);
    }
    // A full disk often shows only here: the bytes above may still sit in the buffer.
    if (std::fflush(file) != 0) {
        const int error = errno;
        std::fclose(file);
        fail(path, "write", error);
    }
    if (std::fclose(file) != 0) fail(path, "close", errno);
}

int finish_output(int status, const char* tool) {
    errno = 0;
    if (std::fflush(stdout) == 0 && std::ferror(stdout) == 0) return status;
    const int error = errno;
    std::fprintf(stderr, "%s: cannot write the standard output: %s\n", tool, error != 0 ? std::strerror(error) : "write error");
    return status == 0 ? 1 : status;
}

}  // namespace slv::tools
