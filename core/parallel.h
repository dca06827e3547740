#pragma once
// Independent tasks on a pool of threads, with progress and cancel on the calling thread.
#include <cstddef>
#include <functional>
#include <string>

#include "core/progress.h"

namespace mavrisk {

struct ParallelSettings {
    int threads = 0;            // 0: every hardware thread; never more than there are tasks
    double progressFrom = 0.0;  // the part of the caller's progress these tasks cover
    double progressTo = 1.0;
    std::string itemName = "task";  // progress reads "<itemName> 12 of 80"
};

// Runs task(i, sink) for every i in [0, count). Workers take the next index; the calling thread
// reports progress and polls `progress` for cancel. Each task must write only its own result slot,
// so the results do not depend on the thread count or the schedule. The task's sink reports
// nothing and is cancelled once `progress` is cancelled or another task failed; it polls
// progress->isCancelled() from the worker threads, so that must be thread-safe. Throws the
// exception of the lowest failing index among the tasks run, else CancelledError when cancelled.
void parallelFor(std::size_t count, const ParallelSettings& settings, ProgressSink* progress,
                 const std::function<void(std::size_t index, ProgressSink* sink)>& task);

}  // namespace mavrisk
