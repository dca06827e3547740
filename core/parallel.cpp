#include "core/parallel.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace mavrisk {
namespace {

// The sink a task sees: cancelled when the pool stops (cancel, or another task failed).
class StopSink final : public ProgressSink {
public:
    StopSink(const std::atomic<bool>& stop, const ProgressSink* outer) : stop_(stop), outer_(outer) {}
    void report(double, std::string_view) override {}
    bool isCancelled() const override {
        return stop_.load(std::memory_order_relaxed) || (outer_ && outer_->isCancelled());
    }

private:
    const std::atomic<bool>& stop_;
    const ProgressSink* outer_;
};

}  // namespace

void parallelFor(std::size_t count, const ParallelSettings& settings, ProgressSink* progress,
                 const std::function<void(std::size_t, ProgressSink*)>& task) {
    if (settings.threads < 0)
        throw ValidationError("threads",
                              "must be 0 (all hardware threads) or positive, got " + std::to_string(settings.threads));
    unsigned threads =
        settings.threads > 0 ? unsigned(settings.threads) : std::max(1u, std::thread::hardware_concurrency());
    threads = static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(count, 1)));
    std::atomic<std::size_t> next{0}, done{0};
    std::atomic<bool> stop{false};
    std::mutex mutex;
    std::condition_variable wake;
    std::exception_ptr error;
    std::size_t errorIndex = count;
    const auto worker = [&] {
        StopSink sink(stop, progress);
        for (;;) {
            if (sink.isCancelled()) break;
            const std::size_t i = next.fetch_add(1);
            if (i >= count) break;
            try {
                task(i, &sink);
            } catch (const CancelledError&) {
                stop = true;
                break;
            } catch (...) {
                std::lock_guard lock(mutex);
                if (i < errorIndex) {
                    error = std::current_exception();
                    errorIndex = i;
                }
                stop = true;
            }
            done.fetch_add(1);
            wake.notify_one();
        }
        wake.notify_one();
    };
    const auto report = [&](std::size_t d) {
        const double part = count ? double(d) / double(count) : 1.0;
        reportProgress(progress, settings.progressFrom + part * (settings.progressTo - settings.progressFrom),
                       settings.itemName + " " + std::to_string(d) + " of " + std::to_string(count));
    };
    std::vector<std::thread> pool;
    pool.reserve(threads);
    for (unsigned k = 0; k < threads; ++k) pool.emplace_back(worker);
    bool cancelled = false;
    {
        std::unique_lock lock(mutex);
        while (done.load() < count && !stop.load()) {
            wake.wait_for(lock, std::chrono::milliseconds(50));
            const std::size_t d = done.load();
            lock.unlock();
            report(d);
            if (progress && progress->isCancelled()) {
                cancelled = true;
                stop = true;
            }
            lock.lock();
        }
    }
    for (std::thread& t : pool) t.join();
    // A failure outranks a cancel: it says why the pool stopped.
    if (error) std::rethrow_exception(error);
    if (cancelled || done.load() < count || (progress && progress->isCancelled())) throw CancelledError();
    report(count);
}

}  // namespace mavrisk
