// Example: reads a cloud file of the SDK (PLY or PCD, docs/point-cloud-format.md) back and
// summarises it: the points its header claims, per laser and surface, their extent and time span.
//
//   slv_example_read_cloud CLOUD.ply   (or CLOUD.pcd)
#include <algorithm>
#include <cstdio>
#include <exception>
#include <limits>

#include "slv/pointcloud/cloud_reader.hpp"

using namespace slv;

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s CLOUD.ply|CLOUD.pcd\n", argv[0]);
        return 2;
    }
    try {
        // Streams through a fixed buffer: a cloud of any size reads in bounded memory.
        pointcloud::CloudReader reader(argv[1]);
        if (!reader.info().consistent()) {
            // A writer killed mid-checkpoint leaves bytes after the claimed points; the claimed
            // points are still whole (repair_cloud_file() trims the rest).
            std::printf("note: the file holds bytes beyond the points its header claims\n");
        }
        unsigned long long count = 0, pipe = 0, per_laser[3] = {0, 0, 0};
        Eigen::Vector3d low = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
        Eigen::Vector3d high = -low;
        std::int64_t first_us = std::numeric_limits<std::int64_t>::max(), last_us = std::numeric_limits<std::int64_t>::min();
        pointcloud::CloudPoint p;
        while (reader.next(p)) {
            ++count;
            ++per_laser[std::min<unsigned>(p.laser, 2)];
            if (p.surface == pointcloud::SurfaceClass::Pipe) ++pipe;
            low = low.cwiseMin(p.position_m);
            high = high.cwiseMax(p.position_m);
            first_us = std::min(first_us, p.time_us);
            last_us = std::max(last_us, p.time_us);
        }
        std::printf("%s: %llu points (laser 1: %llu, laser 2: %llu; on the pipe: %llu)\n", argv[1], count, per_laser[1], per_laser[2],
                    pipe);
        if (count > 0) {
            std::printf("extent (m): x %.3f .. %.3f, y %.3f .. %.3f, z %.3f .. %.3f; over %.3f s\n", low.x(), high.x(), low.y(), high.y(),
                        low.z(), high.z(), static_cast<double>(last_us - first_us) * 1e-6);
        }
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
}
