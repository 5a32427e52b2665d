// Progress of a batch on stderr: done/total, takes/s, frames/s and the time left. On a terminal
// one bar redrawn in place (carriage return); elsewhere (a Slurm log, a pipe) a plain line every
// few seconds, so logs stay readable. Failures are printed as they happen, above the bar.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <ostream>
#include <string>
#include <thread>

namespace mimic::batch {

struct ProgressState {
    std::size_t total = 0;     // takes of this shard
    std::size_t done = 0;      // finished, failed or kept from an earlier run
    std::size_t kept = 0;      // of done: kept from an earlier run (--resume), not counted in rates
    std::size_t failed = 0;
    std::size_t frames = 0;    // frames of the takes run
    double elapsed_s = 0.0;
};

// "[#######.............]  7/20 takes  3.5 takes/s  6300 frames/s  0:04 left" (the bar is
// `bar_width` wide; 0: no bar). Rates count only the takes run in this process; the time left
// is the takes still to do at that rate ("--:--" before the first one finishes).
std::string progress_line(const ProgressState& s, int bar_width);

class BatchProgress {
public:
    enum class Mode { quiet, terminal, log };
    // Mode::log prints every `log_interval_s`.
    BatchProgress(std::ostream& err, Mode mode, std::size_t total, double log_interval_s = 5.0);
    ~BatchProgress();  // stops the drawing thread
    BatchProgress(const BatchProgress&) = delete;
    BatchProgress& operator=(const BatchProgress&) = delete;

    // Thread-safe; called by the workers.
    void take_kept();
    void take_done(std::size_t frames);
    void take_failed(const std::string& reason);
    // Draws the final state (ends the bar's line) and stops the drawing thread.
    void finish();
    ProgressState state() const;

private:
    void draw_locked(bool final_line);
    void loop();

    std::ostream& err_;
    Mode mode_;
    double interval_s_;
    std::chrono::steady_clock::time_point start_;
    std::chrono::steady_clock::time_point last_log_;
    mutable std::mutex mutex_;
    std::condition_variable wake_;
    ProgressState state_;
    bool stop_ = false;
    bool bar_drawn_ = false;
    std::thread thread_;
};

}  // namespace mimic::batch
