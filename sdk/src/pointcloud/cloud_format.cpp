#include "slv/pointcloud/cloud_format.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>

#include "slv/pointcloud/cloud_point.hpp"

namespace slv::pointcloud {

namespace {

// What every file says about its fields, for a reader that has only the file.
constexpr const char* kFieldComments[] = {
    "x y z: metres, world frame of the recording; time_us: us since the Unix epoch (UTC), an exact integer",
    "frame: frame index; laser: 1 or 2 (0 unknown); surface: 0 unknown, 1 seabed, 2 pipe",
};

std::string count_field(std::uint64_t count) {
    char text[kCountFieldWidth + 1];
    std::snprintf(text, sizeof text, "%20llu", static_cast<unsigned long long>(count));
    return std::string(text, kCountFieldWidth);
}

void check_comment(const std::string& comment) {
    if (comment.find_first_of(std::string_view("\r\n\0", 3)) != std::string::npos) {
        throw std::invalid_argument("point cloud: a header comment must be one line (no CR, LF or NUL): \"" +
                                    comment + "\"");
    }
}

std::vector<std::string_view> tokens(std::string_view line) {
    std::vector<std::string_view> out;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
        const std::size_t start = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
        if (i > start) out.push_back(line.substr(start, i - start));
    }
    return out;
}

std::uint64_t parse_count(std::string_view token, const std::string& what) {
    std::uint64_t value = 0;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (ec != std::errc() || end != token.data() + token.size()) {
        throw std::runtime_error("point cloud: " + what + ": bad point count \"" + std::string(token) + "\"");
    }
    return value;
}

std::string_view comment_text(std::string_view line, std::size_t prefix) {
    line.remove_prefix(std::min(prefix, line.size()));
    return line;
}

// Splits the header into lines up to and including the line `last` ("end_header", "DATA binary");
// returns the lines (CR trimmed) and sets `end` to the offset just after it.
std::vector<std::string_view> header_lines(std::string_view bytes, std::string_view last_keyword,
                                           std::size_t& end, const std::string& what) {
    std::vector<std::string_view> lines;
    std::size_t pos = 0;
    while (pos < bytes.size()) {
        const std::size_t newline = bytes.find('\n', pos);
        if (newline == std::string_view::npos) break;
        std::string_view line = bytes.substr(pos, newline - pos);
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        lines.push_back(line);
        pos = newline + 1;
        const auto words = tokens(line);
        if (!words.empty() && words[0] == last_keyword) {
            end = pos;
            return lines;
        }
    }
    throw std::runtime_error("point cloud: " + what + ": no complete header (no \"" + std::string(last_keyword) +
                             "\" line): not a point cloud, or cut inside its header");
}

[[noreturn]] void not_this_layout(const std::string& what, std::string_view detail) {
    throw std::runtime_error("point cloud: " + what + " is not a cloud of the SLV layout (docs/point-cloud-format.md): " +
                             std::string(detail));
}

CloudHeader parse_ply(std::string_view bytes, const std::string& what) {
    CloudHeader header;
    header.format = CloudFormat::Ply;
    const auto lines = header_lines(bytes, "end_header", header.header_bytes, what);
    if (lines.empty() || lines[0] != "ply") not_this_layout(what, "no \"ply\" line");
    bool format_seen = false;
    bool element_seen = false;
    std::size_t property = 0;
    for (std::size_t i = 1; i + 1 < lines.size(); ++i) {
        const auto words = tokens(lines[i]);
        if (words.empty()) not_this_layout(what, "empty header line");
        if (words[0] == "comment") {
            std::string_view text = comment_text(lines[i], 8);
            header.comments.emplace_back(text);
        } else if (words[0] == "obj_info") {
        } else if (words[0] == "format") {
            if (format_seen) not_this_layout(what, "the header has two format lines");
            if (words.size() != 3 || words[1] != "binary_little_endian" || words[2] != "1.0") {
                not_this_layout(what, "not binary_little_endian 1.0");
            }
            format_seen = true;
        } else if (words[0] == "element") {
            if (element_seen) not_this_layout(what, "the header has two element lines");
            if (words.size() != 3 || words[1] != "vertex") not_this_layout(what, "elements other than vertex");
            header.point_count = parse_count(words[2], what);
            element_seen = true;
        } else if (words[0] == "property") {
            if (!element_seen || property >= kCloudFields.size() || words.size() != 3 ||
                words[1] != kCloudFields[property].ply_type || words[2] != kCloudFields[property].name) {
                not_this_layout(what, "other vertex properties");
            }
            ++property;
        } else {
            not_this_layout(what, "unknown header line \"" + std::string(lines[i]) + "\"");
        }
    }
    if (!format_seen || !element_seen || property != kCloudFields.size()) not_this_layout(what, "incomplete header");
    return header;
}

CloudHeader parse_pcd(std::string_view bytes, const std::string& what) {
    CloudHeader header;
    header.format = CloudFormat::Pcd;
    const auto lines = header_lines(bytes, "DATA", header.header_bytes, what);
    std::string fields, sizes, types, counts;
    for (const auto& field : kCloudFields) {
        const std::string sep = fields.empty() ? "" : " ";
        fields += sep + field.name;
        sizes += sep + std::to_string(field.size);
        types += sep + std::string(1, field.pcd_type);
        counts += sep + "1";
    }
    const auto joined = [](const std::vector<std::string_view>& words) {
        std::string out;
        for (std::size_t i = 1; i < words.size(); ++i) out += (i > 1 ? " " : "") + std::string(words[i]);
        return out;
    };
    std::optional<std::uint64_t> width, points;
    bool version = false, fields_ok = false, sizes_ok = false, types_ok = false, counts_ok = false, height_ok = false;
    std::vector<std::string_view> seen;
    for (std::size_t i = 0; i < lines.size(); ++i) {
        const auto words = tokens(lines[i]);
        if (words.empty()) continue;
        if (words[0].front() != '#') {
            // One line per field: readers differ in which of two they trust (PCL the last, a
            // repair the first), so a file with two is refused rather than read either way.
            if (std::find(seen.begin(), seen.end(), words[0]) != seen.end()) {
                std::string detail = "the header has two ";
                detail.append(words[0]).append(" lines");
                not_this_layout(what, detail);
            }
            seen.push_back(words[0]);
        }
        if (words[0].front() == '#') {
            std::string_view text = lines[i];
            text.remove_prefix(std::min(text.find_first_not_of("# "), text.size()));
            if (i == 0 && text.starts_with(".PCD")) continue;  // the format's banner line
            header.comments.emplace_back(text);
        } else if (words[0] == "VERSION") {
            version = words.size() == 2 && (words[1] == "0.7" || words[1] == ".7");
        } else if (words[0] == "FIELDS") {
            fields_ok = joined(words) == fields;
        } else if (words[0] == "SIZE") {
            sizes_ok = joined(words) == sizes;
        } else if (words[0] == "TYPE") {
            types_ok = joined(words) == types;
        } else if (words[0] == "COUNT") {
            counts_ok = joined(words) == counts;
        } else if (words[0] == "WIDTH" && words.size() == 2) {
            width = parse_count(words[1], what);
        } else if (words[0] == "HEIGHT") {
            height_ok = words.size() == 2 && words[1] == "1";
        } else if (words[0] == "VIEWPOINT") {
        } else if (words[0] == "POINTS" && words.size() == 2) {
            points = parse_count(words[1], what);
        } else if (words[0] == "DATA") {
            if (words.size() != 2 || words[1] != "binary") not_this_layout(what, "not DATA binary");
        } else {
            not_this_layout(what, "unknown header line \"" + std::string(lines[i]) + "\"");
        }
    }
    if (!version || !fields_ok || !sizes_ok || !types_ok || !counts_ok || !height_ok) {
        not_this_layout(what, "other fields, or not a PCD v0.7 header");
    }
    if (!width || !points) not_this_layout(what, "no WIDTH or no POINTS");
    header.point_count = std::min(*width, *points);
    header.counts_differ = *width != *points;
    return header;
}

}  // namespace

const char* describe(CloudFormat format) { return format == CloudFormat::Ply ? "PLY" : "PCD"; }

std::optional<CloudFormat> cloud_format_for(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".ply") return CloudFormat::Ply;
    if (ext == ".pcd") return CloudFormat::Pcd;
    return std::nullopt;
}

std::string cloud_header(CloudFormat format, std::uint64_t point_count, std::span<const std::string> comments) {
    for (const auto& comment : comments) check_comment(comment);
    std::string out;
    const std::string count = count_field(point_count);
    if (format == CloudFormat::Ply) {
        out += "ply\nformat binary_little_endian 1.0\n";
        out += "comment " + std::string(kCloudSignature) + "\n";
        for (const char* line : kFieldComments) out += std::string("comment ") + line + "\n";
        for (const auto& comment : comments) out += "comment " + comment + "\n";
        out += "element vertex " + count + "\n";
        for (const auto& field : kCloudFields) out += std::string("property ") + field.ply_type + " " + field.name + "\n";
        out += "end_header\n";
    } else {
        out += "# .PCD v0.7 - Point Cloud Data file format\n";
        out += "# " + std::string(kCloudSignature) + "\n";
        for (const char* line : kFieldComments) out += std::string("# ") + line + "\n";
        for (const auto& comment : comments) out += "# " + comment + "\n";
        std::string fields = "FIELDS", sizes = "SIZE", types = "TYPE", counts = "COUNT";
        for (const auto& field : kCloudFields) {
            fields += std::string(" ") + field.name;
            sizes += " " + std::to_string(field.size);
            types += std::string(" ") + field.pcd_type;
            counts += " 1";
        }
        out += "VERSION 0.7\n" + fields + "\n" + sizes + "\n" + types + "\n" + counts + "\n";
        out += "WIDTH " + count + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + count + "\nDATA binary\n";
    }
    if (out.size() > kMaxHeaderBytes) {
        throw std::invalid_argument("point cloud: the header comments make a header of " + std::to_string(out.size()) +
                                    " bytes; at most " + std::to_string(kMaxHeaderBytes) + " are allowed");
    }
    return out;
}

CloudHeader parse_cloud_header(std::string_view bytes, const std::string& what) {
    if (bytes.starts_with("ply\n") || bytes.starts_with("ply\r\n")) return parse_ply(bytes, what);
    if (bytes.starts_with("#") || bytes.starts_with("VERSION")) return parse_pcd(bytes, what);
    throw std::runtime_error("point cloud: " + what + " is neither a PLY nor a PCD file");
}

}  // namespace slv::pointcloud
