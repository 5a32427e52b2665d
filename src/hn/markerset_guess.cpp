#include "markerset_guess.hpp"

#include "src/hn/virtual_points.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

namespace mimic::hn {

using P = MarkerPart;

namespace {

using Labels = std::vector<std::string>;
using Alternatives = std::vector<Labels>;

// The labels of each part and side, in the take's order.
struct PartTable {
    std::map<std::pair<P, char>, Labels> labels;
    const Labels& of(P p, char side = 0) const {
        static const Labels none;
        const auto it = labels.find({p, side});
        return it == labels.end() ? none : it->second;
    }
};

Labels join(std::initializer_list<Labels> parts) {
    Labels out;
    for (const auto& p : parts)
        for (const auto& l : p)
            if (!l.empty() && std::find(out.begin(), out.end(), l) == out.end()) out.push_back(l);
    return out;
}
Labels all_of(std::initializer_list<std::string> names) {
    Labels out;
    for (const auto& n : names) {
        if (n.empty()) return {};
        out.push_back(n);
    }
    return out;
}
void add_alternative(Alternatives& alts, Labels alt) {
    if (alt.empty()) return;
    for (const auto& a : alts)
        if (a == alt) return;
    alts.push_back(std::move(alt));
}

// Parts that pair across the body, for the left-right check.
constexpr P kPairedParts[] = {P::head_front, P::head_back, P::head_side, P::shoulder, P::shoulder_front,
                              P::shoulder_back, P::elbow_lateral, P::wrist_radial, P::wrist_ulnar, P::wrist,
                              P::asis, P::psis, P::knee_lateral, P::ankle_lateral, P::heel, P::toe, P::mt5};

std::string fmt(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

// A head assumed from C7 and the acromia when the take has no head marker (OpenCap's video markers
// stop at C7). Adult estimates, not measurements:
//  - de Leva 1996 (J. Biomech. 29(9) 1223-1230, Table 1, from Zatsiorsky-Seluyanov's data): the head
//    and neck segment from the vertex to C7 (CERV) is about 0.24 m long in adults of either sex;
//  - a head band's markers sit about 0.10 m below the vertex (the built-in Plug-in Gait and guessed
//    profiles' head_top_offset_m), so their centroid, which is what head_centre is in a marked set,
//    is about 0.24 - 0.10 = 0.14 m from C7 along the head;
//  - C7's spinous process is at the back of the neck while the head's centre is over the neck's
//    front half; standing upright, the head band's centroid is taken 0.06 m in front of C7.
//  - the band's front-back and left-right half spans (head length about 0.19 m and breadth about
//    0.15 m in adults) place the front/back and left/right points: 0.10 m and 0.075 m.
constexpr double kHeadAboveC7 = 0.14;
constexpr double kHeadBeforeC7 = 0.06;
constexpr double kHeadHalfLength = 0.10;
constexpr double kHeadHalfBreadth = 0.075;

class Guesser {
public:
    Guesser(const MarkerTake& take, MarkerSetGuess& out) : take_(take), out_(out) {}

    void read_labels() {
        for (const auto& label : take_.names()) {
            const LabelReading r = read_marker_label(label);
            if (r.part == P::none) {
                out_.unplaced.push_back(label + ": no naming pattern fits '" + r.key + "'");
                continue;
            }
            out_.placed.push_back({label, r.side, r.part});
            table_.labels[{r.part, r.side}].push_back(label);
        }
    }

    void check_standing_frame() {
        choose_standing_frame();
        const std::size_t f = out_.standing_frame;
        out_.checks.push_back("standing frame " + std::to_string(f) + " (the frame of the first 3 s with the most "
                              "of these markers measured)");
        // Up: the lab axis nearest the feet-to-head direction (labs are Y-up or Z-up).
        const auto head = centroid(heads(), f);
        const auto shoulders = centroid(join({table_.of(P::shoulder, 'L'), table_.of(P::shoulder, 'R'),
                                              table_.of(P::shoulder_front, 'L'), table_.of(P::shoulder_front, 'R'),
                                              table_.of(P::shoulder_back, 'L'), table_.of(P::shoulder_back, 'R')}),
                                        f);
        const auto feet = centroid(feet_labels(), f);
        const auto top = head ? head : shoulders;
        if (!top || !feet) {
            out_.checks.push_back("not checked: no head or shoulder markers, or no foot markers, measured there");
            return;
        }
        Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
        double best = -2.0;
        for (int a = 0; a < 3; ++a)
            for (double s : {1.0, -1.0}) {
                Eigen::Vector3d axis = Eigen::Vector3d::Zero();
                axis[a] = s;
                const double d = axis.dot((*top - *feet).normalized());
                if (d > best) best = d, up = axis;
            }
        up_ = up;
        check_head_on_top(f, head, shoulders);
        check_wrists_below_shoulders(f);
        check_left_is_left(f);
    }

    void build_profile(const std::string& name) {
        nlohmann::ordered_json j;
        j["name"] = name;
        j["title"] = "Guessed by mimic markerset guess from the labels of " + take_.provenance.file;
        j["notes"] = "Made from the take's labels by naming patterns and checked on its standing frame " +
                     std::to_string(out_.standing_frame) +
                     ". Read it before use: each landmark is a list of alternatives (marker lists whose centroid "
                     "it is), the first whose markers all exist is used for the whole take. A name starting with "
                     "'?' is a placeholder: no label of the take was read as that marker. Format: docs/hn-model.md, "
                     "\"Marker-set profiles\".";
        const bool top = !table_.of(P::head_top).empty();
        j["head_top_offset_m"] = top ? 0.0 : 0.1;
        landmarks(j["landmarks"]);
        if (!virtual_json_.empty()) j["virtual"] = virtual_json_;
        nlohmann::ordered_json elements = nlohmann::ordered_json::object();
        // Built explicitly: a brace list of string pairs would read as an object.
        auto cross = [](const char* a, const char* b, const char* c, const char* d) {
            nlohmann::ordered_json rule = nlohmann::ordered_json::object();
            rule["cross"] = nlohmann::ordered_json::array({nlohmann::ordered_json::array({a, b}),
                                                           nlohmann::ordered_json::array({c, d})});
            rule["neutral"] = true;
            return rule;
        };
        if (head_from_temples_) elements["head_forward"] = cross("head_right", "head_left", "temple_centre", "head_top");
        if (chest_from_shoulders_)
            elements["chest_normal"] = cross("shoulder_right", "shoulder_left", "chest_front", "shoulder_centre");
        if (!elements.empty()) j["elements"] = elements;
        // Landmarks only the replaced default rules used: left out, so the profile holds no
        // placeholder nobody reads.
        if (head_from_temples_) j["landmarks"].erase("head_front"), j["landmarks"].erase("head_back");
        if (chest_from_shoulders_) j["landmarks"].erase("chest_back");
        const auto segs = segments();
        if (!segs.empty()) j["segments"] = segs;
        out_.profile_json = j.dump(2) + "\n";
    }

private:
    Labels heads() const {
        return join({table_.of(P::head_front, 'L'), table_.of(P::head_front, 'R'), table_.of(P::head_back, 'L'),
                     table_.of(P::head_back, 'R'), table_.of(P::head_side, 'L'), table_.of(P::head_side, 'R'),
                     table_.of(P::head_top), table_.of(P::head_front_middle), table_.of(P::head_back_middle)});
    }
    Labels feet_labels() const {
        Labels out;
        for (char s : {'L', 'R'})
            out = join({out, table_.of(P::heel, s), table_.of(P::toe, s), table_.of(P::mt1, s), table_.of(P::mt5, s),
                        table_.of(P::ankle_lateral, s)});
        return out;
    }

    std::optional<Eigen::Vector3d> position(const std::string& label, std::size_t f) const {
        const int m = take_.find(label);
        if (m < 0 || !take_.visible(f, std::size_t(m))) return std::nullopt;
        return Eigen::Vector3d(take_.at(f, std::size_t(m)));
    }
    std::optional<Eigen::Vector3d> centroid(const Labels& labels, std::size_t f) const {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        int n = 0;
        for (const auto& l : labels)
            if (auto p = position(l, f)) sum += *p, ++n;
        if (!n) return std::nullopt;
        return sum / double(n);
    }

    void choose_standing_frame() {
        const std::size_t frames = take_.frame_count();
        const std::size_t window = std::min<std::size_t>(frames, std::size_t(std::max(1.0, 3.0 * take_.rate_hz())));
        std::size_t best = 0, best_count = 0;
        for (std::size_t f = 0; f < window; ++f) {
            std::size_t n = 0;
            for (const auto& g : out_.placed) n += position(g.label, f).has_value();
            if (n > best_count) best = f, best_count = n;
        }
        out_.standing_frame = best;
    }

    void fail(const std::string& what) {
        out_.checks.push_back("FAILED: " + what);
        out_.checks_passed = false;
    }

    void check_head_on_top(std::size_t f, const std::optional<Eigen::Vector3d>& head,
                           const std::optional<Eigen::Vector3d>& shoulders) {
        if (!head) {
            out_.checks.push_back("head on top: no head marker measured at the standing frame");
            return;
        }
        double highest_else = -1e300;
        std::string which;
        for (const auto& g : out_.placed) {
            // The head's own parts come first in MarkerPart; the arms may be raised (the wrists'
            // own check says so).
            if (g.part <= P::head_back_middle || (g.part >= P::upper_arm && g.part <= P::hand)) continue;
            if (auto p = position(g.label, f); p && p->dot(up_) > highest_else) highest_else = p->dot(up_), which = g.label;
        }
        std::string low;
        for (const auto& l : heads())
            if (auto p = position(l, f); p && p->dot(up_) <= highest_else) low += " " + l;
        if (!low.empty()) fail("head on top: head markers" + low + " are not above " + which);
        else
            out_.checks.push_back("head on top: the head markers are " +
                                  fmt("%.0f mm", 1e3 * (head->dot(up_) - (shoulders ? shoulders->dot(up_) : highest_else))) +
                                  " above the shoulders (up axis " + axis_name(up_) + ")");
    }

    void check_wrists_below_shoulders(std::size_t f) {
        for (char s : {'L', 'R'}) {
            const auto wrist = centroid(join({table_.of(P::wrist_radial, s), table_.of(P::wrist_ulnar, s),
                                              table_.of(P::wrist, s)}),
                                        f);
            const auto shoulder = centroid(join({table_.of(P::shoulder, s), table_.of(P::shoulder_front, s),
                                                 table_.of(P::shoulder_back, s)}),
                                           f);
            const std::string side = s == 'L' ? "left" : "right";
            if (!wrist || !shoulder) {
                out_.checks.push_back(side + " wrist below the shoulder: not checked (not both measured)");
                continue;
            }
            const double below = (*shoulder - *wrist).dot(up_);
            if (below > 0.0) out_.checks.push_back(side + " wrist " + fmt("%.0f mm", 1e3 * below) + " below the shoulder");
            else fail(side + " wrist " + fmt("%.0f mm", -1e3 * below) + " above the shoulder (arms raised, or labels mixed up)");
        }
    }

    // Forward from the body's own front-back pairs, none of which depends on the side labels: heel
    // to toe, PSIS to ASIS, back to front of the head and the chest.
    void check_left_is_left(std::size_t f) {
        Eigen::Vector3d forward = Eigen::Vector3d::Zero();
        auto add = [&](const Labels& back, const Labels& front) {
            const auto b = centroid(back, f), a = centroid(front, f);
            if (!a || !b) return;
            Eigen::Vector3d d = *a - *b;
            d -= d.dot(up_) * up_;
            if (d.norm() > 1e-3) forward += d.normalized();
        };
        for (char s : {'L', 'R'}) add(table_.of(P::heel, s), join({table_.of(P::toe, s), table_.of(P::mt1, s), table_.of(P::mt5, s)}));
        add(join({table_.of(P::psis, 'L'), table_.of(P::psis, 'R'), table_.of(P::sacrum)}),
            join({table_.of(P::asis, 'L'), table_.of(P::asis, 'R')}));
        add(join({table_.of(P::head_back, 'L'), table_.of(P::head_back, 'R'), table_.of(P::head_back_middle)}),
            join({table_.of(P::head_front, 'L'), table_.of(P::head_front, 'R'), table_.of(P::head_front_middle)}));
        add(join({table_.of(P::c7), table_.of(P::t10)}), join({table_.of(P::clavicle), table_.of(P::sternum)}));
        if (forward.norm() < 0.5) {
            out_.checks.push_back("left is left: not checked (no front-back marker pair measured)");
            return;
        }
        const Eigen::Vector3d left = up_.cross(forward.normalized());
        std::vector<P> right_way, wrong_way;
        double widest = 0.0;
        for (P p : kPairedParts) {
            const auto l = centroid(table_.of(p, 'L'), f), r = centroid(table_.of(p, 'R'), f);
            if (!l || !r) continue;
            const double d = (*l - *r).dot(left);
            if (d > 0.02) right_way.push_back(p), widest = std::max(widest, d);
            else if (d < -0.02) wrong_way.push_back(p);
        }
        if (wrong_way.empty()) {
            out_.checks.push_back("left is left: " + std::to_string(right_way.size()) + " left-right pairs, each left "
                                  "marker on the performer's left (widest apart " + fmt("%.0f mm", 1e3 * widest) + ")");
            return;
        }
        // A lab that labels sides from the camera's view: every pair mirrored. Otherwise the pairs
        // that disagree with the rest were swapped by hand.
        const bool all = wrong_way.size() > right_way.size();
        const std::vector<P>& swap = wrong_way;
        std::string names;
        for (P p : swap) names += std::string(names.empty() ? "" : ", ") + marker_part_name(p);
        if (all) {
            std::set<P> parts;
            for (const auto& entry : table_.labels)
                if (entry.first.second) parts.insert(entry.first.first);
            for (P p : parts) key_swaps_.push_back({p, 'L'}), key_swaps_.push_back({p, 'R'});
            out_.corrections.push_back("every left label sits on the performer's right (" + names +
                                       "): sides swapped throughout");
        } else {
            for (P p : swap) key_swaps_.push_back({p, 'L'}), key_swaps_.push_back({p, 'R'});
            out_.corrections.push_back("left and right swapped for " + names + " (on the other side than " +
                                       std::to_string(right_way.size()) + " other pairs)");
        }
        apply_swaps();
        out_.checks.push_back("left is left: corrected, see the corrections");
    }

    void apply_swaps() {
        std::map<std::pair<P, char>, Labels> swapped = table_.labels;
        for (const auto& key : key_swaps_) {
            const std::pair<P, char> other{key.first, key.second == 'L' ? 'R' : 'L'};
            const auto it = table_.labels.find(other);
            if (it == table_.labels.end()) swapped.erase(key);
            else swapped[key] = it->second;
        }
        table_.labels = swapped;
        for (auto& g : out_.placed)
            for (const auto& [key, labels] : table_.labels)
                if (std::find(labels.begin(), labels.end(), g.label) != labels.end()) g.side = key.second;
    }

    static std::string axis_name(const Eigen::Vector3d& a) {
        for (int i = 0; i < 3; ++i)
            if (std::abs(a[i]) > 0.5) return std::string(a[i] > 0 ? "+" : "-") + "xyz"[i];
        return "?";
    }

    // A single-marker part: the first label, the others listed as unplaced.
    std::string single(P p, char side) {
        const Labels& l = table_.of(p, side);
        for (std::size_t i = 1; i < l.size(); ++i)
            if (std::find(extra_.begin(), extra_.end(), l[i]) == extra_.end()) {
                extra_.push_back(l[i]);
                out_.unplaced.push_back(l[i] + ": a second " + std::string(side == 'L' ? "left " : side == 'R' ? "right " : "") +
                                        marker_part_name(p) + " (" + l.front() + " is used)");
            }
        return l.empty() ? std::string() : l.front();
    }

    std::string shoulder_label(char s) {
        for (P p : {P::shoulder, P::shoulder_front, P::shoulder_back})
            if (const std::string l = single(p, s); !l.empty()) return l;
        return {};
    }

    // No head marker at all, but C7 and both shoulders: virtual head points (virtual_points.hpp) in
    // the frame of C7, the right and the left shoulder, placed at the standing frame (or the first
    // frame that has the three) from the estimates above. Rigid with the trunk: the head they give
    // turns with the chest.
    bool virtual_head_points(const std::string& c7) {
        if (!heads().empty() || c7.empty()) return false;
        const std::string rs = shoulder_label('R'), ls = shoulder_label('L');
        if (rs.empty() || ls.empty()) return false;
        std::optional<std::size_t> frame;
        for (std::size_t k = 0; k < take_.frame_count() && !frame; ++k) {
            const std::size_t f = (out_.standing_frame + k) % take_.frame_count();
            if (position(c7, f) && position(rs, f) && position(ls, f)) frame = f;
        }
        if (!frame) return false;
        const Eigen::Vector3d p0 = *position(c7, *frame), p1 = *position(rs, *frame), p2 = *position(ls, *frame);
        Eigen::Vector3d left = p2 - p1;
        left -= left.dot(up_) * up_;
        if (left.norm() < 0.05) return false;  // shoulders not side by side: no lateral axis
        left.normalize();
        const Eigen::Vector3d forward = left.cross(up_);  // x forward, y left, z up
        const Eigen::Vector3d centre = p0 + kHeadAboveC7 * up_ + kHeadBeforeC7 * forward;
        const std::array<Eigen::Vector3d, 5> targets{centre, centre + kHeadHalfLength * forward,
                                                     centre - kHeadHalfLength * forward, centre + kHeadHalfBreadth * left,
                                                     centre - kHeadHalfBreadth * left};
        const std::array<const char*, 5> names{"vHEAD", "vHEAD_FRONT", "vHEAD_BACK", "vHEAD_LEFT", "vHEAD_RIGHT"};
        const std::array<const char*, 5> what{"head centre", "front of the head", "back of the head",
                                              "left of the head", "right of the head"};
        std::array<Eigen::Vector3d, 5> offsets;
        for (std::size_t i = 0; i < 5; ++i)
            if (!virtual_offset(p0, p1, p2, targets[i], offsets[i])) return false;
        const std::string estimate = fmt("%.2f m above C7 and ", kHeadAboveC7) + fmt("%.2f m in front of it", kHeadBeforeC7);
        virtual_json_ = nlohmann::ordered_json::array();
        for (std::size_t i = 0; i < 5; ++i) {
            std::string name = names[i];
            while (take_.find(name) >= 0) name += "_virtual";
            virtual_names_[i] = name;
            nlohmann::ordered_json v = nlohmann::ordered_json::object();
            v["name"] = name;
            v["from"] = {c7, rs, ls};
            v["offset"] = {std::round(offsets[i].x() * 1e4) / 1e4, std::round(offsets[i].y() * 1e4) / 1e4,
                           std::round(offsets[i].z() * 1e4) / 1e4};
            static constexpr std::array<const char*, 5> where{"", "0.10 m in front of", "0.10 m behind", "0.075 m left of",
                                                              "0.075 m right of"};
            v["notes"] = i == 0 ? "assumed " + std::string(what[i]) + " (no head marker): " + estimate + " at frame " +
                                      std::to_string(*frame) + ", an adult estimate after de Leva 1996 (docs/hn-model.md); "
                                      "it moves with the trunk"
                                : "assumed " + std::string(what[i]) + ", " + where[i] + " the head centre at frame " +
                                      std::to_string(*frame);
            virtual_json_.push_back(v);
        }
        out_.assumptions.push_back("no head markers: the head is assumed, built from " + c7 + " and the shoulders " +
                                   rs + ", " + ls + " as virtual points (centre " + estimate +
                                   ", an adult estimate after de Leva 1996); it is rigid with the trunk, so the "
                                   "head's position and forward direction follow the chest (head turns and nods "
                                   "are not seen)");
        return true;
    }

    void landmarks(nlohmann::ordered_json& j) {
        j = nlohmann::ordered_json::object();
        auto put = [&](const std::string& name, Alternatives alts, Labels placeholder) {
            if (alts.empty()) {
                for (auto& m : placeholder) m = "?" + m;
                alts.push_back(placeholder);
            }
            j[name] = alts;
        };
        const std::string fl = single(P::head_front, 'L'), fr = single(P::head_front, 'R');
        const std::string bl = single(P::head_back, 'L'), br = single(P::head_back, 'R');
        const std::string tl = single(P::head_side, 'L'), tr = single(P::head_side, 'R');
        const std::string top = single(P::head_top, 0), fm = single(P::head_front_middle, 0);
        const std::string bm = single(P::head_back_middle, 0);
        const std::string c7 = single(P::c7, 0), t10 = single(P::t10, 0);
        const std::string clav = single(P::clavicle, 0), strn = single(P::sternum, 0), sacr = single(P::sacrum, 0);

        const bool virtual_head = virtual_head_points(c7);
        Alternatives a;
        if (virtual_head) add_alternative(a, {virtual_names_[0]});
        add_alternative(a, all_of({fl, fr, bl, br}));
        add_alternative(a, all_of({fl, fr}));
        add_alternative(a, all_of({bl, br}));
        add_alternative(a, all_of({tr, tl, top}));
        add_alternative(a, all_of({tr, tl}));
        put("head_centre", a, {"LFHD", "RFHD", "LBHD", "RBHD"});
        a.clear();
        if (virtual_head) add_alternative(a, {virtual_names_[1]});
        add_alternative(a, all_of({fl, fr}));
        add_alternative(a, all_of({fm}));
        const bool head_front = !a.empty();
        put("head_front", a, {"LFHD", "RFHD"});
        a.clear();
        if (virtual_head) add_alternative(a, {virtual_names_[2]});
        add_alternative(a, all_of({bl, br}));
        add_alternative(a, all_of({bm}));
        if (head_front) add_alternative(a, all_of({tr, tl}));
        add_alternative(a, all_of({c7}));
        put("head_back", a, {"LBHD", "RBHD"});
        for (char s : {'L', 'R'}) {
            a.clear();
            if (virtual_head) add_alternative(a, {virtual_names_[s == 'L' ? 3 : 4]});
            add_alternative(a, all_of({s == 'L' ? fl : fr, s == 'L' ? bl : br}));
            add_alternative(a, all_of({s == 'L' ? fl : fr}));
            add_alternative(a, all_of({s == 'L' ? bl : br}));
            add_alternative(a, all_of({s == 'L' ? tl : tr}));
            put(s == 'L' ? "head_left" : "head_right", a, {s == 'L' ? "LFHD" : "RFHD"});
        }
        // No front head marker but temples and the top of the head (OpenSim's set): the head's
        // forward is the normal of their plane.
        head_from_temples_ = !head_front && !tl.empty() && !tr.empty() && !top.empty();
        if (head_from_temples_) {
            j["head_top"] = Alternatives{{top}};
            j["temple_centre"] = Alternatives{{tr, tl}};
        }

        a.clear();
        add_alternative(a, all_of({clav, strn}));
        add_alternative(a, all_of({clav}));
        add_alternative(a, all_of({strn}));
        // No sternum or clavicle marker (OpenCap's set) but C7 and both shoulders: the chest's front
        // is the shoulders' midpoint, so the chest normal runs from C7 toward it; its downward tilt
        // is the "neutral" offset the standing posture removes.
        if (a.empty() && !c7.empty()) {
            const std::string rs = shoulder_label('R'), ls = shoulder_label('L');
            add_alternative(a, all_of({rs, ls}));
            if (!a.empty())
                out_.assumptions.push_back("no sternum or clavicle marker: the chest's front is the midpoint of " + rs +
                                           " and " + ls + ", the chest normal the direction from " + c7 +
                                           " toward it (its tilt removed at the standing posture)");
        }
        const bool chest_front = !a.empty();
        put("chest_front", a, {"CLAV", "STRN"});
        a.clear();
        add_alternative(a, all_of({c7, t10}));
        add_alternative(a, all_of({t10}));
        add_alternative(a, all_of({c7}));
        const bool chest_back = !a.empty();
        put("chest_back", a, {"C7", "T10"});
        for (char s : {'L', 'R'}) {
            a.clear();
            const std::string one = single(P::shoulder, s);
            add_alternative(a, all_of({one}));
            add_alternative(a, all_of({single(P::shoulder_front, s), single(P::shoulder_back, s)}));
            add_alternative(a, all_of({single(P::shoulder_front, s)}));
            add_alternative(a, all_of({single(P::shoulder_back, s)}));
            put(s == 'L' ? "shoulder_left" : "shoulder_right", a, {s == 'L' ? "LSHO" : "RSHO"});
            if (!a.empty()) shoulder_alts_[s == 'L' ? 0 : 1] = a;
        }
        // No back marker (OpenSim's set): the chest normal is that of the plane through the
        // shoulders and the sternum.
        chest_from_shoulders_ = !chest_back && chest_front && !shoulder_alts_[0].empty() &&
                                !shoulder_alts_[1].empty();
        if (chest_from_shoulders_) {
            Alternatives c;
            add_alternative(c, join({shoulder_alts_[1].front(), shoulder_alts_[0].front()}));
            j["shoulder_centre"] = c;
        }

        const std::string al = single(P::asis, 'L'), ar = single(P::asis, 'R');
        const std::string pl = single(P::psis, 'L'), pr = single(P::psis, 'R');
        a.clear();
        add_alternative(a, all_of({al, ar}));
        put("pelvis_front", a, {"LASI", "RASI"});
        a.clear();
        add_alternative(a, all_of({pl, pr}));
        add_alternative(a, all_of({sacr}));
        put("pelvis_back", a, {"LPSI", "RPSI"});
        for (char s : {'L', 'R'}) {
            a.clear();
            add_alternative(a, all_of({s == 'L' ? al : ar, s == 'L' ? pl : pr}));
            add_alternative(a, all_of({s == 'L' ? al : ar}));
            put(s == 'L' ? "pelvis_left" : "pelvis_right", a, {s == 'L' ? "LASI" : "RASI"});
        }
        a.clear();
        add_alternative(a, all_of({al, ar, pl, pr}));
        add_alternative(a, all_of({al, ar, sacr}));
        add_alternative(a, all_of({al, ar}));
        put("pelvis_centre", a, {"LASI", "RASI", "LPSI", "RPSI"});

        for (char s : {'L', 'R'}) {
            const std::string side = s == 'L' ? "left" : "right";
            const char* c = s == 'L' ? "L" : "R";
            // Elbow: both epicondyles when there are two (their midpoint is the joint's axis),
            // else the one there is.
            const std::string el = single(P::elbow_lateral, s), em = single(P::elbow_medial, s);
            a.clear();
            add_alternative(a, all_of({el, em}));
            add_alternative(a, all_of({el}));
            add_alternative(a, all_of({em}));
            put(side + "_elbow", a, {std::string(c) + "ELB"});
            const std::string wa = single(P::wrist_radial, s), wb = single(P::wrist_ulnar, s);
            const std::string w = single(P::wrist, s);
            a.clear();
            add_alternative(a, all_of({wa, wb}));
            add_alternative(a, all_of({wa}));
            add_alternative(a, all_of({wb}));
            add_alternative(a, all_of({w}));
            put(side + "_wrist", a, {std::string(c) + "WRA", std::string(c) + "WRB"});

            // Foot point: heel, toe and ankle, with the midfoot markers when there are some, else
            // the metatarsal heads (either way markers on both sides of the foot's middle), as the
            // built-in sets do.
            const std::string heel = single(P::heel, s), toe = single(P::toe, s), ank = single(P::ankle_lateral, s);
            const std::string m1 = single(P::mt1, s), m5 = single(P::mt5, s);
            const Labels& mid = table_.of(P::midfoot, s);
            const Labels toes = toe.empty() ? join({{m1}, {m5}}) : Labels{toe};
            a.clear();
            if (!heel.empty() && !toes.empty()) {
                const Labels around = join({{heel}, toes, {ank}});
                if (!mid.empty()) add_alternative(a, join({around, mid}));
                else if (!toe.empty()) add_alternative(a, join({around, {m1}, {m5}}));
                add_alternative(a, around);
                add_alternative(a, join({{heel}, toes}));
            }
            put(side + "_foot", a, {std::string(c) + "HEE", std::string(c) + "TOE"});
            a.clear();
            add_alternative(a, all_of({heel}));
            add_alternative(a, all_of({ank}));
            put(side + "_heel", a, {std::string(c) + "HEE"});
            // Toe: a lone fifth metatarsal head beside the toe marker pulls the point toward the
            // foot's lateral axis, as CMU's profile has it; with both heads they cancel.
            a.clear();
            if (!toe.empty() && !m5.empty() && m1.empty()) add_alternative(a, all_of({toe, m5}));
            add_alternative(a, all_of({toe}));
            add_alternative(a, all_of({m1, m5}));
            add_alternative(a, all_of({m5}));
            add_alternative(a, all_of({m1}));
            put(side + "_toe", a, {std::string(c) + "TOE"});
        }
    }

    // Rigid groups for the gap filling, as the built-in sets group them: a joint's markers belong
    // to both segments it joins. Groups of fewer than two markers are left out.
    nlohmann::ordered_json segments() const {
        nlohmann::ordered_json s = nlohmann::ordered_json::object();
        auto put = [&](const std::string& name, const Labels& labels) {
            if (labels.size() >= 2) s[name] = labels;
        };
        put("head", heads());
        put("thorax", join({table_.of(P::c7), table_.of(P::t10), table_.of(P::clavicle), table_.of(P::sternum),
                            table_.of(P::back), table_.of(P::back, 'L'), table_.of(P::back, 'R')}));
        put("pelvis", join({table_.of(P::asis, 'L'), table_.of(P::asis, 'R'), table_.of(P::psis, 'L'),
                            table_.of(P::psis, 'R'), table_.of(P::sacrum)}));
        for (char c : {'L', 'R'}) {
            const std::string side = c == 'L' ? "left_" : "right_";
            const Labels elbow = join({table_.of(P::elbow_lateral, c), table_.of(P::elbow_medial, c)});
            const Labels wrist = join({table_.of(P::wrist_radial, c), table_.of(P::wrist_ulnar, c), table_.of(P::wrist, c)});
            const Labels knee = join({table_.of(P::knee_lateral, c), table_.of(P::knee_medial, c)});
            const Labels ankle = join({table_.of(P::ankle_lateral, c), table_.of(P::ankle_medial, c)});
            put(side + "upper_arm", join({table_.of(P::shoulder, c), table_.of(P::shoulder_front, c),
                                          table_.of(P::shoulder_back, c), table_.of(P::upper_arm, c), elbow}));
            put(side + "forearm", join({elbow, table_.of(P::forearm, c), wrist}));
            put(side + "hand", join({wrist, table_.of(P::hand, c)}));
            put(side + "thigh", join({table_.of(P::thigh, c), knee}));
            put(side + "shank", join({knee, table_.of(P::shank, c), ankle}));
            put(side + "foot", join({ankle, table_.of(P::heel, c), table_.of(P::toe, c), table_.of(P::mt1, c),
                                     table_.of(P::mt5, c), table_.of(P::midfoot, c)}));
        }
        return s;
    }

    const MarkerTake& take_;
    MarkerSetGuess& out_;
    PartTable table_;
    Eigen::Vector3d up_ = Eigen::Vector3d::UnitZ();
    std::vector<std::pair<P, char>> key_swaps_;
    std::vector<std::string> extra_;
    std::array<Alternatives, 2> shoulder_alts_;
    bool head_from_temples_ = false;
    bool chest_from_shoulders_ = false;
    nlohmann::ordered_json virtual_json_;      // the "virtual" list, empty: none
    std::array<std::string, 5> virtual_names_;  // centre, front, back, left, right
};

}  // namespace

MarkerSetGuess guess_marker_set(const MarkerTake& take, const std::string& name) {
    MarkerSetGuess out;
    Guesser g(take, out);
    g.read_labels();
    g.check_standing_frame();
    g.build_profile(name);
    out.profile = parse_marker_set(out.profile_json, name + " (guessed from " + take.provenance.file + ")");
    out.gaps = marker_set_gaps(out.profile, take.names());
    return out;
}

}  // namespace mimic::hn
