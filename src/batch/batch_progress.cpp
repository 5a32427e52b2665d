#include "batch_progress.hpp"

#include <cmath>
#include <cstdio>

namespace mimic::batch {

namespace {

std::string clock_text(double s) {
    if (!std::isfinite(s) || s < 0) return "--:--";
    const long t = std::lround(s);
    char buf[32];
    if (t >= 3600) std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
    else std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
    return buf;
}

}  // namespace

std::string progress_line(const ProgressState& s, int bar_width) {
    std::string line;
    if (bar_width > 0) {
        const double f = s.total ? double(s.done) / double(s.total) : 1.0;
        const int filled = int(f * bar_width);
        line = "[" + std::string(std::size_t(filled), '#') + std::string(std::size_t(bar_width - filled), '.') + "] ";
    }
    const std::size_t ran = s.done - s.kept;
    const double takes_per_s = s.elapsed_s > 0 ? double(ran) / s.elapsed_s : 0.0;
    const double frames_per_s = s.elapsed_s > 0 ? double(s.frames) / s.elapsed_s : 0.0;
    const double left_s = ran > 0 ? double(s.total - s.done) / takes_per_s : NAN;
    char buf[160];
    std::snprintf(buf, sizeof buf, "%zu/%zu takes  %.2f takes/s  %.0f frames/s  %s left", s.done, s.total,
                  takes_per_s, frames_per_s, clock_text(s.done == s.total ? 0.0 : left_s).c_str());
    line += buf;
    if (s.failed) line += "  " + std::to_string(s.failed) + " failed";
    return line;
}

BatchProgress::BatchProgress(std::ostream& err, Mode mode, std::size_t total, double log_interval_s)
    : err_(err), mode_(mode), interval_s_(log_interval_s), start_(std::chrono::steady_clock::now()),
      last_log_(start_) {
    state_.total = total;
    if (mode_ != Mode::quiet) thread_ = std::thread([this] { loop(); });
}

BatchProgress::~BatchProgress() { finish(); }

void BatchProgress::take_kept() {
    std::lock_guard lock(mutex_);
    ++state_.done;
    ++state_.kept;
}

void BatchProgress::take_done(std::size_t frames) {
    std::lock_guard lock(mutex_);
    ++state_.done;
    state_.frames += frames;
    if (mode_ == Mode::terminal) draw_locked(false);
}

void BatchProgress::take_failed(const std::string& reason) {
    std::lock_guard lock(mutex_);
    ++state_.done;
    ++state_.failed;
    if (mode_ == Mode::quiet) return;
    if (bar_drawn_) err_ << "\r\033[K";  // clear the bar, print the failure, redraw below
    err_ << "mimic batch: failed: " << reason << "\n";
    bar_drawn_ = false;
    if (mode_ == Mode::terminal) draw_locked(false);
}

ProgressState BatchProgress::state() const {
    std::lock_guard lock(mutex_);
    ProgressState s = state_;
    s.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    return s;
}

void BatchProgress::finish() {
    {
        std::lock_guard lock(mutex_);
        if (stop_) return;
        stop_ = true;
        if (mode_ != Mode::quiet) draw_locked(true);
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
}

void BatchProgress::draw_locked(bool final_line) {
    ProgressState s = state_;
    const auto now = std::chrono::steady_clock::now();
    s.elapsed_s = std::chrono::duration<double>(now - start_).count();
    if (mode_ == Mode::terminal) {
        err_ << "\r\033[K" << progress_line(s, 24);
        if (final_line) err_ << "\n";
        bar_drawn_ = !final_line;
    } else {
        err_ << "mimic batch: " << progress_line(s, 0) << "\n";
        last_log_ = now;
    }
    err_.flush();
}

void BatchProgress::loop() {
    std::unique_lock lock(mutex_);
    const auto tick = mode_ == Mode::terminal ? std::chrono::milliseconds(250) : std::chrono::milliseconds(500);
    while (!stop_) {
        wake_.wait_for(lock, tick);
        if (stop_) break;
        if (mode_ == Mode::terminal) draw_locked(false);
        else if (std::chrono::duration<double>(std::chrono::steady_clock::now() - last_log_).count() >= interval_s_)
            draw_locked(false);
    }
}

}  // namespace mimic::batch
