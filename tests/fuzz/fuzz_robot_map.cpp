// Fuzz target: any bytes as a robot map. The map reader and the check against the built-in HRP-2
// URDF must either accept the input or throw FormatError: no crash, hang or other exception.
#include <cstddef>
#include <cstdint>
#include <string>

#include "src/core/source_paths.hpp"
#include "formats/format_error.hpp"
#include "src/core/json_fields.hpp"
#include "src/robot/robot_map.hpp"
#include "src/robot/robot_map_guess.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const mimic::robot::UrdfSummary urdf =
        mimic::robot::read_urdf_summary(mimic::samples_source_dir() + "/robots/hrp2.urdf");
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        // A name without a folder: a posture file name resolves to a file that does not exist.
        const nlohmann::json document = mimic::parse_json_text(text, "fuzz.map.json");
        const mimic::robot::RobotMap map = mimic::robot::parse_robot_map(document, "fuzz.map.json");
        mimic::robot::check_robot_map(map, urdf);
    } catch (const mimic::FormatError&) {
    }
    return 0;
}
