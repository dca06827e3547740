#include "app/cli_progress.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>

namespace mavrisk::cli {

namespace {

std::atomic<ProgressMode> g_mode{ProgressMode::Automatic};

// "flight 34 of 80" at the end of a stage: the counted items (core/base/parallel.h's wording).
struct Count {
    double done, total;
    std::string item;
    std::size_t at;  // where "<item> <done> of <total>" begins in the stage
};
std::optional<Count> countIn(std::string_view stage) {
    const std::size_t of = stage.rfind(" of ");
    if (of == std::string_view::npos) return std::nullopt;
    const std::string_view total = stage.substr(of + 4);
    const std::size_t space = stage.rfind(' ', of - 1);
    if (space == std::string_view::npos || space + 1 >= of) return std::nullopt;
    const std::string_view done = stage.substr(space + 1, of - space - 1);
    const auto digits = [](std::string_view s) {
        return !s.empty() && s.size() < 16 &&
               std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
    };
    if (!digits(done) || !digits(total)) return std::nullopt;
    const std::size_t itemStart = stage.rfind(' ', space == 0 ? 0 : space - 1);
    const std::string_view item = stage.substr(itemStart == std::string_view::npos ? 0 : itemStart + 1,
                                               space - (itemStart == std::string_view::npos ? 0 : itemStart + 1));
    return Count{std::stod(std::string(done)), std::stod(std::string(total)), std::string(item),
                 static_cast<std::size_t>(item.data() - stage.data())};
}

std::string duration(double s) {
    char buf[32];
    const long t = std::lround(std::max(0.0, s));
    if (t >= 3600)
        std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
    else
        std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
    return buf;
}

std::size_t terminalColumns() {
    winsize w{};
    if (::ioctl(STDERR_FILENO, TIOCGWINSZ, &w) == 0 && w.ws_col >= 20) return w.ws_col;
    return 80;
}

}  // namespace

ProgressMode takeProgressMode(Args& args) {
    bool log = false, quiet = false;
    Args kept;
    for (const std::string& a : args) {
        if (a == "--progress")
            log = true;
        else if (a == "--quiet")
            quiet = true;
        else
            kept.push_back(a);
    }
    if (log && quiet) throw UsageError{"--progress and --quiet exclude each other"};
    args = std::move(kept);
    return quiet ? ProgressMode::Quiet : log ? ProgressMode::Log : ProgressMode::Automatic;
}

ProgressMode progressMode() { return g_mode.load(); }
void setProgressMode(ProgressMode mode) { g_mode.store(mode); }

StderrProgress::StderrProgress(std::string task, std::ostream& err, bool terminal, std::chrono::milliseconds logEvery)
    : task_(std::move(task)),
      err_(err),
      terminal_(terminal),
      every_(logEvery),
      start_(std::chrono::steady_clock::now()) {}

StderrProgress::~StderrProgress() {
    std::lock_guard lock(mutex_);
    if (terminal_ && drawn_) err_ << "\r\033[K" << std::flush;  // the bar goes; the command's own words stay
}

std::string StderrProgress::line(double fraction, std::string_view stage, double elapsed) const {
    char buf[256];
    std::string s = task_;
    std::snprintf(buf, sizeof buf, " %3.0f %%", 100 * fraction);
    s += buf;
    if (terminal_) {
        constexpr int kWidth = 24;
        const int filled = std::clamp(static_cast<int>(std::lround(fraction * kWidth)), 0, kWidth);
        s += " [" + std::string(static_cast<std::size_t>(filled), '#') +
             std::string(static_cast<std::size_t>(kWidth - filled), '.') + "]";
    }
    if (const std::optional<Count> c = countIn(stage); c && elapsed > 0) {
        const bool plural = c->total != 1 && !c->item.empty() && c->item.back() != 's';
        std::snprintf(buf, sizeof buf, "  %.0f/%.0f %s%s, %.3g/s", c->done, c->total, c->item.c_str(),
                      plural ? "s" : "", c->done / elapsed);
        s += buf;
        stage = stage.substr(0, c->at);  // the count is said once
        while (!stage.empty() && (stage.back() == ' ' || stage.back() == ':')) stage.remove_suffix(1);
    }
    s += "  " + duration(elapsed) + " elapsed";
    if (fraction > 0.02 && fraction < 1) s += ", about " + duration(elapsed * (1 - fraction) / fraction) + " left";
    if (!stage.empty()) s += "  " + std::string(stage);
    return s;
}

void StderrProgress::report(double fraction, std::string_view stage) {
    if (!std::isfinite(fraction)) return;
    fraction = std::clamp(fraction, 0.0, 1.0);
    const auto now = std::chrono::steady_clock::now();
    std::lock_guard lock(mutex_);
    const auto interval = terminal_ ? std::chrono::milliseconds(100) : every_;
    if (drawn_ && now - last_ < interval) return;
    if (!drawn_ && !terminal_ && now - start_ < interval) return;  // a short run logs nothing
    last_ = now;
    drawn_ = true;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    std::string text = line(fraction, stage, elapsed);
    if (terminal_) {
        const std::size_t columns = terminalColumns() - 1;
        if (text.size() > columns) text.resize(columns);  // one line: \r redraws it in place
        err_ << "\r\033[K" << text << std::flush;
    } else {
        err_ << text << "\n" << std::flush;
    }
}

std::unique_ptr<StderrProgress> commandProgress(const char* command, std::ostream& err) {
    const ProgressMode mode = progressMode();
    if (mode == ProgressMode::Quiet) return nullptr;
    const bool terminal = &err == &std::cerr && ::isatty(STDERR_FILENO) == 1;
    if (mode == ProgressMode::Automatic && !terminal) return nullptr;
    return std::make_unique<StderrProgress>(std::string("mavrisk ") + command, err, terminal,
                                            std::chrono::milliseconds(2000));
}

}  // namespace mavrisk::cli
