// libFuzzer target: a sensor calibration file (docs/calibration-format.md) and the sensor geometry
// read from any calibration document, then checked, as every tool reads `--calibration`.
#include <cstddef>
#include <cstdint>
#include <exception>

#include "fuzz_input_file.hpp"
#include "slv/calibration/calibration_file.hpp"
#include "slv/calibration/sensor_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const slv::fuzz::InputFile file(data, size, ".json");
    try {
        const auto calibration = slv::calibration::read_calibration(file.path());
        (void)slv::calibration::validate(calibration);
    } catch (const std::exception&) {
    }
    try {
        (void)slv::calibration::read_sensor_geometry(file.path());
    } catch (const std::exception&) {
    }
    return 0;
}
