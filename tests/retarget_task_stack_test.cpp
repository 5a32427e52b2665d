// The task stack as data: the built-in feet-fixed stack and the messages for wrong files.
#include <gtest/gtest.h>

#include <fstream>

#include "formats/format_error.hpp"
#include "src/retarget/task_stack.hpp"
#include "tests/test_support.hpp"

namespace {

using namespace mimic;
using namespace mimic::retarget;

TEST(TaskStack, BuiltInFeetFixedIsTheThesisStack) {
    const TaskStack s = builtin_task_stack("feet_fixed");
    ASSERT_EQ(s.levels.size(), 8u);
    ASSERT_EQ(s.levels[0].size(), 2u);
    EXPECT_EQ(s.levels[0][0].target, TargetKind::left_foot);
    EXPECT_EQ(s.levels[0][1].target, TargetKind::right_foot);
    const TargetKind order[] = {TargetKind::com, TargetKind::head_position, TargetKind::left_wrist,
                                TargetKind::right_wrist, TargetKind::chest, TargetKind::waist, TargetKind::head};
    for (int l = 1; l < 8; ++l) {
        ASSERT_EQ(s.levels[std::size_t(l)].size(), 1u);
        EXPECT_EQ(s.levels[std::size_t(l)][0].target, order[l - 1]) << "level " << l + 1;
    }
    EXPECT_EQ(s.total_rows(30), 12 + 2 + 3 + 6 + 6 + 3 + 3 + 3);
    EXPECT_EQ(s.file, "samples/stacks/feet_fixed.json");
}

std::string message_of(const std::string& json) {
    const std::string path = test::temp_dir("stack") + "/s.json";
    std::ofstream(path) << json;
    try {
        read_task_stack(path);
    } catch (const FormatError& e) {
        const std::string what = e.what();
        return what.substr(what.find("s.json"));
    }
    return "accepted";
}

TEST(TaskStack, WrongFilesNameTheKey) {
    EXPECT_EQ(message_of(R"({"levels": []})"), "s.json: key 'levels': expected a non-empty list of levels, [] is not one");
    EXPECT_NE(message_of(R"({"levels": [{"tasks": [{"type": "pose", "target": "left_hand"}]}]})")
                  .find("key 'levels.0.tasks.0.target': expected one of left_foot, right_foot, com"),
              std::string::npos);
    EXPECT_EQ(message_of(R"({"levels": [{"tasks": [{"type": "position", "target": "chest"}]}]})"),
              "s.json: key 'levels.0.tasks.0.type': expected 'orientation_vector' (the type of target 'chest'), "
              "'position' is not one");
    EXPECT_NE(message_of(R"({"levels": [{"tasks": [{"type": "com_ground", "target": "com", "gain": 2}]}]})")
                  .find("key 'levels.0.tasks.0.gain'"),
              std::string::npos);
    EXPECT_NE(message_of(R"({"levels": [{"tasks": [{"type": "com_ground", "target": "com"}]},
                                        {"tasks": [{"type": "com_ground", "target": "com"}]}]})")
                  .find("key 'levels.1.tasks.0.target': expected a target not used by an earlier task"),
              std::string::npos);
    EXPECT_NE(message_of(R"({"levels": [{"tasks": [{"type": "com_ground", "target": "com", "speed": 1}]}]})")
                  .find("speed"),
              std::string::npos);
}

}  // namespace
