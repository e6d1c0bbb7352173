#include "reference_frame.hpp"

#include "slv/calibration/sensor_json.hpp"

#include <charconv>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string_view>

namespace slv::test {

const ReferenceLaser& ReferenceFrame::laser(int id) const {
    for (const ReferenceLaser& l : sensor.lasers)
        if (l.id == id) return l;
    throw std::out_of_range("reference frame '" + folder.string() + "': no laser with id " + std::to_string(id));
}

namespace {

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what) {
    throw std::runtime_error("reference frame file '" + file.string() + "': " + what);
}

void require_file(const std::filesystem::path& path) {
    if (!std::filesystem::is_regular_file(path)) fail(path, "missing");
}

// ---- CSV ----

std::vector<std::string_view> split(std::string_view line, char sep) {
    std::vector<std::string_view> fields;
    std::size_t start = 0;
    while (true) {
        const std::size_t end = line.find(sep, start);
        fields.push_back(line.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
        if (end == std::string_view::npos) return fields;
        start = end + 1;
    }
}

template <typename T>
T parse_number(std::string_view text, const std::filesystem::path& file, std::size_t line_no, std::string_view column) {
    T value{};
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc{} || end != text.data() + text.size() || text.empty())
        fail(file, "line " + std::to_string(line_no) + ": column '" + std::string(column) + "' is not a number: '" +
                       std::string(text) + "'");
    return value;
}

// ---- JSON ----

// Walks a dotted path ("sensor.intrinsics.fx"); throws naming the file and the path if absent.
const nlohmann::json& at_path(const nlohmann::json& root, const std::string& path, const std::filesystem::path& file) {
    const nlohmann::json* node = &root;
    std::size_t start = 0;
    while (start <= path.size()) {
        const std::size_t end = std::min(path.find('.', start), path.size());
        const std::string key = path.substr(start, end - start);
        if (!node->is_object() || !node->contains(key)) fail(file, "missing field '" + path + "'");
        node = &(*node)[key];
        start = end + 1;
    }
    return *node;
}

double number(const nlohmann::json& parent, const std::string& key, const std::string& where,
              const std::filesystem::path& file) {
    const std::string path = where.empty() ? key : where + "." + key;
    if (!parent.is_object() || !parent.contains(key)) fail(file, "missing field '" + path + "'");
    const nlohmann::json& v = parent[key];
    if (!v.is_number()) fail(file, "field '" + path + "' is not a number");
    return v.get<double>();
}

int integer(const nlohmann::json& parent, const std::string& key, const std::string& where,
            const std::filesystem::path& file) {
    const std::string path = where.empty() ? key : where + "." + key;
    if (!parent.is_object() || !parent.contains(key)) fail(file, "missing field '" + path + "'");
    const nlohmann::json& v = parent[key];
    if (!v.is_number_integer()) fail(file, "field '" + path + "' is not an integer");
    return v.get<int>();
}

std::string text(const nlohmann::json& parent, const std::string& key, const std::string& where,
                 const std::filesystem::path& file) {
    const std::string path = where.empty() ? key : where + "." + key;
    if (!parent.is_object() || !parent.contains(key)) fail(file, "missing field '" + path + "'");
    if (!parent[key].is_string()) fail(file, "field '" + path + "' is not a string");
    return parent[key].get<std::string>();
}

Vec3 vec3(const nlohmann::json& parent, const std::string& key, const std::string& where,
          const std::filesystem::path& file) {
    const std::string path = where.empty() ? key : where + "." + key;
    if (!parent.is_object() || !parent.contains(key)) fail(file, "missing field '" + path + "'");
    const nlohmann::json& v = parent[key];
    if (!v.is_array() || v.size() != 3) fail(file, "field '" + path + "' is not an array of 3 numbers");
    Vec3 out{};
    for (std::size_t i = 0; i < 3; ++i) {
        if (!v[i].is_number()) fail(file, "field '" + path + "' is not an array of 3 numbers");
        out[i] = v[i].get<double>();
    }
    return out;
}

Mat4 mat4(const nlohmann::json& v, const std::string& path, const std::filesystem::path& file) {
    if (!v.is_array() || v.size() != 4) fail(file, "field '" + path + "' is not a 4 x 4 array");
    Mat4 m{};
    for (std::size_t r = 0; r < 4; ++r) {
        if (!v[r].is_array() || v[r].size() != 4) fail(file, "field '" + path + "' is not a 4 x 4 array");
        for (std::size_t c = 0; c < 4; ++c) {
            if (!v[r][c].is_number()) fail(file, "field '" + path + "' is not a 4 x 4 array of numbers");
            m[r][c] = v[r][c].get<double>();
        }
    }
    return m;
}

ReferenceSensor parse_sensor(const nlohmann::json& doc, const std::filesystem::path& file) {
    ReferenceSensor s;
    const nlohmann::json& image = at_path(doc, "sensor.image", file);
    s.image_width = integer(image, "width", "sensor.image", file);
    s.image_height = integer(image, "height", "sensor.image", file);

    const nlohmann::json& k = at_path(doc, "sensor.intrinsics", file);
    s.intrinsics = {number(k, "fx", "sensor.intrinsics", file), number(k, "fy", "sensor.intrinsics", file),
                    number(k, "u0", "sensor.intrinsics", file), number(k, "v0", "sensor.intrinsics", file)};

    const nlohmann::json& d = at_path(doc, "sensor.distortion", file);
    const std::string dw = "sensor.distortion";
    s.distortion = {number(d, "k1", dw, file), number(d, "k2", dw, file), number(d, "p1", dw, file),
                    number(d, "p2", dw, file), number(d, "k3", dw, file)};

    const nlohmann::json& port = at_path(doc, "sensor.port", file);
    const std::string pw = "sensor.port";
    s.port.normal = vec3(port, "normal", pw, file);
    s.port.d0_mm = number(port, "d0_mm", pw, file);
    s.port.glass_thickness_mm = number(port, "glass_thickness_mm", pw, file);
    s.port.n_air = number(port, "n_air", pw, file);
    s.port.n_glass = number(port, "n_glass", pw, file);
    s.port.n_water = number(port, "n_water", pw, file);

    const nlohmann::json& lasers = at_path(doc, "sensor.lasers", file);
    if (!lasers.is_array() || lasers.empty()) fail(file, "field 'sensor.lasers' is not a non-empty array");
    for (std::size_t i = 0; i < lasers.size(); ++i) {
        const std::string lw = "sensor.lasers[" + std::to_string(i) + "]";
        const nlohmann::json& l = lasers[i];
        ReferenceLaser laser;
        laser.id = integer(l, "id", lw, file);
        laser.origin_mm = vec3(l, "origin_mm", lw, file);
        laser.central_dir = vec3(l, "central_dir", lw, file);
        laser.fan_dir = vec3(l, "fan_dir", lw, file);
        laser.fan_half_angle_deg = number(l, "fan_half_angle_deg", lw, file);
        laser.sheet_half_width_1e2_mm = number(l, "sheet_half_width_1e2_mm", lw, file);
        s.lasers.push_back(laser);
    }
    return s;
}

std::vector<ReferencePipeRelative> parse_pipe_relative(const nlohmann::json& list, const std::filesystem::path& file) {
    std::vector<ReferencePipeRelative> out;
    if (list.is_null()) return out;
    if (!list.is_array()) fail(file, "field 'ground_truth.pipe_relative' is not an array");
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string w = "ground_truth.pipe_relative[" + std::to_string(i) + "]";
        const nlohmann::json& p = list[i];
        ReferencePipeRelative r;
        r.pipe = text(p, "pipe", w, file);
        r.lateral_mm = number(p, "lateral_mm", w, file);
        r.heading_deg = number(p, "heading_deg", w, file);
        r.height_above_axis_mm = number(p, "height_above_axis_mm", w, file);
        r.height_above_top_mm = number(p, "height_above_top_mm", w, file);
        r.perpendicular_mm = number(p, "perpendicular_mm", w, file);
        r.horizontal_distance_mm = number(p, "horizontal_distance_mm", w, file);
        r.arc_length_mm = number(p, "arc_length_mm", w, file);
        r.axis_point_cam_mm = vec3(p, "axis_point_cam_mm", w, file);
        r.axis_tangent_cam = vec3(p, "axis_tangent_cam", w, file);
        r.axis_point_world_mm = vec3(p, "axis_point_world_mm", w, file);
        r.axis_tangent_world = vec3(p, "axis_tangent_world", w, file);
        out.push_back(r);
    }
    return out;
}

nlohmann::json read_json(const std::filesystem::path& path) {
    require_file(path);
    std::ifstream in(path);
    if (!in) fail(path, "cannot open for reading");
    try {
        return nlohmann::json::parse(in);
    } catch (const nlohmann::json::parse_error& e) {
        fail(path, std::string("invalid JSON: ") + e.what());
    }
}

}  // namespace

std::vector<ReferenceGtPoint> read_reference_gt_csv(const std::filesystem::path& path) {
    require_file(path);
    std::ifstream in(path);
    if (!in) fail(path, "cannot open for reading");
    std::string line;
    if (!std::getline(in, line)) fail(path, "empty (no header line)");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::vector<std::string_view> header = split(line, ',');
    std::map<std::string, std::size_t, std::less<>> column;
    for (std::size_t i = 0; i < header.size(); ++i) column.emplace(std::string(header[i]), i);
    const auto index_of = [&](std::string_view name) {
        const auto it = column.find(name);
        if (it == column.end()) fail(path, "header has no column '" + std::string(name) + "'");
        return it->second;
    };
    const std::size_t c_laser = index_of("laser"), c_piece = index_of("piece"), c_u = index_of("u"),
                      c_v = index_of("v"), c_surface = index_of("surface"), c_object = index_of("object"),
                      c_type = index_of("object_type");
    const std::array<std::size_t, 3> c_cam{index_of("x_cam"), index_of("y_cam"), index_of("z_cam")};
    const std::array<std::size_t, 3> c_world{index_of("x_world"), index_of("y_world"), index_of("z_world")};

    std::vector<ReferenceGtPoint> points;
    std::size_t line_no = 1;
    while (std::getline(in, line)) {
        ++line_no;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty()) continue;
        const std::vector<std::string_view> f = split(line, ',');
        if (f.size() != header.size())
            fail(path, "line " + std::to_string(line_no) + ": " + std::to_string(f.size()) + " fields, header has " +
                           std::to_string(header.size()));
        ReferenceGtPoint p;
        p.laser = parse_number<int>(f[c_laser], path, line_no, "laser");
        p.piece = parse_number<int>(f[c_piece], path, line_no, "piece");
        p.u = parse_number<double>(f[c_u], path, line_no, "u");
        p.v = parse_number<double>(f[c_v], path, line_no, "v");
        p.surface = std::string(f[c_surface]);
        p.object = std::string(f[c_object]);
        p.object_type = std::string(f[c_type]);
        for (std::size_t i = 0; i < 3; ++i) {
            p.p_cam_mm[i] = parse_number<double>(f[c_cam[i]], path, line_no, header[c_cam[i]]);
            p.p_world_mm[i] = parse_number<double>(f[c_world[i]], path, line_no, header[c_world[i]]);
        }
        points.push_back(std::move(p));
    }
    if (in.bad()) fail(path, "read error");
    return points;
}

ReferenceFrame load_reference_frame(const std::filesystem::path& folder, int frame_index) {
    if (!std::filesystem::is_directory(folder))
        throw std::runtime_error("reference frame folder '" + folder.string() + "': not a directory");
    char stem[32];
    std::snprintf(stem, sizeof stem, "frame_%04d", frame_index);
    const std::string base = stem;

    ReferenceFrame frame;
    frame.folder = folder;
    const std::filesystem::path json_path = folder / (base + ".json");
    frame.document = read_json(json_path);
    frame.case_name = text(frame.document, "case", "", json_path);
    frame.sensor = parse_sensor(frame.document, json_path);
    frame.geometry = calibration::sensor_geometry_from_json(frame.document.at("sensor"));
    frame.T_world_cam = mat4(at_path(frame.document, "camera_pose.T_world_cam", json_path), "camera_pose.T_world_cam",
                             json_path);
    const nlohmann::json& gt = at_path(frame.document, "ground_truth", json_path);
    if (gt.is_object() && gt.contains("pipe_relative")) frame.pipe_relative_json = gt["pipe_relative"];
    frame.pipe_relative = parse_pipe_relative(frame.pipe_relative_json, json_path);

    for (const auto& [image, suffix] : {std::pair{&frame.image, ".pgm"}, std::pair{&frame.image_clean, "_clean.pgm"}}) {
        const std::filesystem::path p = folder / (base + suffix);
        require_file(p);
        *image = read_pgm(p);
        if (image->width != frame.sensor.image_width || image->height != frame.sensor.image_height)
            fail(p, "image is " + std::to_string(image->width) + " x " + std::to_string(image->height) +
                        ", the JSON says " + std::to_string(frame.sensor.image_width) + " x " +
                        std::to_string(frame.sensor.image_height));
    }
    frame.ground_truth = read_reference_gt_csv(folder / (base + "_gt.csv"));
    return frame;
}

}  // namespace slv::test
