#include "slv/pointcloud/cloud_reader.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

namespace slv::pointcloud {

namespace {

// A header is at most kMaxHeaderBytes when the SDK writes it; foreign headers may be longer.
constexpr std::size_t kHeaderProbeBytes = 64 * 1024;

CloudFileInfo inspect(std::ifstream& in, const std::filesystem::path& path) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    if (ec) throw std::runtime_error("point cloud: cannot read '" + path.string() + "': " + ec.message());
    std::string probe(static_cast<std::size_t>(std::min<std::uintmax_t>(size, kHeaderProbeBytes)), '\0');
    in.read(probe.data(), static_cast<std::streamsize>(probe.size()));
    if (!in) throw std::runtime_error("point cloud: cannot read the header of '" + path.string() + "'");
    CloudFileInfo info;
    info.header = parse_cloud_header(probe, path.string());
    info.file_bytes = size;
    const std::uint64_t data = size >= info.header.header_bytes ? size - info.header.header_bytes : 0;
    info.stored_points = data / kCloudRecordBytes;
    // A claimed count may be any uint64: compare in points, never multiply it.
    info.trailing_bytes =
        info.header.point_count <= info.stored_points ? data - info.header.point_count * std::uint64_t{kCloudRecordBytes} : 0;
    return info;
}

// Replaces the count at the end of the header line that starts with `keyword` by `count`,
// right-aligned in the old count's width (repair only lowers a count, so it fits).
bool set_count(std::string& header, std::string_view keyword, std::uint64_t count) {
    std::size_t line = 0;
    while (line < header.size()) {
        std::size_t end = header.find('\n', line);
        if (end == std::string::npos) end = header.size();
        if (std::string_view(header).substr(line, end - line).starts_with(keyword)) {
            std::size_t last = end;
            if (last > line && header[last - 1] == '\r') --last;
            std::size_t first = last;
            while (first > line + keyword.size() && header[first - 1] >= '0' && header[first - 1] <= '9') --first;
            const std::string digits = std::to_string(count);
            if (first == last || digits.size() > last - first) return false;
            header.replace(first, last - first, std::string(last - first - digits.size(), ' ') + digits);
            return true;
        }
        line = end + 1;
    }
    return false;
}

}  // namespace

CloudFileInfo inspect_cloud_file(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("point cloud: cannot open '" + path.string() + "'");
    return inspect(in, path);
}

CloudReader::CloudReader(const std::filesystem::path& path, std::size_t buffer_bytes)
    : path_(path), in_(path, std::ios::binary) {
    if (!in_) throw std::runtime_error("point cloud: cannot open '" + path.string() + "'");
    info_ = inspect(in_, path);
    if (info_.truncated()) {
        throw std::runtime_error("point cloud: '" + path.string() + "' claims " +
                                 std::to_string(info_.header.point_count) + " points but holds " +
                                 std::to_string(info_.stored_points) + "; repair_cloud_file() keeps those");
    }
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(info_.header.header_bytes));
    buffer_.resize(std::max<std::size_t>(1, buffer_bytes / kCloudRecordBytes) * kCloudRecordBytes);
    remaining_ = info_.header.point_count;
}

bool CloudReader::next(CloudPoint& point) {
    if (remaining_ == 0) return false;
    if (buffer_pos_ == buffer_end_) {
        const std::uint64_t want = std::min<std::uint64_t>(buffer_.size() / kCloudRecordBytes, remaining_) * kCloudRecordBytes;
        in_.read(reinterpret_cast<char*>(buffer_.data()), static_cast<std::streamsize>(want));
        if (static_cast<std::uint64_t>(in_.gcount()) != want) {
            throw std::runtime_error("point cloud: '" + path_.string() + "' ended early (changed while being read?)");
        }
        buffer_pos_ = 0;
        buffer_end_ = static_cast<std::size_t>(want);
    }
    point = decode_point(buffer_.data() + buffer_pos_);
    buffer_pos_ += kCloudRecordBytes;
    --remaining_;
    return true;
}

std::vector<CloudPoint> read_cloud_file(const std::filesystem::path& path) {
    CloudReader reader(path);
    std::vector<CloudPoint> points;
    points.reserve(static_cast<std::size_t>(reader.point_count()));
    for (CloudPoint point; reader.next(point);) points.push_back(point);
    return points;
}

CloudRepair repair_cloud_file(const std::filesystem::path& path) {
    const CloudFileInfo info = inspect_cloud_file(path);
    CloudRepair repair;
    repair.points_claimed_before = info.header.point_count;
    repair.points_after = std::min(info.header.point_count, info.stored_points);
    if (info.consistent()) return repair;

    const auto io_error = [&](const std::string& what) {
        const int error = errno;
        return CloudFileError("point cloud: repairing '" + path.string() + "': " + what + " failed: " +
                              std::strerror(error) + "; check that the file is writable");
    };
    const int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
    if (fd < 0) throw io_error("opening");
    try {
        if (info.truncated() || info.header.counts_differ) {
            // Fewer points than claimed (or a PCD's two counts differ): claim the whole points
            // present, rewriting the count fields in place (the header keeps its length and its
            // comments).
            std::string header(info.header.header_bytes, '\0');
            if (::pread(fd, header.data(), header.size(), 0) != static_cast<ssize_t>(header.size())) {
                throw io_error("reading the header");
            }
            const bool ply = info.header.format == CloudFormat::Ply;
            const bool ok = ply ? set_count(header, "element vertex ", repair.points_after)
                                : set_count(header, "WIDTH ", repair.points_after) &&
                                      set_count(header, "POINTS ", repair.points_after);
            if (!ok) throw std::runtime_error("point cloud: cannot find the point count in '" + path.string() + "'");
            // The rewritten header must claim exactly the points kept, as every reader sees it.
            const CloudHeader rewritten = parse_cloud_header(header, path.string());
            if (rewritten.point_count != repair.points_after || rewritten.counts_differ) {
                throw std::runtime_error("point cloud: repairing '" + path.string() + "': the rewritten header would not claim the " +
                                         std::to_string(repair.points_after) + " points kept; the file is unchanged");
            }
            if (::pwrite(fd, header.data(), header.size(), 0) != static_cast<ssize_t>(header.size())) {
                throw io_error("rewriting the header");
            }
        }
        const std::uint64_t keep = info.header.header_bytes + repair.points_after * std::uint64_t{kCloudRecordBytes};
        if (::ftruncate(fd, static_cast<off_t>(keep)) != 0) throw io_error("truncating");
        if (::fsync(fd) != 0) throw io_error("syncing");
        repair.bytes_removed = info.file_bytes - keep;
    } catch (...) {
        ::close(fd);
        throw;
    }
    if (::close(fd) != 0) throw io_error("closing");
    return repair;
}

}  // namespace slv::pointcloud
