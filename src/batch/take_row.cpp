#include "take_row.hpp"

#include <cstdio>
#include <fstream>
#include <ostream>

#include <nlohmann/json.hpp>

#include "formats/atomic_file.hpp"

namespace mimic::batch {

namespace {

std::string one_line(std::string s) {
    for (char& c : s)
        if (c == '\n' || c == '\r') c = ' ';
    return s;
}

std::string csv_cell(const std::string& raw) {
    const std::string s = one_line(raw);
    if (s.find_first_of(",\"") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) {
        if (c == '"') q += '"';
        q += c;
    }
    return q + "\"";
}

std::string seconds_text(double s) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f", s);
    return buf;
}

}  // namespace

std::vector<std::string> summary_columns(const BatchJob& job) {
    std::vector<std::string> c{"index", "input", "output", "status", "frames", "seconds", "message"};
    c.insert(c.end(), job.columns.begin(), job.columns.end());
    return c;
}

std::string summary_line(const TakeRow& row, std::size_t job_columns) {
    const bool ok = row.status == "ok";
    std::string line = std::to_string(row.index) + "," + csv_cell(row.input) + "," + csv_cell(row.output) + "," +
                       row.status + "," + (ok ? std::to_string(row.outcome.frames) : "") + "," +
                       (ok ? seconds_text(row.outcome.seconds) : "") + "," + csv_cell(row.outcome.message);
    for (std::size_t i = 0; i < job_columns; ++i)
        line += "," + (ok && i < row.outcome.values.size() ? csv_cell(row.outcome.values[i]) : std::string());
    return line;
}

void write_summary_csv(const std::string& path, const BatchJob& job, const std::vector<TakeRow>& rows) {
    write_file_atomically(path, [&](std::ostream& out) {
        const auto columns = summary_columns(job);
        for (std::size_t i = 0; i < columns.size(); ++i) out << (i ? "," : "") << columns[i];
        out << "\n";
        for (const auto& r : rows) out << summary_line(r, job.columns.size()) << "\n";
    });
}

void write_take_record(const std::filesystem::path& folder, const BatchJob& job, const TakeOutcome& outcome) {
    nlohmann::json j;
    j["job"] = job.name;
    j["config"] = job.config;
    j["frames"] = outcome.frames;
    j["seconds"] = outcome.seconds;
    j["message"] = outcome.message;
    nlohmann::json values = nlohmann::json::object();
    for (std::size_t i = 0; i < job.columns.size() && i < outcome.values.size(); ++i)
        values[job.columns[i]] = outcome.values[i];
    j["values"] = values;
    write_file_atomically((folder / kTakeRecordFile).string(), [&](std::ostream& out) { out << j.dump(2) << "\n"; });
}

std::optional<TakeOutcome> read_take_record(const std::filesystem::path& folder, const BatchJob& job) {
    std::ifstream in(folder / kTakeRecordFile);
    if (!in) return std::nullopt;
    const auto j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded() || !j.is_object()) return std::nullopt;
    try {
        if (j.at("job").get<std::string>() != job.name || j.at("config").get<std::string>() != job.config)
            return std::nullopt;
        TakeOutcome o;
        o.frames = j.at("frames").get<std::size_t>();
        o.seconds = j.at("seconds").get<double>();
        o.message = j.at("message").get<std::string>();
        for (const auto& c : job.columns) o.values.push_back(j.at("values").at(c).get<std::string>());
        return o;
    } catch (const nlohmann::json::exception&) {
        return std::nullopt;
    }
}

}  // namespace mimic::batch
