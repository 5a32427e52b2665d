#include "take_subjects.hpp"

#include <algorithm>

#include "formats/format_error.hpp"

namespace mimic::hn {

namespace {

// The label's subject: the text before its first ':' (Vicon writes "Subject:Marker").
std::string subject_of(const std::string& label) {
    const auto colon = label.find(':');
    return colon == std::string::npos || colon == 0 ? std::string() : label.substr(0, colon);
}

std::string list(const std::vector<std::string>& names) {
    std::string out;
    for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
    return out;
}

}  // namespace

std::vector<std::string> take_subjects(const MarkerTake& take) {
    std::vector<std::string> out;
    if (!take.subject.empty()) out.push_back(take.subject);
    for (const auto& label : take.names()) {
        const std::string s = subject_of(label);
        if (!s.empty() && std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
    }
    return out;
}

MarkerTake select_subject(MarkerTake take, const std::string& name) {
    const std::string file = take.provenance.file;
    const std::vector<std::string> subjects = take_subjects(take);
    if (name.empty()) {
        if (subjects.size() > 1)
            throw FormatError(file, "the labels are of " + std::to_string(subjects.size()) + " subjects (" + list(subjects) +
                                        "): choose one with --subject NAME");
        return take;
    }
    if (std::find(subjects.begin(), subjects.end(), name) == subjects.end())
        throw FormatError(file, "--subject " + name + ": no such subject in the labels (" +
                                    (subjects.empty() ? std::string("they carry no subject prefix") : "subjects: " + list(subjects)) +
                                    ")");
    if (take.subject == name) return take;

    const std::string prefix = name + ":";
    std::vector<std::size_t> kept;
    std::vector<std::string> names;
    for (std::size_t m = 0; m < take.marker_count(); ++m)
        if (take.names()[m].compare(0, prefix.size(), prefix) == 0 && take.names()[m].size() > prefix.size()) {
            kept.push_back(m);
            names.push_back(take.names()[m].substr(prefix.size()));
        }
    MarkerTake out(names, take.rate_hz(), take.frame_count());
    out.provenance = take.provenance;
    out.provenance.metadata["subject"] = name;
    out.subject = name;
    out.first_frame = take.first_frame;
    out.computed = take.computed;
    out.analog = take.analog;
    out.events = take.events;
    const bool residuals = take.has_residuals();
    if (residuals) {
        out.residuals.assign(take.frame_count() * kept.size(), 0.0f);
        out.camera_masks.assign(take.frame_count() * kept.size(), 0);
    }
    for (std::size_t k = 0; k < kept.size(); ++k) {
        const std::size_t m = kept[k];
        if (m < take.descriptions.size()) {
            out.descriptions.resize(kept.size());
            out.descriptions[k] = take.descriptions[m];
        }
        for (std::size_t f = 0; f < take.frame_count(); ++f) {
            out.at(f, k) = take.at(f, m);
            out.mark_filled(f, k, take.filled(f, m));
            if (residuals) {
                out.residuals[f * kept.size() + k] = take.residuals[f * take.marker_count() + m];
                out.camera_masks[f * kept.size() + k] = take.camera_masks[f * take.marker_count() + m];
            }
        }
    }
    return out;
}

}  // namespace mimic::hn
