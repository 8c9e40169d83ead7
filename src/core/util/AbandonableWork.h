#pragma once
// A blocking computation that cannot be interrupted (a library call without a
// callback, such as libmaxflow's max-flow), made cancellable from the caller's
// side: it runs on a thread of its own, and a Cancel returns the caller at once
// while the computation runs on to its end and frees what it holds.
#include <functional>

#include "util/Progress.h"

namespace hepatica {

/// Runs `work` on a thread of its own and returns when it has ended, rethrowing
/// what it threw. While it runs, `progress` is polled; once cancellation is
/// requested the call throws Cancelled at once and the work is abandoned.
/// Hence `work` must own everything it touches (shared_ptr or by-value
/// captures, never references into the caller's frame) and must not touch
/// static storage, so an abandoned work can outlive the caller and even run
/// while the process exits.
/// A call first waits (still cancellable) for the work an earlier call
/// abandoned, so at most one abandoned work holds memory at any time: a Run
/// right after a Cancel never holds two graphs.
void runAbandonable(std::function<void()> work, const Progress& progress);

} // namespace hepatica
