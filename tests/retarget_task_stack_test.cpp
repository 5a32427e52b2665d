// The task stack as data: the built-in feet-fixed stack and the messages for wrong files.
#include <gtest/gtest.h>

#include <fstream>

#include "formats/format_error.hpp"
#include "src/retarget/task_stack.hpp"
#include "tests/test_support.hpp"

namespace {

using namespace mimic;
using namespace mimic::retarget;

std::vector<std::vector<TargetKind>> targets_of(const TaskStack& s) {
    std::vector<std::vector<TargetKind>> out;
    for (const auto& level : s.levels) {
        out.emplace_back();
        for (const auto& t : level) out.back().push_back(t.target);
    }
    return out;
}

using K = TargetKind;

TEST(TaskStack, BuiltInThesisStackIsChapter4Order) {
    const TaskStack s = builtin_task_stack("thesis_8_levels");
    const std::vector<std::vector<K>> expected{{K::left_foot, K::right_foot}, {K::com}, {K::head_position},
                                               {K::left_wrist}, {K::right_wrist}, {K::chest}, {K::waist},
                                               {K::head}, {K::posture}};
    EXPECT_EQ(targets_of(s), expected);
    EXPECT_EQ(s.total_rows(30), 12 + 2 + 3 + 6 + 6 + 3 + 3 + 3 + 30);
}

TEST(TaskStack, BuiltInFeetFixedPutsBothWristsInOneLevel) {
    const TaskStack s = builtin_task_stack("feet_fixed");
    const std::vector<std::vector<K>> expected{{K::left_foot, K::right_foot}, {K::com}, {K::head_position},
                                               {K::left_wrist, K::right_wrist}, {K::chest}, {K::waist},
                                               {K::head}, {K::posture}};
    EXPECT_EQ(targets_of(s), expected);
    EXPECT_EQ(s.file, "samples/stacks/feet_fixed.json");
    const std::vector<double> wrist_weights{1, 1, 1, 0.01, 0.01, 0.01};
    EXPECT_EQ(s.levels[3][0].weights, wrist_weights);
    EXPECT_EQ(s.levels[3][1].weights, wrist_weights);  // the two wrists alike
    EXPECT_DOUBLE_EQ(s.levels[7][0].gain, 0.1);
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

TEST(TaskStack, TheWaistIsAHeadingAndHeadFirstPutsTheHeadsDirectionAboveItsPosition) {
    const TaskStack s = builtin_task_stack("feet_fixed");
    EXPECT_TRUE(s.heading(K::waist));  // the HN waist vector lies on the floor: its yaw only
    EXPECT_FALSE(s.heading(K::chest));
    EXPECT_FALSE(s.heading(K::head));
    const TaskStack h = builtin_task_stack("head_first");
    const std::vector<std::vector<K>> expected{{K::left_foot, K::right_foot}, {K::com}, {K::head}, {K::head_position},
                                               {K::left_wrist, K::right_wrist}, {K::chest}, {K::waist}, {K::posture}};
    EXPECT_EQ(targets_of(h), expected);
    EXPECT_TRUE(h.heading(K::waist));
    // A heading takes one weight; the types of other targets do not allow it.
    EXPECT_EQ(message_of(R"({"levels": [{"tasks": [{"type": "heading", "target": "head", "weights": [2]}]}]})"), "accepted");
    EXPECT_NE(message_of(R"({"levels": [{"tasks": [{"type": "heading", "target": "head", "weights": [1, 1, 1]}]}]})")
                  .find("a list of 1 positive weights"),
              std::string::npos);
    EXPECT_NE(message_of(R"({"levels": [{"tasks": [{"type": "heading", "target": "com"}]}]})").find("'com_ground'"),
              std::string::npos);
}

TEST(TaskStack, WrongFilesNameTheKey) {
    EXPECT_EQ(message_of(R"({"levels": []})"), "s.json: key 'levels': expected a non-empty list of levels, [] is not one");
    EXPECT_NE(message_of(R"({"levels": [{"tasks": [{"type": "pose", "target": "left_hand"}]}]})")
                  .find("key 'levels.0.tasks.0.target': expected one of left_foot, right_foot, com"),
              std::string::npos);
    EXPECT_EQ(message_of(R"({"levels": [{"tasks": [{"type": "position", "target": "chest"}]}]})"),
              "s.json: key 'levels.0.tasks.0.type': expected 'orientation_vector' or 'heading' (the type of target 'chest'), "
              "'position' is not one");
    EXPECT_NE(message_of(R"({"levels": [{"tasks": [{"type": "com_ground", "target": "com", "gain": 2}]}]})")
                  .find("key 'levels.0.tasks.0.gain'"),
              std::string::npos);
    EXPECT_NE(message_of(R"({"levels": [{"tasks": [{"type": "com_ground", "target": "com"}]},
                                        {"tasks": [{"type": "com_ground", "target": "com"}]}]})")
                  .find("key 'levels.1.tasks.0.target': expected a target not used by an earlier task"),
              std::string::npos);
    EXPECT_NE(message_of(R"({"levels": [{"tasks": [{"type": "pose", "target": "left_wrist", "weights": [1, 1]}]}]})")
                  .find("key 'levels.0.tasks.0.weights': expected a list of 6 positive weights (one per row)"),
              std::string::npos);
    EXPECT_NE(message_of(R"({"levels": [{"tasks": [{"type": "com_ground", "target": "com", "speed": 1}]}]})")
                  .find("speed"),
              std::string::npos);
}

}  // namespace
