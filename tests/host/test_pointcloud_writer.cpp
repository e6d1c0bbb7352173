// Point-cloud writers and reader (sdk pointcloud/, docs/point-cloud-format.md), without PCL:
// fixed-length headers, round trips through the SDK's reader, checkpoints, the fixed write buffer,
// empty clouds, I/O errors, repair. PCL's reading of the same files: test_pointcloud_pcl.cpp.
#include <catch2/catch.hpp>

#include <csignal>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "pointcloud_test_points.hpp"
#include "slv/pointcloud/cloud_reader.hpp"
#include "slv/pointcloud/cloud_writer.hpp"
#include "temp_dir.hpp"

using namespace slv::pointcloud;
using slv::test::cloud_edge_points;
using slv::test::cloud_test_point;
using slv::test::TempDir;

namespace {

const CloudFormat kFormats[] = {CloudFormat::Ply, CloudFormat::Pcd};

std::string extension(CloudFormat format) { return format == CloudFormat::Ply ? ".ply" : ".pcd"; }

CloudWriterOptions fast_options(std::size_t buffer_bytes = 4096) {
    CloudWriterOptions options;
    options.buffer_bytes = buffer_bytes;
    options.durability = Durability::Flush;
    return options;
}

std::string file_text(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_text(const std::filesystem::path& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << bytes;
}

void append_bytes(const std::filesystem::path& path, std::size_t count) {
    std::ofstream out(path, std::ios::binary | std::ios::app);
    for (std::size_t i = 0; i < count; ++i) out.put(static_cast<char>(0xA5));
}

// Every point of the file equals cloud_test_point(i), in order; returns how many.
std::uint64_t check_test_points(const std::filesystem::path& path) {
    CloudReader reader(path);
    std::uint64_t i = 0;
    for (CloudPoint point; reader.next(point); ++i) {
        if (!bit_equal(point, cloud_test_point(i))) {
            FAIL("point " << i << " of " << path << " differs");
        }
    }
    return i;
}

}  // namespace

TEST_CASE("point cloud: a record is 42 packed little-endian bytes and round-trips bit for bit", "[pointcloud]") {
    std::size_t end = 0;
    for (const auto& field : kCloudFields) {
        CHECK(field.offset == end);
        end += field.size;
    }
    CHECK(end == kCloudRecordBytes);

    CloudPoint p = cloud_test_point(5);
    p.position_m.x() = 1.0;  // 0x3FF0000000000000
    std::uint8_t bytes[kCloudRecordBytes];
    encode_point(p, bytes);
    CHECK(bytes[7] == 0x3F);
    CHECK(bytes[6] == 0xF0);
    CHECK(bytes[0] == 0x00);
    CHECK(bytes[36] == static_cast<std::uint8_t>(p.frame_index));
    CHECK(bytes[40] == p.laser);
    CHECK(bytes[41] == static_cast<std::uint8_t>(p.surface));
    CHECK(bit_equal(decode_point(bytes), p));
    for (const auto& edge : cloud_edge_points()) {
        encode_point(edge, bytes);
        CHECK(bit_equal(decode_point(bytes), edge));
    }

    p.time_us = kMaxExactTimeUs + 1;
    CHECK_THROWS_AS(encode_point(p, bytes), std::invalid_argument);
    CHECK(surface_from_column_class(slv::stripe::ColumnClass::Pipe) == SurfaceClass::Pipe);
    CHECK(surface_from_column_class(slv::stripe::ColumnClass::Seabed) == SurfaceClass::Seabed);
    CHECK(surface_from_column_class(slv::stripe::ColumnClass::None) == SurfaceClass::Unknown);
}

TEST_CASE("point cloud: the header has the same length for every count", "[pointcloud]") {
    const std::vector<std::string> comments{"recording: survey-001.slvrec", "world frame: ENU"};
    for (const auto format : kFormats) {
        const std::string empty = cloud_header(format, 0, comments);
        const std::string full = cloud_header(format, std::numeric_limits<std::uint64_t>::max(), comments);
        CHECK(empty.size() == full.size());
        CHECK(empty.size() < 1024);
        const CloudHeader parsed = parse_cloud_header(full, "test");
        CHECK(parsed.format == format);
        CHECK(parsed.point_count == std::numeric_limits<std::uint64_t>::max());
        CHECK(parsed.header_bytes == full.size());
        REQUIRE(parsed.comments.size() == 5);
        CHECK(parsed.comments[0] == kCloudSignature);
        CHECK(parsed.comments[3] == comments[0]);
        CHECK(parse_cloud_header(cloud_header(format, 123, {}), "test").point_count == 123);
        const std::vector<std::string> bad{"two\nlines"};
        CHECK_THROWS_AS(cloud_header(format, 0, bad), std::invalid_argument);
        const std::vector<std::string> huge{std::string(kMaxHeaderBytes, 'x')};
        CHECK_THROWS_AS(cloud_header(format, 0, huge), std::invalid_argument);
    }
    // The default headers fit in one 512-byte sector (docs/point-cloud-format.md).
    CHECK(cloud_header(CloudFormat::Ply, 0, {}).size() <= 512);
    CHECK(cloud_header(CloudFormat::Pcd, 0, {}).size() <= 512);
    CHECK_THROWS_AS(parse_cloud_header("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n", "t"),
                    std::runtime_error);
    CHECK_THROWS_AS(parse_cloud_header("ply\nformat binary_little_endian 1.0\nelement vertex", "t"), std::runtime_error);
}

TEST_CASE("point cloud: every field round-trips through the SDK's reader, both formats", "[pointcloud]") {
    TempDir dir("slv_cloud");
    for (const auto format : kFormats) {
        const auto path = dir / ("cloud" + extension(format));
        std::vector<CloudPoint> points = cloud_edge_points();
        for (std::uint64_t i = 0; i < 1000; ++i) points.push_back(cloud_test_point(i));
        CloudWriterOptions options = fast_options();
        options.comments = {"recording: test.slvrec"};
        {
            auto writer = open_cloud_writer(path, options);
            CHECK(writer->format() == format);
            writer->add(points);
            writer->close();
            CHECK(writer->points_checkpointed() == points.size());
        }
        const CloudFileInfo info = inspect_cloud_file(path);
        CHECK(info.consistent());
        CHECK(info.header.format == format);
        CHECK(info.header.point_count == points.size());
        CHECK(info.file_bytes == info.header.header_bytes + points.size() * kCloudRecordBytes);
        CHECK(info.header.comments.back() == "recording: test.slvrec");
        const auto back = read_cloud_file(path);
        REQUIRE(back.size() == points.size());
        for (std::size_t i = 0; i < points.size(); ++i) {
            INFO("point " << i);
            CHECK(bit_equal(back[i], points[i]));
        }
    }
}

TEST_CASE("point cloud: the write buffer has a fixed size whatever the number of points", "[pointcloud]") {
    TempDir dir("slv_cloud");
    for (const auto format : kFormats) {
        const auto path = dir / ("big" + extension(format));
        CloudFileWriter writer(path, format, fast_options(10'000));
        const std::size_t capacity = writer.buffer_capacity_bytes();
        CHECK(capacity == (10'000 / kCloudRecordBytes) * kCloudRecordBytes);
        constexpr std::uint64_t kPoints = 250'000;
        bool bounded = true;
        for (std::uint64_t i = 0; i < kPoints; ++i) {
            writer.add(cloud_test_point(i));
            bounded = bounded && writer.buffer_used_bytes() < capacity && writer.buffer_capacity_bytes() == capacity;
        }
        CHECK(bounded);
        // A full buffer is a checkpoint: the file claims all but the points still buffered.
        CHECK(writer.points_checkpointed() == kPoints - writer.buffer_used_bytes() / kCloudRecordBytes);
        CHECK(inspect_cloud_file(path).header.point_count == writer.points_checkpointed());
        writer.close();
        CHECK(writer.buffer_capacity_bytes() == capacity);
        CHECK(check_test_points(path) == kPoints);
    }
    CHECK(CloudFileWriter(dir / "tiny.ply", CloudFormat::Ply, fast_options(1)).buffer_capacity_bytes() ==
          kCloudRecordBytes);
}

TEST_CASE("point cloud: the file claims exactly the checkpointed points", "[pointcloud]") {
    TempDir dir("slv_cloud");
    for (const auto format : kFormats) {
        const auto path = dir / ("cp" + extension(format));
        CloudWriterOptions options = fast_options(1 << 20);
        options.checkpoint_every_points = 100;
        options.durability = Durability::Sync;
        CloudFileWriter writer(path, format, options);
        CHECK(inspect_cloud_file(path).consistent());  // a valid empty cloud from the start
        for (std::uint64_t i = 0; i < 250; ++i) writer.add(cloud_test_point(i));
        CHECK(writer.points_added() == 250);
        CHECK(writer.points_checkpointed() == 200);  // every 100 points
        CloudFileInfo info = inspect_cloud_file(path);
        CHECK(info.header.point_count == 200);
        CHECK(info.consistent());
        CHECK(check_test_points(path) == 200);
        writer.checkpoint();
        CHECK(writer.points_checkpointed() == 250);
        CHECK(check_test_points(path) == 250);
        writer.checkpoint();  // nothing new: nothing changes
        writer.close();
        writer.close();  // idempotent
        CHECK(check_test_points(path) == 250);
        CHECK_THROWS_AS(writer.add(cloud_test_point(0)), std::logic_error);
    }
}

TEST_CASE("point cloud: an empty cloud is a valid file", "[pointcloud]") {
    TempDir dir("slv_cloud");
    for (const auto format : kFormats) {
        const auto path = dir / ("empty" + extension(format));
        {
            auto writer = open_cloud_writer(path, fast_options());
            writer->close();
        }
        const auto info = inspect_cloud_file(path);
        CHECK(info.consistent());
        CHECK(info.header.point_count == 0);
        CHECK(info.file_bytes == info.header.header_bytes);
        CHECK(read_cloud_file(path).empty());
    }
}

TEST_CASE("point cloud: the destructor closes the file with its last points", "[pointcloud]") {
    TempDir dir("slv_cloud");
    const auto path = dir / "dtor.pcd";
    {
        PcdCloudWriter writer(path, fast_options());
        for (std::uint64_t i = 0; i < 77; ++i) writer.add(cloud_test_point(i));
    }
    CHECK(inspect_cloud_file(path).consistent());
    CHECK(check_test_points(path) == 77);
}

TEST_CASE("point cloud: MultiCloudWriter writes the same points to PLY and PCD", "[pointcloud]") {
    TempDir dir("slv_cloud");
    MultiCloudWriter writer;
    writer.attach(open_cloud_writer(dir / "a.ply", fast_options()));
    writer.attach(open_cloud_writer(dir / "a.PCD", fast_options()));
    CHECK(writer.size() == 2);
    for (std::uint64_t i = 0; i < 500; ++i) writer.add(cloud_test_point(i));
    writer.checkpoint();
    CHECK(writer.points_checkpointed() == 500);
    writer.close();
    CHECK(check_test_points(dir / "a.ply") == 500);
    CHECK(check_test_points(dir / "a.PCD") == 500);
    CHECK(inspect_cloud_file(dir / "a.PCD").header.format == CloudFormat::Pcd);
}

TEST_CASE("point cloud: unwritable paths and full disks give errors that say what to do", "[pointcloud]") {
    TempDir dir("slv_cloud");
    const auto message_of = [](auto&& make) -> std::string {
        try {
            make();
        } catch (const CloudFileError& e) {
            return e.what();
        }
        return "(no CloudFileError)";
    };
    const std::string missing = message_of([&] { PlyCloudWriter w(dir / "no-such-dir" / "x.ply"); });
    CHECK_THAT(missing, Catch::Contains("cannot create PLY file") && Catch::Contains("no-such-dir/x.ply") &&
                            Catch::Contains("No such file or directory") &&
                            Catch::Contains("check that the output directory exists"));
    std::filesystem::create_directory(dir / "dir.pcd");
    const std::string directory = message_of([&] { PcdCloudWriter w(dir / "dir.pcd"); });
    CHECK_THAT(directory, Catch::Contains("Is a directory") && Catch::Contains("give a file name"));
    const std::string full = message_of([&] { PlyCloudWriter w("/dev/full"); });
    CHECK_THAT(full, Catch::Contains("No space left on device") && Catch::Contains("free disk space"));
    CHECK_THROWS_WITH(open_cloud_writer(dir / "x.xyz"), Catch::Contains("name the file .ply or .pcd"));
    CHECK_THROWS_AS(inspect_cloud_file(dir / "absent.ply"), std::runtime_error);
}

TEST_CASE("point cloud: a disk that fills mid-run leaves the last checkpoint and says so", "[pointcloud]") {
    TempDir dir("slv_cloud");
    const auto path = dir / "limited.ply";
    int fds[2];
    REQUIRE(::pipe(fds) == 0);
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
        // The child: a file-size limit stands in for a full disk (EFBIG instead of ENOSPC).
        ::close(fds[0]);
        std::signal(SIGXFSZ, SIG_IGN);
        const rlimit limit{20'000, 20'000};
        ::setrlimit(RLIMIT_FSIZE, &limit);
        std::string message = "(no error)";
        try {
            CloudWriterOptions options = fast_options(42 * 50);
            PlyCloudWriter writer(path, options);
            for (std::uint64_t i = 0; i < 100'000; ++i) writer.add(cloud_test_point(i));
        } catch (const CloudFileError& e) {
            message = e.what();
        } catch (...) {
            message = "(another exception)";
        }
        [[maybe_unused]] const auto n = ::write(fds[1], message.data(), message.size());
        ::_exit(0);
    }
    ::close(fds[1]);
    std::string message;
    char chunk[512];
    for (ssize_t n; (n = ::read(fds[0], chunk, sizeof chunk)) > 0;) message.append(chunk, static_cast<std::size_t>(n));
    ::close(fds[0]);
    int status = 0;
    ::waitpid(pid, &status, 0);
    CHECK(WIFEXITED(status));
    CHECK_THAT(message, Catch::Contains("writing points to") && Catch::Contains("File too large") &&
                            Catch::Contains("The file holds the") && Catch::Contains("repair_cloud_file"));
    const auto info = inspect_cloud_file(path);
    // The limit allows (20000 - header) / 42 points: the checkpoints of 50 below it are all there.
    const std::uint64_t fit = (20'000 - info.header.header_bytes) / kCloudRecordBytes;
    CHECK(info.header.point_count == fit / 50 * 50);
    CHECK(message.find("holds the " + std::to_string(info.header.point_count) + " points") != std::string::npos);
    CHECK(check_test_points(path) == info.header.point_count);
    CHECK(repair_cloud_file(path).points_after == info.header.point_count);
    CHECK(inspect_cloud_file(path).consistent());
}

TEST_CASE("point cloud: repair truncates a cut checkpoint and lowers an over-claiming count", "[pointcloud]") {
    TempDir dir("slv_cloud");
    for (const auto format : kFormats) {
        const auto path = dir / ("r" + extension(format));
        {
            CloudFileWriter writer(path, format, fast_options());
            for (std::uint64_t i = 0; i < 300; ++i) writer.add(cloud_test_point(i));
        }
        CHECK_FALSE(repair_cloud_file(path).changed());  // a consistent file stays as it is

        // A checkpoint cut short: bytes of points the header does not claim.
        append_bytes(path, 3 * kCloudRecordBytes + 17);
        CloudFileInfo info = inspect_cloud_file(path);
        CHECK_FALSE(info.consistent());
        CHECK_FALSE(info.truncated());
        CHECK(info.trailing_bytes == 3 * kCloudRecordBytes + 17);
        CHECK(check_test_points(path) == 300);  // the reader ignores them
        CloudRepair repair = repair_cloud_file(path);
        CHECK(repair.points_after == 300);
        CHECK(repair.bytes_removed == 3 * kCloudRecordBytes + 17);
        CHECK(inspect_cloud_file(path).consistent());

        // A file cut inside its data (not what a process crash leaves): the header over-claims.
        const auto header_bytes = info.header.header_bytes;
        std::filesystem::resize_file(path, header_bytes + 123 * kCloudRecordBytes + 5);
        CHECK(inspect_cloud_file(path).truncated());
        CHECK_THROWS_WITH(CloudReader(path), Catch::Contains("repair_cloud_file"));
        repair = repair_cloud_file(path);
        CHECK(repair.points_claimed_before == 300);
        CHECK(repair.points_after == 123);
        CHECK(repair.bytes_removed == 5);
        info = inspect_cloud_file(path);
        CHECK(info.consistent());
        CHECK(info.header.header_bytes == header_bytes);
        CHECK(info.header.comments.size() == 3);
        CHECK(check_test_points(path) == 123);
    }
    std::ofstream(dir / "junk.ply") << "not a cloud";
    CHECK_THROWS_AS(repair_cloud_file(dir / "junk.ply"), std::runtime_error);
    CHECK(file_text(dir / "junk.ply") == "not a cloud");
}

TEST_CASE("point cloud: a PCD header with two WIDTH lines is refused, and repair leaves no such file", "[pointcloud][robustness]") {
    TempDir dir("slv_cloud_dup");
    const auto path = dir / "dup.pcd";
    {
        PcdCloudWriter writer(path, fast_options());
        for (std::uint64_t i = 0; i < 3; ++i) writer.add(cloud_test_point(i));
        writer.close();
    }
    std::string bytes = file_text(path);
    // A second WIDTH line claiming 5 points, before the first: PCL trusts the last, a repair the first.
    const std::size_t width = bytes.find("WIDTH");
    REQUIRE(width != std::string::npos);
    bytes.insert(width, "WIDTH 5\n");
    write_text(path, bytes);
    CHECK_THROWS_WITH(inspect_cloud_file(path), Catch::Contains("dup.pcd") && Catch::Contains("two WIDTH lines"));
    CHECK_THROWS_WITH(repair_cloud_file(path), Catch::Contains("two WIDTH lines"));
    CHECK(file_text(path) == bytes);  // untouched
}

TEST_CASE("point cloud: a count near 2^64 is an over-claim, not an overflow", "[pointcloud][robustness]") {
    TempDir dir("slv_cloud_huge");
    const auto path = dir / "huge.ply";
    {
        PlyCloudWriter writer(path, fast_options());
        for (std::uint64_t i = 0; i < 2; ++i) writer.add(cloud_test_point(i));
        writer.close();
    }
    std::string bytes = file_text(path);
    const std::size_t count = bytes.find("element vertex ");
    REQUIRE(count != std::string::npos);
    const std::size_t field = count + std::string("element vertex ").size();
    // 2^64 / 42 rounded up: times 42 it wraps to a small number of bytes.
    const std::string hostile = "439208192231179801";
    bytes.replace(field, kCountFieldWidth, std::string(kCountFieldWidth - hostile.size(), ' ') + hostile);
    write_text(path, bytes);
    const CloudFileInfo info = inspect_cloud_file(path);
    CHECK(info.truncated());
    CHECK(info.stored_points == 2);
    CHECK(info.trailing_bytes == 0);  // claimed * 42 wrapped to 26 bytes: "58 trailing bytes" before
    CHECK_THROWS_WITH(CloudReader(path), Catch::Contains("claims 439208192231179801 points but holds 2"));
    const CloudRepair repair = repair_cloud_file(path);
    CHECK(repair.points_after == 2);
    CHECK(read_cloud_file(path).size() == 2);
}
