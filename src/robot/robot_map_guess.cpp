#include "src/robot/robot_map_guess.hpp"

#include <algorithm>
#include <cctype>
#include <optional>
#include <set>

#include "formats/format_error.hpp"

namespace mimic::robot {

namespace {

enum class Side { none, left, right };

// Body-part words that may follow a one-letter side prefix, as in HRP-2's LLEG / RARM.
const std::set<std::string> kPartWords = {"leg",   "arm",   "hand",  "foot",     "wrist",
                                          "ankle", "sole",  "elbow", "shoulder", "hip",
                                          "knee",  "thigh", "shank", "palm",     "toe",
                                          "forearm", "shin", "calf"};
// Links that are never an HN element: fingers and sensors.
const std::set<std::string> kExcludedWords = {"index", "middle", "ring",   "little", "pinky",
                                              "thumb", "finger", "fingers", "imu",   "camera",
                                              "cam",   "lidar",  "sensor", "logo",   "rgb",
                                              "depth", "laser"};

struct LinkWords {
    const UrdfLink* link = nullptr;
    Side side = Side::none;
    std::vector<std::string> words;  // side words removed, "larm" -> "arm"
    bool excluded = false;
};

const char* side_name(Side side) { return side == Side::left ? "left" : "right"; }

Side own_side(std::vector<std::string>& words) {
    Side side = Side::none;
    for (auto& w : words) {
        if (w == "left" || w == "l") {
            side = Side::left;
            w.clear();
        } else if (w == "right" || w == "r") {
            side = Side::right;
            w.clear();
        } else if (w.size() > 1 && (w[0] == 'l' || w[0] == 'r') && kPartWords.count(w.substr(1))) {
            side = w[0] == 'l' ? Side::left : Side::right;
            w = w.substr(1);
        }
    }
    std::erase(words, std::string());
    return side;
}

std::vector<LinkWords> describe_links(const UrdfSummary& urdf) {
    std::vector<LinkWords> out;
    out.reserve(urdf.links.size());
    for (const auto& link : urdf.links) {
        LinkWords lw;
        lw.link = &link;
        lw.words = link_name_words(link.name);
        lw.side = own_side(lw.words);
        for (const auto& w : lw.words) lw.excluded = lw.excluded || kExcludedWords.count(w) > 0;
        out.push_back(std::move(lw));
    }
    // A link without a side word takes the side of its nearest sided ancestor ("hand" under
    // "left_elbow"). Links are sorted by name, so look ancestors up by name.
    auto find = [&](const std::string& name) -> const LinkWords* {
        const auto it = std::lower_bound(out.begin(), out.end(), name, [](const LinkWords& a,
                                                                          const std::string& n) {
            return a.link->name < n;
        });
        return it != out.end() && it->link->name == name ? &*it : nullptr;
    };
    for (auto& lw : out) {
        const LinkWords* at = &lw;
        while (at != nullptr && at->side == Side::none && !at->link->parent.empty()) {
            at = find(at->link->parent);
        }
        if (at != nullptr && lw.side == Side::none) lw.side = at->side;
    }
    return out;
}

bool has_word(const LinkWords& lw, const std::string& word) {
    return std::find(lw.words.begin(), lw.words.end(), word) != lw.words.end();
}

// Deepest in moving joints; at equal depth the body (fewer fixed joints) wins; then by name.
bool deeper(const UrdfLink* a, const UrdfLink* b) {
    if (a->moving_depth != b->moving_depth) return a->moving_depth > b->moving_depth;
    if (a->depth != b->depth) return a->depth < b->depth;
    return a->name < b->name;
}

bool nearer_root(const UrdfLink* a, const UrdfLink* b) {
    if (a->depth != b->depth) return a->depth < b->depth;
    return a->name < b->name;
}

struct Pick {
    const UrdfLink* link = nullptr;
    std::string word;
};

// The best link on `side` with one of `words`; with `in_order`, the first word with any match
// wins, otherwise all words compete.
Pick pick(const std::vector<LinkWords>& links, const std::vector<std::string>& words, Side side,
          bool in_order, bool (*better)(const UrdfLink*, const UrdfLink*)) {
    Pick best;
    for (const auto& word : words) {
        for (const auto& lw : links) {
            if (lw.excluded || lw.side != side || !has_word(lw, word)) continue;
            if (best.link == nullptr || better(lw.link, best.link)) best = {lw.link, word};
        }
        if (in_order && best.link != nullptr) break;
    }
    return best;
}

std::string join(const std::vector<std::string>& words) {
    std::string out;
    for (const auto& w : words) out += (out.empty() ? "" : ", ") + w;
    return out;
}

class Guesser {
public:
    explicit Guesser(const UrdfSummary& urdf) : urdf_(urdf), links_(describe_links(urdf)) {}

    RobotMapGuess run() {
        RobotMapGuess guess;
        guess.map.file = urdf_.file;
        guess.map.urdf = urdf_.file;
        guess_waist(guess);
        guess_chest_and_head(guess);
        for (Side side : {Side::left, Side::right}) {
            guess_wrist(guess, side);
            guess_foot(guess, side);
        }
        if (!missing_.empty()) {
            std::string text;
            for (const auto& m : missing_) text += (text.empty() ? "" : "; ") + m;
            throw FormatError(urdf_.file, "cannot guess the robot map: " + text);
        }
        return guess;
    }

private:
    void found(RobotMapGuess& guess, const std::string& element, const std::string& link,
               const std::string& why) {
        guess.matches.push_back(element + ": '" + link + "' (" + why + ")");
    }

    void guess_waist(RobotMapGuess& guess) {
        const Pick p = pick(links_, {"pelvis", "base", "waist"}, Side::none, true, nearer_root);
        if (p.link != nullptr) {
            guess.map.waist.link = p.link->name;
            found(guess, "waist", p.link->name, "word '" + p.word + "'");
        } else if (!urdf_.root.empty()) {
            guess.map.waist.link = urdf_.root;
            found(guess, "waist", urdf_.root, "no pelvis, base or waist link: the root link");
        } else {
            missing_.push_back("no link for 'waist' (tried pelvis, base, waist, the root)");
        }
    }

    void guess_chest_and_head(RobotMapGuess& guess) {
        const std::vector<std::string> chest_words = {"torso", "chest", "trunk", "thorax"};
        const Pick chest = pick(links_, chest_words, Side::none, true, deeper);
        if (chest.link != nullptr) {
            guess.map.chest.link = chest.link->name;
            found(guess, "chest", chest.link->name, "word '" + chest.word + "'");
        } else {
            missing_.push_back("no link for 'chest' (tried " + join(chest_words) + ")");
        }
        const Pick head = pick(links_, {"head", "neck"}, Side::none, true, deeper);
        if (head.link != nullptr) {
            guess.map.head.link = head.link->name;
            found(guess, "head", head.link->name, "word '" + head.word + "'");
        } else if (chest.link != nullptr) {
            guess.map.head.link = chest.link->name;
            guess.head_on_chest = true;
            found(guess, "head", chest.link->name,
                  "no head or neck link: the head rides on the chest link; give an offset");
        } else {
            missing_.push_back("no link for 'head' (tried head, neck, then the chest link)");
        }
    }

    void guess_wrist(RobotMapGuess& guess, Side side) {
        const std::string element = std::string(side_name(side)) + "_wrist";
        WristElement& wrist = side == Side::left ? guess.map.left_wrist : guess.map.right_wrist;
        const std::vector<std::string> hand_words = {"wrist", "hand", "palm"};
        const std::vector<std::string> arm_words = {"elbow", "forearm", "arm", "shoulder"};
        if (const Pick p = pick(links_, hand_words, side, true, deeper); p.link != nullptr) {
            wrist.link = p.link->name;
            found(guess, element, p.link->name, "word '" + p.word + "'");
        } else if (const Pick a = pick(links_, arm_words, side, false, deeper); a.link != nullptr) {
            wrist.link = a.link->name;
            (side == Side::left ? guess.left_wrist_at_arm_end : guess.right_wrist_at_arm_end) = true;
            found(guess, element, a.link->name,
                  "no wrist, hand or palm link: the end of the arm chain; give an offset");
        } else {
            missing_.push_back("no link for '" + element + "' (tried " + join(hand_words) + ", " +
                               join(arm_words) + " on the " + side_name(side) + " side)");
        }
    }

    void guess_foot(RobotMapGuess& guess, Side side) {
        const std::string element = std::string(side_name(side)) + "_foot";
        FootElement& foot = side == Side::left ? guess.map.left_foot : guess.map.right_foot;
        const Pick sole = pick(links_, {"sole"}, side, true, deeper);
        const std::vector<std::string> leg_words = {"knee", "shank", "shin", "calf",
                                                    "leg",  "thigh", "hip"};
        if (const Pick p = pick(links_, {"ankle", "foot"}, side, true, deeper); p.link != nullptr) {
            foot.link = p.link->name;
            found(guess, element, p.link->name, "word '" + p.word + "'");
        } else if (sole.link != nullptr) {
            foot.link = urdf_.body_of(sole.link->name);
            found(guess, element, foot.link, "no ankle or foot link: carries '" +
                                                 sole.link->name + "'");
        } else if (const Pick l = pick(links_, leg_words, side, false, deeper); l.link != nullptr) {
            foot.link = l.link->name;
            found(guess, element, l.link->name, "no ankle or foot link: the end of the leg chain");
        } else {
            missing_.push_back("no link for '" + element + "' (tried ankle, foot, sole, " +
                               join(leg_words) + " on the " + side_name(side) + " side)");
            return;
        }
        if (sole.link != nullptr && sole.link->name != foot.link &&
            urdf_.body_of(sole.link->name) == urdf_.body_of(foot.link)) {
            foot.sole.frame = sole.link->name;
            found(guess, element + ".sole.frame", sole.link->name, "word 'sole'");
        }
    }

    const UrdfSummary& urdf_;
    std::vector<LinkWords> links_;
    std::vector<std::string> missing_;
};

}  // namespace

std::vector<std::string> link_name_words(const std::string& name) {
    std::vector<std::string> words;
    std::string word;
    auto flush = [&] {
        if (!word.empty()) words.push_back(word);
        word.clear();
    };
    for (std::size_t i = 0; i < name.size(); ++i) {
        const auto c = static_cast<unsigned char>(name[i]);
        if (!std::isalnum(c)) {
            flush();
            continue;
        }
        if (!word.empty()) {
            const auto prev = static_cast<unsigned char>(name[i - 1]);
            const bool camel = std::islower(prev) && std::isupper(c);  // "LeftHand"
            const bool digits = (std::isdigit(prev) != 0) != (std::isdigit(c) != 0);  // "JOINT0"
            if (camel || digits) flush();
        }
        word += static_cast<char>(std::tolower(c));
    }
    flush();
    return words;
}

RobotMapGuess guess_robot_map(const UrdfSummary& urdf) { return Guesser(urdf).run(); }

}  // namespace mimic::robot
