#include "src/retarget/targets_csv.hpp"

#include <Eigen/Geometry>

#include "formats/atomic_file.hpp"
#include "formats/format_error.hpp"

namespace mimic::retarget {

void write_targets_csv(const std::vector<FrameTargets>& targets, double rate_hz, const std::string& path) {
    write_file_atomically(path, [&](std::ostream& out) {
        out.imbue(std::locale::classic());
        out.precision(9);
        out << "time,stance,com_x,com_y,head_x,head_y,head_z";
        for (const char* w : {"left_wrist", "right_wrist"})
            for (const char* c : {"_x", "_y", "_z", "_qw", "_qx", "_qy", "_qz"}) out << ',' << w << c;
        for (const char* d : {"chest", "waist", "head_dir"})
            for (const char* c : {"_x", "_y", "_z"}) out << ',' << d << c;
        out << '\n';
        Eigen::VectorXd row(28);
        for (std::size_t i = 0; i < targets.size(); ++i) {
            const FrameTargets& t = targets[i];
            const Eigen::Quaterniond lq(t.left_wrist.R), rq(t.right_wrist.R);
            row << t.com, t.head_position, t.left_wrist.p, lq.w(), lq.x(), lq.y(), lq.z(), t.right_wrist.p, rq.w(),
                rq.x(), rq.y(), rq.z(), t.chest, t.waist, t.head;
            if (!row.allFinite()) throw FormatError(path, "target of frame " + std::to_string(i) + " is not finite");
            out << double(i) / rate_hz << ',' << balance::stance_name(t.stance);
            for (Eigen::Index c = 0; c < row.size(); ++c) out << ',' << row[c];
            out << '\n';
        }
    });
}

}  // namespace mimic::retarget
