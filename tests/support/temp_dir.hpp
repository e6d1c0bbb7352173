#pragma once
// A fresh directory under the system temp dir, removed with its contents on destruction.
#include <filesystem>
#include <string>

namespace slv::test {

class TempDir {
public:
    explicit TempDir(const std::string& prefix = "slv_test");
    ~TempDir();
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;

    [[nodiscard]] const std::filesystem::path& path() const { return path_; }
    [[nodiscard]] std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

private:
    std::filesystem::path path_;
};

}  // namespace slv::test
