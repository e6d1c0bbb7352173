#include "slv/calibration/calibration_file.hpp"

#include <cerrno>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include <nlohmann/json.hpp>

#include "slv/io/json_input.hpp"
#include "slv/io/stream_error.hpp"
#include "slv/optics/refraction.hpp"

namespace slv::calibration {

using nlohmann::json;

std::string CalibrationProblem::message() const { return "sensor calibration: field '" + field + "' " + reason; }

namespace {

constexpr double kUnitTolerance = 1e-6;
constexpr double kDegToRad = std::numbers::pi / 180.0;

[[noreturn]] void refuse(const std::string& field, const std::string& why) {
    throw std::runtime_error(CalibrationProblem{field, why}.message());
}

std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

std::string shortest(double value) {
    std::ostringstream out;
    out.precision(17);
    out << value;
    return out.str();
}

// ---- reading --------------------------------------------------------------------------------

// Reads one document. `strict`: an slv-calibration file, where a key this build does not know is
// refused (a typo must not silently fall back to a default). A reference frame's sensor object is
// a foreign format: its extra keys (optics, derived, noise model) are ignored.
class DocumentReader {
public:
    explicit DocumentReader(bool strict) : strict_(strict) {}

    void allow_only(const json& object, const std::string& path, std::initializer_list<std::string_view> keys) const {
        if (!strict_) return;
        for (const auto& [key, value] : object.items()) {
            bool known = false;
            for (std::string_view k : keys) known = known || key == k;
            if (!known) refuse(join(path, key), "is not a key of this format (misspelt?)");
        }
    }

    static const json& object(const json& parent, const std::string& key, const std::string& path) {
        const json& v = required(parent, key, path);
        if (!v.is_object()) refuse(join(path, key), "must be an object");
        return v;
    }

    static const json* optional_object(const json& parent, const std::string& key, const std::string& path) {
        if (!parent.contains(key)) return nullptr;
        const json& v = parent.at(key);
        if (!v.is_object()) refuse(join(path, key), "must be an object");
        return &v;
    }

    static const json& required(const json& parent, const std::string& key, const std::string& path) {
        if (!parent.is_object() || !parent.contains(key)) refuse(join(path, key), "is missing");
        return parent.at(key);
    }

    static double number(const json& v, const std::string& field) {
        if (!v.is_number()) refuse(field, "must be a number");
        const double value = v.get<double>();
        if (!std::isfinite(value)) refuse(field, "must be a finite number");
        return value;
    }

    static double number(const json& parent, const std::string& key, const std::string& path) {
        return number(required(parent, key, path), join(path, key));
    }

    static double number_or(const json& parent, const std::string& key, const std::string& path, double fallback) {
        return parent.contains(key) ? number(parent, key, path) : fallback;
    }

    static int integer(const json& parent, const std::string& key, const std::string& path) {
        const std::string field = join(path, key);
        const double value = number(parent, key, path);
        if (value != std::floor(value) || std::abs(value) > 1e9) refuse(field, "must be a whole number");
        return static_cast<int>(value);
    }

    static std::string text_or(const json& parent, const std::string& key, const std::string& path,
                               const std::string& fallback) {
        if (!parent.contains(key)) return fallback;
        const json& v = parent.at(key);
        if (!v.is_string()) refuse(join(path, key), "must be a string");
        return v.get<std::string>();
    }

    static void informational_text(const json& parent, const std::string& key, const std::string& path) {
        (void)text_or(parent, key, path, "");
    }

    static Eigen::Vector3d vector3(const json& v, const std::string& field) {
        if (!v.is_array() || v.size() != 3) refuse(field, "must be an array of three numbers");
        return {number(v[0], field + "[0]"), number(v[1], field + "[1]"), number(v[2], field + "[2]")};
    }

    static Eigen::Vector3d vector3(const json& parent, const std::string& key, const std::string& path) {
        return vector3(required(parent, key, path), join(path, key));
    }

    static Eigen::Matrix3d matrix3(const json& parent, const std::string& key, const std::string& path) {
        const std::string field = join(path, key);
        const json& v = required(parent, key, path);
        if (!v.is_array() || v.size() != 3) refuse(field, "must be three rows of three numbers");
        Eigen::Matrix3d m;
        for (std::size_t r = 0; r < 3; ++r) {
            m.row(static_cast<Eigen::Index>(r)) = vector3(v[r], field + "[" + std::to_string(r) + "]").transpose();
        }
        return m;
    }

private:
    bool strict_;
};

void read_image_and_camera(const DocumentReader& r, const json& doc, optics::CameraIntrinsics& camera) {
    const json& image = DocumentReader::object(doc, "image", "");
    r.allow_only(image, "image", {"width", "height", "pixel_convention"});
    DocumentReader::informational_text(image, "pixel_convention", "image");
    camera.width = DocumentReader::integer(image, "width", "image");
    camera.height = DocumentReader::integer(image, "height", "image");

    const json& k = DocumentReader::object(doc, "intrinsics", "");
    r.allow_only(k, "intrinsics", {"fx", "fy", "u0", "v0"});
    camera.fx = DocumentReader::number(k, "fx", "intrinsics");
    camera.fy = DocumentReader::number(k, "fy", "intrinsics");
    camera.u0 = DocumentReader::number(k, "u0", "intrinsics");
    camera.v0 = DocumentReader::number(k, "v0", "intrinsics");

    // No distortion object: an ideal lens (all coefficients zero).
    camera.k1 = camera.k2 = camera.p1 = camera.p2 = camera.k3 = 0.0;
    if (const json* d = DocumentReader::optional_object(doc, "distortion", "")) {
        r.allow_only(*d, "distortion", {"model", "k1", "k2", "p1", "p2", "k3"});
        DocumentReader::informational_text(*d, "model", "distortion");
        camera.k1 = DocumentReader::number_or(*d, "k1", "distortion", 0.0);
        camera.k2 = DocumentReader::number_or(*d, "k2", "distortion", 0.0);
        camera.p1 = DocumentReader::number_or(*d, "p1", "distortion", 0.0);
        camera.p2 = DocumentReader::number_or(*d, "p2", "distortion", 0.0);
        camera.k3 = DocumentReader::number_or(*d, "k3", "distortion", 0.0);
    }
}

void read_port(const DocumentReader& r, const json& doc, optics::FlatPort& port) {
    const json& p = DocumentReader::object(doc, "port", "");
    r.allow_only(p, "port", {"normal", "d0_mm", "glass_thickness_mm", "n_air", "n_glass", "n_water", "note"});
    DocumentReader::informational_text(p, "note", "port");
    port.normal = DocumentReader::vector3(p, "normal", "port");
    port.d0_mm = DocumentReader::number(p, "d0_mm", "port");
    port.glass_thickness_mm = DocumentReader::number(p, "glass_thickness_mm", "port");
    port.n_air = DocumentReader::number_or(p, "n_air", "port", port.n_air);
    port.n_glass = DocumentReader::number(p, "n_glass", "port");
    port.n_water = DocumentReader::number_or(p, "n_water", "port", port.n_water);
}

void read_lasers(const DocumentReader& r, const json& doc, SensorCalibration& cal) {
    const json& lasers = DocumentReader::required(doc, "lasers", "");
    if (!lasers.is_array() || lasers.size() != 2) refuse("lasers", "must be an array of exactly two lasers");
    for (std::size_t i = 0; i < 2; ++i) {
        const std::string path = "lasers[" + std::to_string(i) + "]";
        const json& l = lasers[i];
        if (!l.is_object()) refuse(path, "must be an object");
        r.allow_only(l, path,
                     {"id", "origin_mm", "central_dir", "fan_dir", "fan_half_angle_deg", "sheet_half_width_1e2_mm",
                      "power_W", "wavelength_nm"});
        optics::LineLaser& geometry = cal.geometry.lasers[i];
        LaserEmission& emission = cal.lasers[i];
        emission.id = l.contains("id") ? DocumentReader::integer(l, "id", path) : static_cast<int>(i) + 1;
        geometry.origin_mm = DocumentReader::vector3(l, "origin_mm", path);
        geometry.central_dir = DocumentReader::vector3(l, "central_dir", path);
        geometry.fan_dir = DocumentReader::vector3(l, "fan_dir", path);
        geometry.fan_half_angle_deg = DocumentReader::number(l, "fan_half_angle_deg", path);
        emission.sheet_half_width_1e2_mm =
            DocumentReader::number_or(l, "sheet_half_width_1e2_mm", path, emission.sheet_half_width_1e2_mm);
        emission.power_w = DocumentReader::number_or(l, "power_W", path, emission.power_w);
        emission.wavelength_nm = DocumentReader::number_or(l, "wavelength_nm", path, emission.wavelength_nm);
    }
}

void read_imager_and_vehicle(const DocumentReader& r, const json& doc, SensorCalibration& cal) {
    if (const json* imager = DocumentReader::optional_object(doc, "imager", "")) {
        r.allow_only(*imager, "imager", {"exposure_s"});
        cal.exposure_s = DocumentReader::number_or(*imager, "exposure_s", "imager", cal.exposure_s);
    }
    if (const json* vehicle = DocumentReader::optional_object(doc, "vehicle", "")) {
        r.allow_only(*vehicle, "vehicle", {"frame", "T_vehicle_camera"});
        DocumentReader::informational_text(*vehicle, "frame", "vehicle");
        const json& t = DocumentReader::object(*vehicle, "T_vehicle_camera", "vehicle");
        r.allow_only(t, "vehicle.T_vehicle_camera", {"rotation", "translation_mm", "note"});
        DocumentReader::informational_text(t, "note", "vehicle.T_vehicle_camera");
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.linear() = DocumentReader::matrix3(t, "rotation", "vehicle.T_vehicle_camera");
        T.translation() = DocumentReader::vector3(t, "translation_mm", "vehicle.T_vehicle_camera");
        cal.T_vehicle_camera = T;
    }
}

// Which format a document is in, and whether this build reads it. Returns true for slv-calibration.
bool check_format_and_version(const json& doc) {
    if (!doc.contains("format")) {
        if (doc.contains("version")) refuse("format", "is missing (a versioned calibration names its format)");
        return false;  // a version-less sensor object, as in the reference frames
    }
    const json& format = doc.at("format");
    if (!format.is_string()) refuse("format", "must be a string");
    const std::string name = format.get<std::string>();
    if (name == "slv-reference-sensor") return false;
    if (name != kCalibrationFormat) {
        refuse("format", "is '" + name + "': expected '" + kCalibrationFormat + "' (or a reference 'slv-reference-sensor')");
    }
    const int version = DocumentReader::integer(doc, "version", "");
    if (version > kCalibrationVersion) {
        refuse("version", "is " + std::to_string(version) + ": this build reads version " +
                              std::to_string(kCalibrationVersion) + " (update the SDK)");
    }
    if (version < 1) refuse("version", "is " + std::to_string(version) + ": not a version of this format");
    return true;
}

// ---- validation -----------------------------------------------------------------------------

using Problem = std::optional<CalibrationProblem>;

Problem problem(const std::string& field, const std::string& why) { return CalibrationProblem{field, why}; }

Problem finite(const std::string& field, std::initializer_list<double> values) {
    for (double v : values)
        if (!std::isfinite(v)) return problem(field, "must be a finite number");
    return std::nullopt;
}

Problem unit(const std::string& field, const Eigen::Vector3d& v) {
    if (auto p = finite(field, {v.x(), v.y(), v.z()})) return p;
    if (std::abs(v.norm() - 1.0) > kUnitTolerance) {
        return problem(field, "must be a unit vector (its length is " + shortest(v.norm()) + ")");
    }
    return std::nullopt;
}

Problem positive(const std::string& field, double v) {
    if (auto p = finite(field, {v})) return p;
    if (v <= 0.0) return problem(field, "must be positive (is " + shortest(v) + ")");
    return std::nullopt;
}

Problem validate_camera(const optics::CameraIntrinsics& c) {
    if (c.width < 1 || c.width > 1280) return problem("image.width", "must be 1..1280 pixels (the imager's width)");
    if (c.height < 1 || c.height > 1024) return problem("image.height", "must be 1..1024 pixels (the imager's height)");
    if (auto p = positive("intrinsics.fx", c.fx)) return p;
    if (auto p = positive("intrinsics.fy", c.fy)) return p;
    if (auto p = finite("intrinsics.u0", {c.u0})) return p;
    if (auto p = finite("intrinsics.v0", {c.v0})) return p;
    if (c.u0 < -0.5 || c.u0 > c.width - 0.5) return problem("intrinsics.u0", "puts the principal point outside the image");
    if (c.v0 < -0.5 || c.v0 > c.height - 0.5) return problem("intrinsics.v0", "puts the principal point outside the image");
    const std::array<std::pair<const char*, double>, 5> k{
        {{"distortion.k1", c.k1}, {"distortion.k2", c.k2}, {"distortion.p1", c.p1}, {"distortion.p2", c.p2},
         {"distortion.k3", c.k3}}};
    for (const auto& [field, value] : k)
        if (auto p = finite(field, {value})) return p;
    return std::nullopt;
}

Problem index_in_range(const std::string& field, double n) {
    if (auto p = finite(field, {n})) return p;
    if (n < 1.0 || n > 3.0) return problem(field, "must be a refractive index in 1..3 (is " + shortest(n) + ")");
    return std::nullopt;
}

Problem validate_port(const optics::FlatPort& port) {
    if (auto p = unit("port.normal", port.normal)) return p;
    if (port.normal.z() <= 0.0) return problem("port.normal", "must point away from the camera (positive z)");
    if (auto p = positive("port.d0_mm", port.d0_mm)) return p;
    if (auto p = positive("port.glass_thickness_mm", port.glass_thickness_mm)) return p;
    if (auto p = index_in_range("port.n_air", port.n_air)) return p;
    if (auto p = index_in_range("port.n_glass", port.n_glass)) return p;
    if (auto p = index_in_range("port.n_water", port.n_water)) return p;
    if (port.n_water < 1.30 || port.n_water > 1.40) {
        return problem("port.n_water", "is " + shortest(port.n_water) +
                                           ": water's index is 1.33-1.35 at visible wavelengths (fresh to sea water, "
                                           "any temperature); outside 1.30..1.40 it is not water");
    }
    return std::nullopt;
}

Problem validate_laser(const SensorCalibration& cal, std::size_t i) {
    const std::string path = "lasers[" + std::to_string(i) + "].";
    const optics::LineLaser& l = cal.geometry.lasers[i];
    const LaserEmission& e = cal.lasers[i];
    const optics::FlatPort& port = cal.geometry.port;
    if (auto p = finite(path + "origin_mm", {l.origin_mm.x(), l.origin_mm.y(), l.origin_mm.z()})) return p;
    if (l.origin_mm.dot(port.normal) >= port.d0_mm) {
        return problem(path + "origin_mm",
                       "lies in or beyond the port (origin . normal >= d0): a laser emits from inside the housing");
    }
    if (auto p = unit(path + "central_dir", l.central_dir)) return p;
    if (auto p = unit(path + "fan_dir", l.fan_dir)) return p;
    if (std::abs(l.central_dir.dot(l.fan_dir)) > kUnitTolerance) {
        return problem(path + "fan_dir", "must be perpendicular to central_dir");
    }
    if (auto p = finite(path + "fan_half_angle_deg", {l.fan_half_angle_deg})) return p;
    if (l.fan_half_angle_deg <= 0.0 || l.fan_half_angle_deg >= 80.0) {
        return problem(path + "fan_half_angle_deg", "must be in (0, 80) degrees");
    }
    if (!optics::trace_into_water(port, l.origin_mm, l.central_dir)) {
        return problem(path + "central_dir", "the central ray misses the port or is totally reflected in it");
    }
    const double a = l.fan_half_angle_deg * kDegToRad;
    for (double side : {-1.0, 1.0}) {
        const Eigen::Vector3d edge = std::cos(a) * l.central_dir + side * std::sin(a) * l.fan_dir;
        if (!optics::trace_into_water(port, l.origin_mm, edge)) {
            return problem(path + "fan_half_angle_deg", "the fan's edge ray misses the port or is totally reflected in it");
        }
    }
    if (auto p = positive(path + "sheet_half_width_1e2_mm", e.sheet_half_width_1e2_mm)) return p;
    if (auto p = positive(path + "power_W", e.power_w)) return p;
    if (auto p = positive(path + "wavelength_nm", e.wavelength_nm)) return p;
    return std::nullopt;
}

Problem validate_vehicle(const Eigen::Isometry3d& T) {
    const std::string path = "vehicle.T_vehicle_camera.";
    const Eigen::Matrix4d& m = T.matrix();
    for (Eigen::Index r = 0; r < 3; ++r)
        for (Eigen::Index c = 0; c < 3; ++c)
            if (!std::isfinite(m(r, c))) return problem(path + "rotation", "must hold finite numbers");
    if (auto p = finite(path + "translation_mm", {m(0, 3), m(1, 3), m(2, 3)})) return p;
    const Eigen::Matrix3d R = T.linear();
    if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > kUnitTolerance) {
        return problem(path + "rotation", "must be orthonormal (R^T R = I within 1e-6)");
    }
    if (R.determinant() < 0.0) return problem(path + "rotation", "is a reflection (determinant -1), not a rotation");
    return std::nullopt;
}

// ---- writing --------------------------------------------------------------------------------

nlohmann::ordered_json array3(const Eigen::Vector3d& v) { return nlohmann::ordered_json::array({v.x(), v.y(), v.z()}); }

nlohmann::ordered_json ordered_document(const SensorCalibration& cal) {
    const optics::SensorGeometry& g = cal.geometry;
    nlohmann::ordered_json doc;
    doc["format"] = kCalibrationFormat;
    doc["version"] = kCalibrationVersion;
    doc["name"] = cal.name;
    doc["serial"] = cal.serial;
    doc["units"] = "lengths mm, angles deg (keys *_deg), times s (keys *_s); camera frame x right / y down / z forward";
    doc["image"] = {{"width", g.camera.width}, {"height", g.camera.height}};
    doc["intrinsics"] = {{"fx", g.camera.fx}, {"fy", g.camera.fy}, {"u0", g.camera.u0}, {"v0", g.camera.v0}};
    doc["distortion"] = {{"model", "OpenCV (k1, k2, p1, p2, k3) on normalised air-side coordinates"},
                         {"k1", g.camera.k1}, {"k2", g.camera.k2}, {"p1", g.camera.p1}, {"p2", g.camera.p2},
                         {"k3", g.camera.k3}};
    doc["port"] = {{"normal", array3(g.port.normal)},       {"d0_mm", g.port.d0_mm},
                   {"glass_thickness_mm", g.port.glass_thickness_mm}, {"n_air", g.port.n_air},
                   {"n_glass", g.port.n_glass},             {"n_water", g.port.n_water}};
    nlohmann::ordered_json lasers = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < 2; ++i) {
        const optics::LineLaser& l = g.lasers[i];
        const LaserEmission& e = cal.lasers[i];
        lasers.push_back({{"id", e.id},
                          {"origin_mm", array3(l.origin_mm)},
                          {"central_dir", array3(l.central_dir)},
                          {"fan_dir", array3(l.fan_dir)},
                          {"fan_half_angle_deg", l.fan_half_angle_deg},
                          {"sheet_half_width_1e2_mm", e.sheet_half_width_1e2_mm},
                          {"power_W", e.power_w},
                          {"wavelength_nm", e.wavelength_nm}});
    }
    doc["lasers"] = lasers;
    doc["imager"] = {{"exposure_s", cal.exposure_s}};
    nlohmann::ordered_json rotation = nlohmann::ordered_json::array();
    for (Eigen::Index r = 0; r < 3; ++r) rotation.push_back(array3(cal.T_vehicle_camera.linear().row(r).transpose()));
    doc["vehicle"] = {{"frame", "FRD body frame: x forward, y starboard, z down (ArduSub / BlueROV)"},
                      {"T_vehicle_camera",
                       {{"rotation", rotation},
                        {"translation_mm", array3(cal.T_vehicle_camera.translation())},
                        {"note", "X_vehicle = rotation X_camera + translation_mm"}}}};
    return doc;
}

}  // namespace

SensorCalibration default_calibration() {
    SensorCalibration cal;
    const double tilt = 8.0 * kDegToRad;
    const Eigen::Vector3d towards_plus_y(0.0, std::sin(tilt), std::cos(tilt));
    const std::array<double, 2> laser_y{-30.0, -80.0};
    for (std::size_t i = 0; i < 2; ++i) {
        cal.geometry.lasers[i].origin_mm = {0.0, laser_y[i], 0.0};
        cal.geometry.lasers[i].central_dir = towards_plus_y;
        cal.geometry.lasers[i].fan_dir = {1.0, 0.0, 0.0};
        cal.geometry.lasers[i].fan_half_angle_deg = 30.0;
    }
    // Camera looking straight down: image u (camera x) along starboard, image v (camera y) aft,
    // optical axis down. Mounted 200 mm forward of and 150 mm below the vehicle origin (a
    // placeholder until the mounting is measured).
    Eigen::Matrix3d R;
    R << 0.0, -1.0, 0.0,  //
        1.0, 0.0, 0.0,    //
        0.0, 0.0, 1.0;
    cal.T_vehicle_camera.linear() = R;
    cal.T_vehicle_camera.translation() = Eigen::Vector3d(200.0, 0.0, 150.0);
    return cal;
}

std::optional<CalibrationProblem> validate(const SensorCalibration& cal) {
    if (auto p = validate_camera(cal.geometry.camera)) return p;
    if (auto p = validate_port(cal.geometry.port)) return p;
    for (std::size_t i = 0; i < 2; ++i)
        if (auto p = validate_laser(cal, i)) return p;
    if (auto p = finite("imager.exposure_s", {cal.exposure_s})) return p;
    if (cal.exposure_s <= 0.0 || cal.exposure_s > 1.0) return problem("imager.exposure_s", "must be in (0, 1] s");
    return validate_vehicle(cal.T_vehicle_camera);
}

SensorCalibration parse_calibration(const json& document) {
    if (!document.is_object()) refuse("(document)", "must be a JSON object");
    const bool strict = check_format_and_version(document);
    const DocumentReader reader(strict);
    reader.allow_only(document, "",
                      {"format", "version", "name", "serial", "units", "image", "intrinsics", "distortion", "port",
                       "lasers", "imager", "vehicle"});
    SensorCalibration cal = default_calibration();
    DocumentReader::informational_text(document, "units", "");
    cal.name = DocumentReader::text_or(document, "name", "", strict ? "" : "reference frame sensor");
    cal.serial = DocumentReader::text_or(document, "serial", "", "");
    read_image_and_camera(reader, document, cal.geometry.camera);
    read_port(reader, document, cal.geometry.port);
    read_lasers(reader, document, cal);
    read_imager_and_vehicle(reader, document, cal);
    if (const auto p = validate(cal)) throw std::runtime_error(p->message());
    return cal;
}

SensorCalibration read_calibration(const std::filesystem::path& path) {
    json doc;
    try {
        doc = io::read_json_file(path);
    } catch (const io::JsonInputError& e) {
        throw std::runtime_error(std::string("sensor calibration: ") + e.what());
    }
    // A reference frame's document carries its sensor under "sensor".
    const bool is_frame_document = doc.is_object() && doc.contains("sensor") &&
                                   !(doc.contains("format") && doc.at("format") == kCalibrationFormat);
    try {
        return parse_calibration(is_frame_document ? doc.at("sensor") : doc);
    } catch (const std::runtime_error& e) {
        throw std::runtime_error(std::string(e.what()) + " (in " + path.string() + ")");
    }
}

json calibration_to_json(const SensorCalibration& cal) { return json::parse(ordered_document(cal).dump()); }

void write_calibration(const std::filesystem::path& path, const SensorCalibration& cal) {
    if (const auto p = validate(cal)) throw std::runtime_error(p->message() + " (not written)");
    errno = 0;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) {
        const int error = errno;
        throw std::runtime_error("sensor calibration: cannot write " + path.string() + ": " + io::stream_failure_reason(out, error));
    }
    out << ordered_document(cal).dump(2) << '\n';
    out.close();
    if (!out) {
        const int error = errno;
        throw std::runtime_error("sensor calibration: writing " + path.string() + " failed: " + io::stream_failure_reason(out, error));
    }
}

bool same_calibration(const SensorCalibration& a, const SensorCalibration& b) {
    const optics::CameraIntrinsics& ca = a.geometry.camera;
    const optics::CameraIntrinsics& cb = b.geometry.camera;
    const optics::FlatPort& pa = a.geometry.port;
    const optics::FlatPort& pb = b.geometry.port;
    bool same = a.name == b.name && a.serial == b.serial && ca.fx == cb.fx && ca.fy == cb.fy && ca.u0 == cb.u0 &&
                ca.v0 == cb.v0 && ca.k1 == cb.k1 && ca.k2 == cb.k2 && ca.p1 == cb.p1 && ca.p2 == cb.p2 &&
                ca.k3 == cb.k3 && ca.width == cb.width && ca.height == cb.height && pa.normal == pb.normal &&
                pa.d0_mm == pb.d0_mm && pa.glass_thickness_mm == pb.glass_thickness_mm && pa.n_air == pb.n_air &&
                pa.n_glass == pb.n_glass && pa.n_water == pb.n_water && a.exposure_s == b.exposure_s &&
                a.T_vehicle_camera.matrix() == b.T_vehicle_camera.matrix();
    for (std::size_t i = 0; i < 2; ++i) {
        const optics::LineLaser& la = a.geometry.lasers[i];
        const optics::LineLaser& lb = b.geometry.lasers[i];
        const LaserEmission& ea = a.lasers[i];
        const LaserEmission& eb = b.lasers[i];
        same = same && la.origin_mm == lb.origin_mm && la.central_dir == lb.central_dir && la.fan_dir == lb.fan_dir &&
               la.fan_half_angle_deg == lb.fan_half_angle_deg && ea.id == eb.id &&
               ea.sheet_half_width_1e2_mm == eb.sheet_half_width_1e2_mm && ea.power_w == eb.power_w &&
               ea.wavelength_nm == eb.wavelength_nm;
    }
    return same;
}

}  // namespace slv::calibration
