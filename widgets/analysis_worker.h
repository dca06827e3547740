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
#include <mutex>
#include <optional>
#include <string>

#include "core/progress.h"

class QTimer;

namespace mavrisk::widgets {

// The core's progress interface on top of an atomic flag; progress is published to the GUI thread
// through the owning BackgroundJob's progressChanged signal.
class JobProgress : public ProgressSink {
public:
    void report(double fraction, std::string_view stage) override {
        fraction_.store(fraction, std::memory_order_relaxed);
        std::lock_guard<std::mutex> lock(stageMutex_);
        stage_.assign(stage);
    }
    bool isCancelled() const override { return cancelled_.load(std::memory_order_relaxed); }
    void cancel() { cancelled_.store(true, std::memory_order_relaxed); }
    double fraction() const { return fraction_.load(std::memory_order_relaxed); }
    std::string stage() const {
        std::lock_guard<std::mutex> lock(stageMutex_);
        return stage_;
    }

private:
    std::atomic<bool> cancelled_{false};
    std::atomic<double> fraction_{0};
    mutable std::mutex stageMutex_;  // the stage text is written by the worker, read by the GUI
    std::string stage_;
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
    // Asks the running job to stop and drops the pending one without waiting: busyChanged(false)
    // follows when the worker has returned (jobs poll their flag, so this is quick). No result of
    // the cancelled job is delivered.
    void cancel();
    bool isBusy() const { return running_ != nullptr; }

signals:
    void finished(const mavrisk::widgets::JobOutcome& outcome);  // latest submission only
    void busyChanged(bool busy);
    // While a job runs, every 100 ms: its last reported fraction in [0, 1] and stage text.
    void progressChanged(double fraction, const QString& stage);

private:
    void start(Job job);
    void onRunningFinished();

    struct Running;
    void publishProgress();

    std::unique_ptr<Running> running_;
    QTimer* progressTimer_;
    std::optional<Job> pending_;
};

}  // namespace mavrisk::widgets
