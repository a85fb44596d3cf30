// pmorph internal: one loop for Sequential_tag / Parallel_tag with progress reporting and cancellation.
#ifndef PMORPH_INTERNAL_PARALLEL_H
#define PMORPH_INTERNAL_PARALLEL_H

#include <CGAL/tags.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <functional>
#include <mutex>
#include <type_traits>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#endif
#ifdef PMORPH_TSAN_THREADS
#include <exception>
#include <thread>
#include <vector>
#include <tbb/global_control.h>
#endif

namespace pmorph {

/// The progress/cancellation callback of CGAL's point-set functions: receives the fraction done in [0, 1],
/// returns false to stop. In parallel runs it is called from a worker thread, never concurrently.
using Progress_callback = std::function<bool(double)>;

namespace internal {

/// Runs `body(begin, end)` over chunks of [0, n). Every index is processed exactly once (unless cancelled)
/// and the work done for index i must not depend on the chunking: that is what makes 1 and N threads give
/// bit-identical results. Returns false when the callback asked to stop; chunks are small so a stop request
/// is honoured within a few milliseconds.
template <typename ConcurrencyTag, typename ChunkBody>
bool chunked_for(std::size_t n, ChunkBody&& body, const Progress_callback& callback = {},
                 std::size_t chunk = 256) {
#ifndef CGAL_LINKED_WITH_TBB
  static_assert(!std::is_convertible<ConcurrencyTag, CGAL::Parallel_tag>::value,
                "Parallel_tag is enabled but TBB is unavailable.");
#endif
  if (n == 0) return !callback || callback(1.0);
  chunk = std::max<std::size_t>(1, chunk);
  std::atomic<bool> stop{false};
  std::atomic<std::size_t> done{0};
  std::mutex report_mutex;
  auto last_report = std::chrono::steady_clock::now();
  auto report = [&](std::size_t count) {
    std::size_t total = done.fetch_add(count) + count;
    if (!callback) return;
    std::unique_lock<std::mutex> lock(report_mutex, std::try_to_lock);
    if (!lock.owns_lock()) return;
    auto now = std::chrono::steady_clock::now();
    if (total < n && now - last_report < std::chrono::milliseconds(20)) return;
    last_report = now;
    if (!callback(double(total) / double(n))) stop = true;
  };
  auto run_chunk = [&](std::size_t b, std::size_t e) {
    if (stop.load(std::memory_order_relaxed)) return;
    body(b, e);
    report(e - b);
  };
#ifdef PMORPH_TSAN_THREADS
  // ThreadSanitizer builds only (scripts/sanitize tsan, PMORPH_SANITIZE=thread): libtbb.so is not
  // instrumented, so its task hand-offs are invisible to TSan and the TBB code instantiated here is reported
  // as racing with itself. The same chunks are run instead by as many std::threads as TBB would use
  // (tbb::global_control's limit), which TSan follows: every report is then about the bodies.
  if constexpr (std::is_convertible<ConcurrencyTag, CGAL::Parallel_tag>::value) {
    const std::size_t chunks = (n + chunk - 1) / chunk;
    const std::size_t threads = std::min<std::size_t>(
        chunks, std::max<std::size_t>(1, tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)));
    std::atomic<std::size_t> next{0};
    std::exception_ptr error;
    std::mutex error_mutex;
    auto worker = [&] {
      try {
        for (std::size_t c; (c = next++) < chunks;) run_chunk(c * chunk, std::min(n, (c + 1) * chunk));
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        stop = true;
      }
    };
    std::vector<std::thread> pool;
    for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(worker);
    worker();
    for (std::thread& t : pool) t.join();
    if (error) std::rethrow_exception(error);
    return !stop;
  }
#elif defined(CGAL_LINKED_WITH_TBB)
  if constexpr (std::is_convertible<ConcurrencyTag, CGAL::Parallel_tag>::value) {
    const std::size_t chunks = (n + chunk - 1) / chunk;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, chunks, 1),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t c = r.begin(); c != r.end(); ++c)
                          run_chunk(c * chunk, std::min(n, (c + 1) * chunk));
                      });
    return !stop;
  }
#endif
  for (std::size_t b = 0; b < n && !stop; b += chunk) run_chunk(b, std::min(n, b + chunk));
  return !stop;
}

/// Per-index convenience form of chunked_for.
template <typename ConcurrencyTag, typename Body>
bool parallel_for_each_index(std::size_t n, Body&& body, const Progress_callback& callback = {}) {
  return chunked_for<ConcurrencyTag>(
      n, [&](std::size_t b, std::size_t e) { for (std::size_t i = b; i < e; ++i) body(i); }, callback);
}

}  // namespace internal
}  // namespace pmorph

#endif  // PMORPH_INTERNAL_PARALLEL_H
