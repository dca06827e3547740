#pragma once
// Runs engine jobs off the GUI thread (QtConcurrent + QFutureWatcher). One job runs at a time; a
// job submitted while another runs waits as "pending" and replaces any older pending job, so the
// latest request always wins and a stale result is never delivered after a newer one. Each job
// gets its own atomic cancel flag (core ProgressSink); the destructor cancels and waits.
#include <QFutureWatcher>
#include <QObject>
#include <QString>
#include <any>
#include <atomic>
#include <functional>
#include <memory>
#include <optional>

#include "core/progress.h"

namespace mavrisk::widgets {

// The core's progress interface on top of an atomic flag; progress is published to the GUI thread
// through the owning BackgroundJob's progressChanged signal.
class JobProgress : public ProgressSink {
public:
    void report(double fraction, std::string_view) override { fraction_.store(fraction, std::memory_order_relaxed); }
    bool isCancelled() const override { return cancelled_.load(std::memory_order_relaxed); }
    void cancel() { cancelled_.store(true, std::memory_order_relaxed); }
    double fraction() const { return fraction_.load(std::memory_order_relaxed); }

private:
    std::atomic<bool> cancelled_{false};
    std::atomic<double> fraction_{0};
};

struct JobOutcome {
    std::any value;
    QString error;  // non-empty: the job threw; the message is the engine's
    bool cancelled = false;
    double elapsed_ms = 0;
};

class BackgroundJob : public QObject {
    Q_OBJECT
public:
    using Job = std::function<std::any(ProgressSink& progress)>;

    explicit BackgroundJob(QObject* parent = nullptr);
    ~BackgroundJob() override;

    // Starts `job` now or, when one is running, after it (cancelling it if `cancelRunning`).
    void submit(Job job, bool cancelRunning = false);
    // Cancels the running job, drops the pending one and blocks until the worker thread is idle.
    void cancelAndWait();
    bool isBusy() const { return running_ != nullptr; }

signals:
    void finished(const mavrisk::widgets::JobOutcome& outcome);  // latest submission only
    void busyChanged(bool busy);

private:
    void start(Job job);
    void onRunningFinished();

    struct Running;
    std::unique_ptr<Running> running_;
    std::optional<Job> pending_;
};

}  // namespace mavrisk::widgets
