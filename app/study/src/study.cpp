#include "steadyhand/study/study.hpp"

#include "steadyhand/engine/rng.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

namespace sh {

std::vector<StudyJob> study_jobs(const StudyOptions& o) {
  std::vector<StudyJob> jobs;
  const int per = o.pathways * static_cast<int>(o.methods.size());
  for (int p = 0; p < o.participants; ++p) {
    // The participant's randomised order over its (pathway, method) runs: a Fisher–Yates shuffle
    // with the project's generator, so the order is the same on every machine.
    std::vector<int> order(static_cast<std::size_t>(per));
    for (int i = 0; i < per; ++i) order[static_cast<std::size_t>(i)] = i;
    Rng rng(Rng::derive(o.seed, 0x0de5'0000ULL + static_cast<std::uint64_t>(p)));
    for (int i = per - 1; i > 0; --i) {
      const int j = static_cast<int>(rng.next_u64() % static_cast<std::uint64_t>(i + 1));
      std::swap(order[static_cast<std::size_t>(i)], order[static_cast<std::size_t>(j)]);
    }
    std::vector<int> position(static_cast<std::size_t>(per));
    for (int i = 0; i < per; ++i) position[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])] = i;
    for (int w = 0; w < o.pathways; ++w)
      for (std::size_t m = 0; m < o.methods.size(); ++m) {
        StudyJob j;
        j.participant = p;
        j.pathway = w + 1;
        j.method = o.methods[m];
        j.order = position[static_cast<std::size_t>(w * static_cast<int>(o.methods.size()) + static_cast<int>(m))];
        j.index = jobs.size();
        jobs.push_back(j);
      }
  }
  return jobs;
}

std::vector<StudyJob> shard_jobs(const StudyOptions& o) {
  std::vector<StudyJob> all = study_jobs(o), mine;
  for (const StudyJob& j : all)
    if (static_cast<int>(j.index % static_cast<std::size_t>(o.shard_count)) == o.shard_index) mine.push_back(j);
  return mine;
}

std::vector<StudyRow> run_study(const StudyOptions& o, const std::function<StudyResult(const StudyJob&)>& run,
                                const std::function<void(std::size_t, std::size_t)>& progress) {
  const std::vector<StudyJob> jobs = shard_jobs(o);
  std::vector<StudyRow> rows(jobs.size());
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const unsigned n_threads =
      std::max(1u, std::min<unsigned>(o.jobs > 0 ? static_cast<unsigned>(o.jobs) : hw,
                                      static_cast<unsigned>(std::max<std::size_t>(1, jobs.size()))));
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::mutex m;
  std::condition_variable cv;
  std::exception_ptr failure;
  // Each worker takes the next job index; results land in their own slot, so the output does not
  // depend on the number of threads or on which finished first.
  const auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= jobs.size()) return;
      try {
        rows[i] = {jobs[i], run(jobs[i])};
      } catch (...) {
        std::lock_guard lock(m);
        if (!failure) failure = std::current_exception();
        next.store(jobs.size());
      }
      done.fetch_add(1);
      cv.notify_one();
    }
  };
  std::vector<std::thread> threads;
  for (unsigned t = 0; t < n_threads; ++t) threads.emplace_back(worker);
  {
    std::unique_lock lock(m);
    while (done.load() < jobs.size() && !failure) {
      cv.wait_for(lock, std::chrono::milliseconds(200));
      if (progress) progress(done.load(), jobs.size());
    }
  }
  for (std::thread& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
  if (progress) progress(jobs.size(), jobs.size());
  return rows;
}

}  // namespace sh
