#pragma once
// Checked access to the values of a scene JSON (docs/scene-format.md): every number finite and in
// its range, every refusal a std::runtime_error naming the field's path ("objects[2].radius_mm").
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace slv::sim::scene::fields {

// No coordinate or length of a scene is beyond 100 km.
inline constexpr double kMaxLengthMm = 1e8;

[[noreturn]] void refuse(const std::string& path, const std::string& why);

[[nodiscard]] std::string join(const std::string& path, const std::string& key);
[[nodiscard]] std::string index(const std::string& path, std::size_t i);

[[nodiscard]] const nlohmann::json& required(const nlohmann::json& object, const std::string& key, const std::string& path);
[[nodiscard]] const nlohmann::json& object(const nlohmann::json& parent, const std::string& key, const std::string& path);
[[nodiscard]] const nlohmann::json& array(const nlohmann::json& parent, const std::string& key, const std::string& path);
void require_object(const nlohmann::json& value, const std::string& path);

// A number in [min, max] (finite); `fallback` when the key is absent (the optional forms).
[[nodiscard]] double number(const nlohmann::json& parent, const std::string& key, const std::string& path, double min, double max);
[[nodiscard]] double number_or(const nlohmann::json& parent, const std::string& key, const std::string& path, double fallback, double min,
                               double max);
[[nodiscard]] double positive(const nlohmann::json& parent, const std::string& key, const std::string& path);
[[nodiscard]] double positive_or(const nlohmann::json& parent, const std::string& key, const std::string& path, double fallback);
[[nodiscard]] std::string text(const nlohmann::json& parent, const std::string& key, const std::string& path);
[[nodiscard]] std::string text_or(const nlohmann::json& parent, const std::string& key, const std::string& path,
                                  const std::string& fallback);
[[nodiscard]] bool flag_or(const nlohmann::json& parent, const std::string& key, const std::string& path, bool fallback);
[[nodiscard]] std::uint64_t count_or(const nlohmann::json& parent, const std::string& key, const std::string& path, std::uint64_t fallback);

// Three numbers within +-kMaxLengthMm.
[[nodiscard]] Eigen::Vector3d point(const nlohmann::json& value, const std::string& path);
[[nodiscard]] Eigen::Vector3d point(const nlohmann::json& parent, const std::string& key, const std::string& path);
// Three numbers, not all zero (a direction; its length does not matter).
[[nodiscard]] Eigen::Vector3d direction(const nlohmann::json& parent, const std::string& key, const std::string& path);
// An array of finite numbers, each in [min, max].
[[nodiscard]] std::vector<double> numbers_or(const nlohmann::json& parent, const std::string& key, const std::string& path, double min,
                                             double max);

}  // namespace slv::sim::scene::fields
