// run/mpi_transport.h over Open MPI (or any MPI-3 library).
#include "swc/run/mpi_transport.h"

#include <fmt/format.h>
#define OMPI_SKIP_MPICXX 1  // the C API only
#include <mpi.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <deque>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <utility>

#include "swc/core/bytes.h"
#include "swc/core/error.h"

namespace swc::run {
namespace {

constexpr int kTagRequest = 1, kTagAssign = 2;
constexpr std::uint64_t kNone = ~std::uint64_t(0);
constexpr std::uint64_t kChunk = std::uint64_t(1) << 30;  // broadcast piece, < INT_MAX

/// Sleeps between polls: short while messages arrive, up to 1 ms when nothing happens.
class Backoff {
 public:
  void reset() { us_ = 20; }
  void nap() {
    std::this_thread::sleep_for(std::chrono::microseconds(us_));
    us_ = std::min(us_ * 2, 1000);
  }

 private:
  int us_ = 20;
};

void wait(MPI_Request& r) {
  Backoff b;
  int done = 0;
  for (;;) {
    MPI_Test(&r, &done, MPI_STATUS_IGNORE);
    if (done) return;
    b.nap();
  }
}

class MpiTransport final : public Transport {
 public:
  MpiTransport(int* argc, char*** argv) {
    int provided = 0;
    MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
    if (provided < MPI_THREAD_FUNNELED) {
      MPI_Finalize();
      throw std::runtime_error("the MPI library does not support MPI_THREAD_FUNNELED");
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    char v[MPI_MAX_LIBRARY_VERSION_STRING] = {};
    int len = 0;
    MPI_Get_library_version(v, &len);
    version_ = std::string(v, static_cast<std::size_t>(std::max(len, 0)));
    version_ = version_.substr(0, version_.find_first_of(",\n"));
    fatal_fd_ = ::dup(2);
  }
  ~MpiTransport() override {
    MPI_Finalize();
    if (fatal_fd_ >= 0) ::close(fatal_fd_);
  }

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::string name() const override { return "MPI (" + version_ + ")"; }

  void distribute(std::span<const std::uint64_t> todo,
                  const std::function<std::string(std::uint64_t)>& compute,
                  const std::function<void(std::uint64_t, std::string&&)>& done) override {
    if (size_ == 1) {
      try {
        for (std::uint64_t b : todo) done(b, compute(b));
      } catch (...) {
        fail(std::current_exception());
      }
      return;
    }
    if (rank_ == 0)
      serve(todo, compute, done);
    else
      work(compute);
  }

  void broadcast(std::string& bytes) override {
    std::uint64_t n = bytes.size();
    MPI_Request r;
    MPI_Ibcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD, &r);
    wait(r);
    if (rank_ != 0) bytes.assign(static_cast<std::size_t>(n), '\0');
    for (std::uint64_t off = 0; off < n; off += kChunk) {
      const int c = static_cast<int>(std::min(kChunk, n - off));
      MPI_Ibcast(bytes.data() + off, c, MPI_BYTE, 0, MPI_COMM_WORLD, &r);
      wait(r);
    }
  }

 private:
  /// Rank 0: a thread computes blocks from the queue; this thread answers the other ranks.
  void serve(std::span<const std::uint64_t> todo,
             const std::function<std::string(std::uint64_t)>& compute,
             const std::function<void(std::uint64_t, std::string&&)>& done) {
    std::mutex m;
    std::deque<std::uint64_t> queue(todo.begin(), todo.end());
    std::vector<std::pair<std::uint64_t, std::string>> finished, batch;
    std::exception_ptr error;
    bool local_done = false;
    std::thread local([&] {
      try {
        for (;;) {
          std::uint64_t b;
          {
            std::lock_guard<std::mutex> l(m);
            if (queue.empty()) break;
            b = queue.front();
            queue.pop_front();
          }
          std::string s = compute(b);
          std::lock_guard<std::mutex> l(m);
          finished.emplace_back(b, std::move(s));
        }
      } catch (...) {
        std::lock_guard<std::mutex> l(m);
        error = std::current_exception();
      }
      std::lock_guard<std::mutex> l(m);
      local_done = true;
    });
    try {
      int active = size_ - 1;
      Backoff backoff;
      for (;;) {
        bool busy = false;
        std::exception_ptr e;
        {
          std::lock_guard<std::mutex> l(m);
          batch.swap(finished);
          e = error;
        }
        if (e) fail(e);
        for (auto& [b, s] : batch) done(b, std::move(s));
        busy = !batch.empty();
        batch.clear();
        int flag = 0;
        MPI_Status st;
        MPI_Iprobe(MPI_ANY_SOURCE, kTagRequest, MPI_COMM_WORLD, &flag, &st);
        if (flag) {
          busy = true;
          int count = 0;
          MPI_Get_count(&st, MPI_BYTE, &count);
          std::string msg(static_cast<std::size_t>(count), '\0');
          MPI_Recv(msg.data(), count, MPI_BYTE, st.MPI_SOURCE, kTagRequest, MPI_COMM_WORLD,
                   MPI_STATUS_IGNORE);
          ByteReader r(msg);
          const auto b = r.get<std::uint64_t>();
          if (b != kNone) done(b, std::string(r.take(r.remaining())));
          std::uint64_t next = kNone;
          {
            std::lock_guard<std::mutex> l(m);
            if (!queue.empty()) {
              next = queue.front();
              queue.pop_front();
            }
          }
          MPI_Send(&next, 1, MPI_UINT64_T, st.MPI_SOURCE, kTagAssign, MPI_COMM_WORLD);
          if (next == kNone) --active;
        }
        bool local_finished;
        {
          std::lock_guard<std::mutex> l(m);
          local_finished = local_done && finished.empty() && !error;
        }
        if (local_finished && active == 0) break;
        if (busy)
          backoff.reset();
        else
          backoff.nap();
      }
    } catch (...) {
      fail(std::current_exception());  // does not return: the local thread dies with the run
    }
    local.join();
  }

  /// Other ranks: ask for a block, compute it, send it back with the next request.
  void work(const std::function<std::string(std::uint64_t)>& compute) {
    ByteWriter first;
    first.put(kNone);
    std::string msg = std::move(first).str();
    for (;;) {
      MPI_Request r;
      MPI_Isend(msg.data(), static_cast<int>(msg.size()), MPI_BYTE, 0, kTagRequest, MPI_COMM_WORLD,
                &r);
      wait(r);
      std::uint64_t b = kNone;
      MPI_Irecv(&b, 1, MPI_UINT64_T, 0, kTagAssign, MPI_COMM_WORLD, &r);
      wait(r);
      if (b == kNone) return;
      std::string s;
      try {
        s = compute(b);
      } catch (...) {
        fail(std::current_exception());
      }
      if (s.size() > std::uint64_t(1) << 31)
        fail(std::make_exception_ptr(
            std::runtime_error("a block's results exceed 2 GiB: use smaller blocks")));
      ByteWriter w;
      w.put(b);
      w.append(s);
      msg = std::move(w).str();
    }
  }

  [[noreturn]] void fail(std::exception_ptr e) {
    std::string what = "unknown exception";
    int code = 3;
    try {
      std::rethrow_exception(e);
    } catch (const InvalidArgument& x) {
      what = x.what();
      code = 2;
    } catch (const std::exception& x) {
      what = x.what();
    } catch (...) {
    }
    const std::string line = fmt::format(
        "swc: rank {} of {} failed: {}; ending the run (no output "
        "is written; the journal, if any, is kept for --resume)\n",
        rank_, size_, what);
    if (fatal_fd_ >= 0 && ::write(fatal_fd_, line.data(), line.size()) < 0) {
    }
    MPI_Abort(MPI_COMM_WORLD, code);
    std::abort();
  }

  int rank_ = 0, size_ = 1;
  std::string version_;
  int fatal_fd_ = -1;
};

}  // namespace

bool mpi_available() {
  return true;
}

bool all_stopped(double timeout_s) {
  int in = 1, out = 0;
  MPI_Request r;
  MPI_Iallreduce(&in, &out, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD, &r);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  Backoff b;
  int done = 0;
  while (std::chrono::steady_clock::now() < end) {
    MPI_Test(&r, &done, MPI_STATUS_IGNORE);
    if (done) return true;
    b.nap();
  }
  return false;  // the request stays pending: the caller aborts the run
}

void abort_run(int code) {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::abort();
}

std::unique_ptr<Transport> make_mpi_transport(int* argc, char*** argv) {
  return std::make_unique<MpiTransport>(argc, argv);
}

}  // namespace swc::run
