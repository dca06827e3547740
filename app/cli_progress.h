#pragma once
// Progress of long command-line runs on stderr, never on stdout: on a terminal a bar redrawn in
// place (fraction, the counted items with their rate, the time left, the current step); with
// --progress a log line every few seconds wherever stderr goes; nothing with --quiet, or when
// stderr is not a terminal and --progress was not given.
#include <chrono>
#include <iosfwd>
#include <memory>
#include <mutex>
#include <string>

#include "app/cli.h"
#include "core/base/progress.h"

namespace mavrisk::cli {

enum class ProgressMode { Automatic, Log, Quiet };

// Takes --progress and --quiet out of `args` (they may stand anywhere after the command's name);
// both at once is a UsageError.
ProgressMode takeProgressMode(Args& args);
// The mode of this run (set by runCommand from its arguments).
ProgressMode progressMode();
void setProgressMode(ProgressMode mode);

class StderrProgress : public ProgressSink {
public:
    // `task` opens each line ("mavrisk campaign"); `err` is where it goes; `terminal` says whether
    // that is a terminal (a bar redrawn in place) or not (log lines).
    StderrProgress(std::string task, std::ostream& err, bool terminal, std::chrono::milliseconds logEvery);
    ~StderrProgress() override;  // ends the bar's line
    void report(double fraction, std::string_view stage) override;
    bool isCancelled() const override { return false; }

private:
    std::string line(double fraction, std::string_view stage, double elapsed_s) const;
    std::string task_;
    std::ostream& err_;
    bool terminal_;
    std::chrono::milliseconds every_;
    std::chrono::steady_clock::time_point start_, last_{};
    mutable std::mutex mutex_;
    bool drawn_ = false;
};

// The sink of a long run of `command` writing to `err`, or null when this run shows no progress.
std::unique_ptr<StderrProgress> commandProgress(const char* command, std::ostream& err);

}  // namespace mavrisk::cli
