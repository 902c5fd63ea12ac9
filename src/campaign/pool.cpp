// The thread pool of a campaign: shards, the workers, the rows delivered in index order (run_campaign).
#include "biped/campaign/campaign.hpp"

#include "biped/scenario/describe.hpp"
#include "biped/scenario/set.hpp"
#include "biped/sim/batch.hpp"

#include <fmt/format.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <system_error>
#include <thread>

#include "biped/io/output.hpp"
#include "biped/io/yaml_read.hpp"
#include "biped/scenario/results.hpp"
#include "biped/scenario/scenario_yaml.hpp"

#include "sample_rows.hpp"

namespace biped::campaign {

using detail::samples_in_lanes;

bool parse_shard(const std::string& text, Shard& out) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) return false;
  const std::string a = text.substr(0, slash), b = text.substr(slash + 1);
  if (a.empty() || b.empty() || a.find_first_not_of("0123456789") != std::string::npos ||
      b.find_first_not_of("0123456789") != std::string::npos || a.size() > 18 || b.size() > 18)
    return false;
  const std::uint64_t i = std::stoull(a), n = std::stoull(b);
  if (n == 0 || i >= n) return false;
  out = {i, n};
  return true;
}

std::string Shard::text() const { return fmt::format("{}/{}", i, n); }

void keep_buffers_in_heap() {
#if defined(__GLIBC__)
  ::mallopt(M_MMAP_THRESHOLD, 64 << 20);
  ::mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
}

CampaignRun run_campaign(const Campaign& c, const RunOptions& opt) {
  const std::uint64_t runs = opt.runs ? opt.runs : c.runs;
  CampaignRun out;
  out.total = opt.shard.size(sample_count(c, runs));
  const std::uint64_t first = std::min(opt.skip, out.total);
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };

  // Positions within the shard: taken in order from `next`; a finished row waits
  // in `pending` until every row before it was delivered (`delivered`).
  std::atomic<std::uint64_t> next{first};
  std::mutex m;
  std::condition_variable window_open, worker_left;
  std::map<std::uint64_t, SampleRow> pending;
  std::uint64_t delivered = first;
  std::atomic<std::uint64_t> delivered_count{first};
  unsigned active = 0;
  std::exception_ptr error;
  std::atomic<bool> failed{false};
  const auto stopping = [&] { return failed.load() || (opt.stop && opt.stop->load()); };
  const auto deliver_ready = [&] {  // with m held
    while (!pending.empty() && pending.begin()->first == delivered) {
      auto node = pending.extract(pending.begin());
      if (!failed.load()) {
        try {
          if (opt.on_row) opt.on_row(node.mapped());
        } catch (...) {
          error = std::current_exception();
          failed = true;
        }
      }
      ++delivered;
    }
    delivered_count = delivered;
  };
  // batch_width() consecutive positions at a time when the samples run in lanes
  // (samples_in_lanes); each row is the one run_sample gives.
  out.in_lanes = runs_in_lanes(c);
  const std::uint64_t group = out.in_lanes ? static_cast<std::uint64_t>(batch_width()) : 1;
  const auto worker = [&] {
    ReferenceCache cache;
    LaneShared shared;
    std::uint64_t index[kMaxBatchWidth];
    SampleRow rows[kMaxBatchWidth];
    while (!stopping()) {
      const std::uint64_t p = next.fetch_add(group);
      if (p >= out.total) break;
      const auto n = static_cast<std::size_t>(std::min(group, out.total - p));
      if (out.in_lanes) {
        for (std::size_t i = 0; i < n; ++i) index[i] = opt.shard.index(p + i);
        samples_in_lanes(c, std::span<const std::uint64_t>(index, n), cache, shared, std::span<SampleRow>(rows, n));
      } else {
        rows[0] = run_sample(c, opt.shard.index(p), &cache);
      }
      std::unique_lock<std::mutex> lock(m);
      for (std::size_t i = 0; i < n; ++i) pending.emplace(p + i, std::move(rows[i]));
      deliver_ready();
      window_open.notify_all();
      // The row at `delivered` is being computed by a worker that is not waiting
      // here, so this wait always ends; it keeps the reorder buffer small.
      window_open.wait(lock, [&] { return pending.size() < kReorderWindow || failed.load(); });
    }
    const std::lock_guard<std::mutex> lock(m);
    --active;
    worker_left.notify_all();
  };

  const std::uint64_t left = out.total - first;
  const unsigned want = static_cast<unsigned>(std::min<std::uint64_t>(std::max(1u, opt.threads), left));
  std::vector<std::thread> pool;
  pool.reserve(want);
  for (unsigned t = 0; t < want; ++t) {
    {
      const std::lock_guard<std::mutex> lock(m);
      ++active;
    }
    try {
      pool.emplace_back(worker);
    } catch (const std::system_error& e) {  // no more threads (limits, memory): run on those we have
      const std::lock_guard<std::mutex> lock(m);
      --active;
      out.thread_error = e.what();
      break;
    }
  }
  if (pool.empty() && want > 0)
    throw std::runtime_error(fmt::format("cannot start a worker thread ({})", out.thread_error));
  {
    std::unique_lock<std::mutex> lock(m);
    while (active > 0) {
      worker_left.wait_for(lock, std::chrono::milliseconds(200));
      if (opt.progress && active > 0) {
        lock.unlock();
        opt.progress(delivered_count.load(), out.total, elapsed());
        lock.lock();
      }
    }
  }
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
  out.done = delivered;
  out.threads = static_cast<unsigned>(pool.size());
  out.wall_time_s = elapsed();
  if (opt.progress) opt.progress(out.done, out.total, out.wall_time_s);
  return out;
}

}  // namespace biped::campaign
