// The thread that calls delone_run hears from the run: the operation runs on a thread of its
// own while the caller delivers its progress and log messages, in order, and repeats the last
// progress every kHeartbeat when the operation has said nothing new. So a host's callbacks
// run on its own thread (as delone.h promises; plugins report from TBB workers too) and arrive
// at least every kHeartbeat however long a step of the operation takes; cancellation still
// waits for the operation's next poll.
#pragma once

#include <delone/plugin.h>

#include <functional>

namespace delone {

// Runs `body` (the plugin's run, which must not throw) under the pump when the run has a
// progress or log callback, else on this thread.
void run_pumped(delone_context* ctx, const std::function<void()>& body);

// From any thread of the operation: queue a report for the caller's thread (or, outside
// run_pumped, call the host's callback here). A new stage and a log message return once the
// host has them; a fraction within the stage does not wait.
void post_progress(delone_context* ctx, double fraction, const char* stage);
void post_log(delone_context* ctx, delone_log_level level, const char* message);

} // namespace delone
