#include "widgets/analysis_worker.h"

#include <QElapsedTimer>
#include <QTimer>
#include <QtConcurrent/QtConcurrentRun>
#include <exception>

#include "core/errors.h"

namespace mavrisk::widgets {

struct BackgroundJob::Running {
    std::shared_ptr<JobProgress> progress = std::make_shared<JobProgress>();
    QFutureWatcher<JobOutcome> watcher;
};

BackgroundJob::BackgroundJob(QObject* parent) : QObject(parent), progressTimer_(new QTimer(this)) {
    progressTimer_->setInterval(100);
    connect(progressTimer_, &QTimer::timeout, this, &BackgroundJob::publishProgress);
}

void BackgroundJob::publishProgress() {
    if (!running_) return;
    emit progressChanged(running_->progress->fraction(), QString::fromStdString(running_->progress->stage()));
}

void BackgroundJob::cancel() {
    pending_.reset();
    if (running_) running_->progress->cancel();
}

BackgroundJob::~BackgroundJob() { cancelAndWait(); }

void BackgroundJob::submit(Job job, bool cancelRunning) {
    if (!running_) {
        start(std::move(job));
        return;
    }
    pending_ = std::move(job);
    if (cancelRunning) running_->progress->cancel();
}

void BackgroundJob::cancelAndWait() {
    pending_.reset();
    if (!running_) return;
    running_->progress->cancel();
    running_->watcher.disconnect(this);
    running_->watcher.waitForFinished();
    running_.reset();
    progressTimer_->stop();
    emit busyChanged(false);
}

void BackgroundJob::start(Job job) {
    const bool wasIdle = !running_;
    running_ = std::make_unique<Running>();
    std::shared_ptr<JobProgress> progress = running_->progress;
    connect(&running_->watcher, &QFutureWatcher<JobOutcome>::finished, this, &BackgroundJob::onRunningFinished);
    running_->watcher.setFuture(QtConcurrent::run([job = std::move(job), progress]() {
        JobOutcome outcome;
        QElapsedTimer timer;
        timer.start();
        try {
            outcome.value = job(*progress);
        } catch (const CancelledError&) {
            outcome.cancelled = true;
        } catch (const std::exception& e) {
            outcome.error = QString::fromStdString(e.what());
        } catch (...) {
            outcome.error = QStringLiteral("unknown error in background job");
        }
        outcome.elapsed_ms = static_cast<double>(timer.nsecsElapsed()) / 1e6;
        return outcome;
    }));
    progressTimer_->start();
    if (wasIdle) emit busyChanged(true);
}

void BackgroundJob::onRunningFinished() {
    JobOutcome outcome = running_->watcher.result();
    running_.reset();
    if (pending_) {
        Job next = std::move(*pending_);
        pending_.reset();
        // The finished result is older than the pending request but newer than what is shown:
        // deliver it (live feedback while dragging) unless it was cancelled.
        if (!outcome.cancelled) emit finished(outcome);
        start(std::move(next));
        return;
    }
    progressTimer_->stop();
    emit busyChanged(false);
    if (!outcome.cancelled) emit finished(outcome);
}

}  // namespace mavrisk::widgets
