#include "temp_dir.hpp"

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <system_error>

#include <unistd.h>

namespace slv::test {

TempDir::TempDir(const std::string& prefix) {
    static std::atomic<unsigned> counter{0};
    const auto base = std::filesystem::temp_directory_path();
    const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
    // The pid and a counter keep concurrent test processes and repeated calls apart.
    for (int attempt = 0; attempt < 100; ++attempt) {
        std::filesystem::path candidate = base / (prefix + "_" + std::to_string(::getpid()) + "_" +
                                                  std::to_string(counter++) + "_" + std::to_string(stamp));
        std::error_code ec;
        if (std::filesystem::create_directory(candidate, ec)) {
            path_ = std::move(candidate);
            return;
        }
    }
    throw std::runtime_error("TempDir: cannot create a directory under " + base.string());
}

TempDir::~TempDir() {
    std::error_code ec;  // best effort: a destructor must not throw
    std::filesystem::remove_all(path_, ec);
}

}  // namespace slv::test
