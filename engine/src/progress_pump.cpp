#include "progress_pump.hpp"

#include "run_context.hpp"

#include <system_error>
#include <thread>

namespace delone {
namespace {

// The host's callbacks, outside the lock; a callback that throws (it must not: they are C
// functions) counts as a cancel rather than tearing down the run.
void deliver(delone_context* ctx, const delone_context::Event& e) {
  try {
    if (e.is_log) {
      if (ctx->options.log) ctx->options.log(ctx->options.user, e.level, e.text.c_str());
    } else if (ctx->options.progress &&
               ctx->options.progress(ctx->options.user, e.fraction, e.text.c_str())) {
      ctx->cancelled = true;
    }
  } catch (...) {
    ctx->cancelled = true;
  }
}

void pump(delone_context* ctx) {
  using clock = std::chrono::steady_clock;
  delone_context::Event last{false, DELONE_LOG_INFO, 0, "starting"};
  auto heard = clock::now(); // when the host last had a progress call
  std::unique_lock<std::mutex> lock(ctx->mutex);
  for (;;) {
    ctx->wake.wait_until(lock, heard + kHeartbeat, [&] { return !ctx->events.empty() || ctx->finished; });
    std::vector<delone_context::Event> batch;
    batch.swap(ctx->events);
    const bool done = ctx->finished;
    const uint64_t through = ctx->posted;
    lock.unlock();
    for (const auto& e : batch) {
      if (!e.is_log && ctx->cancelled) continue; // the host has said stop: no more progress
      deliver(ctx, e);
      if (!e.is_log) last = e, heard = clock::now();
    }
    if (!done && clock::now() >= heard + kHeartbeat) {
      if (!ctx->cancelled && ctx->options.progress) deliver(ctx, last);
      heard = clock::now();
    }
    lock.lock();
    ctx->delivered = through;
    ctx->handed.notify_all();
    if (done && ctx->events.empty()) return;
  }
}

} // namespace

void run_pumped(delone_context* ctx, const std::function<void()>& body) {
  if (ctx->options.progress || ctx->options.log) {
    {
      std::lock_guard<std::mutex> lock(ctx->mutex);
      ctx->pumped = true;
      ctx->finished = false;
    }
    try {
      std::thread worker([&] {
        body();
        std::lock_guard<std::mutex> lock(ctx->mutex);
        ctx->finished = true;
        ctx->wake.notify_one();
      });
      pump(ctx);
      worker.join();
      std::lock_guard<std::mutex> lock(ctx->mutex);
      ctx->pumped = false;
      return;
    } catch (const std::system_error&) {
      // No thread to be had (a process at its thread limit): the run goes on here, its
      // reports straight to the callbacks.
      std::lock_guard<std::mutex> lock(ctx->mutex);
      ctx->pumped = false;
    }
  }
  body();
}

namespace {

// A new stage and every log message wait until the host has them: what the host last heard
// before a crash names the stage it happened in (the batch converter reports it), and a
// message is never lost with the process. Fraction updates within a stage do not wait.
void post(delone_context* ctx, std::unique_lock<std::mutex>& lock, delone_context::Event e, bool wait) {
  ctx->events.push_back(std::move(e));
  const uint64_t mine = ++ctx->posted;
  ctx->wake.notify_one();
  if (wait) ctx->handed.wait(lock, [&] { return ctx->delivered >= mine; });
}

} // namespace

void post_progress(delone_context* ctx, double fraction, const char* stage) {
  std::unique_lock<std::mutex> lock(ctx->mutex);
  const bool new_stage = ctx->stage != (stage ? stage : "") || ctx->posted == 0;
  ctx->stage = stage ? stage : "";
  if (ctx->pumped) {
    // Reports of one stage faster than the host takes them become the latest one.
    if (!new_stage && !ctx->events.empty() && !ctx->events.back().is_log &&
        ctx->events.back().text == ctx->stage)
      ctx->events.back().fraction = fraction;
    else
      post(ctx, lock, {false, DELONE_LOG_INFO, fraction, ctx->stage}, new_stage);
    return;
  }
  if (ctx->options.progress && ctx->options.progress(ctx->options.user, fraction, ctx->stage.c_str()))
    ctx->cancelled = true;
}

void post_log(delone_context* ctx, delone_log_level level, const char* message) {
  std::unique_lock<std::mutex> lock(ctx->mutex);
  if (ctx->pumped) {
    post(ctx, lock, {true, level, 0, message}, true);
    return;
  }
  if (ctx->options.log) ctx->options.log(ctx->options.user, level, message);
}

} // namespace delone
