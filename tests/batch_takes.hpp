// More real takes for the batch tests: copies of a shared take turned rigidly about its vertical
// axis (the floor calibration undoes the turn, so every copy is a valid, different take), written
// as TRC into "<dir>/copy_NN/<stem>.trc" (the same stem each time, so the batch must name the
// output folders apart).
#pragma once

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "formats/capture_file.hpp"
#include "formats/marker_writers.hpp"
#include "src/hn/hn_take.hpp"

namespace mimic::test {

inline std::vector<std::string> turned_copies(const std::string& source, const std::filesystem::path& dir, int count,
                                              int first = 0) {
    const MarkerTake original = read_marker_file(source);
    const std::string up = hn::build_human_take(original).calibration.up_axis;  // "+z" or "+y"
    const Eigen::Vector3d axis = up == "+y" ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
    std::vector<std::string> paths;
    for (int k = first; k < first + count; ++k) {
        MarkerTake copy = original;
        const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.3 * (k + 1), axis).toRotationMatrix();
        for (std::size_t f = 0; f < copy.frame_count(); ++f)
            for (std::size_t m = 0; m < copy.marker_count(); ++m)
                if (copy.visible(f, m)) copy.at(f, m) = turn * copy.at(f, m);
        char folder[32];
        std::snprintf(folder, sizeof folder, "copy_%02d", k);
        std::filesystem::create_directories(dir / folder);
        const std::string path = (dir / folder / (std::filesystem::path(source).stem().string() + ".trc")).string();
        write_trc(copy, path);
        paths.push_back(path);
    }
    return paths;
}

}  // namespace mimic::test
