// libFuzzer target: a point-cloud file (PLY or PCD of the SDK's layout): inspected, read, repaired
// and read again, as slv-cloud --repair and slv-evaluate do. After a repair the file must read
// back whole: a repair that leaves an inconsistent file is a bug, and aborts.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <exception>

#include "fuzz_input_file.hpp"
#include "slv/pointcloud/cloud_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const slv::fuzz::InputFile file(data, size, ".cloud");
    try {
        const auto info = slv::pointcloud::inspect_cloud_file(file.path());
        if (info.consistent()) {
            (void)slv::pointcloud::read_cloud_file(file.path());
        }
    } catch (const std::exception&) {
    }
    bool repaired = false;
    try {
        (void)slv::pointcloud::repair_cloud_file(file.path());
        repaired = true;
    } catch (const std::exception&) {
    }
    if (repaired) {
        try {
            const auto info = slv::pointcloud::inspect_cloud_file(file.path());
            if (!info.consistent() || slv::pointcloud::read_cloud_file(file.path()).size() != info.header.point_count) {
                std::abort();
            }
        } catch (const std::exception&) {
            std::abort();
        }
    }
    return 0;
}
