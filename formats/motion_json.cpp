#include "formats/motion_json.hpp"

#include "formats/atomic_file.hpp"

namespace mimic {

void write_motion_json(const RobotMotion& m, const nlohmann::json& provenance, const std::string& path) {
    nlohmann::json j;
    j["robot"] = m.robot;
    j["rate_hz"] = m.rate_hz;
    j["frames"] = m.frame_count();
    j["duration_s"] = m.times.empty() ? 0.0 : m.times.back() - m.times.front();
    j["motion_csv"] = "motion.csv";
    j["columns"] = {"time", "base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz", "<joint_names>"};
    j["units"] = "s, m, quaternion w x y z (world <- base), joint rad (prismatic m)";
    j["joint_names"] = m.joint_names;
    j["provenance"] = provenance;
    write_file_atomically(path, [&](std::ostream& out) { out << j.dump(2) << '\n'; });
}

}  // namespace mimic
