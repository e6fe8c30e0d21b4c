#include "server/cluster/mpi_design.hpp"

#include <mpi.h>

#include <sys/resource.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <thread>
#include <utility>

#include "server/cluster/design_wire.hpp"

namespace nnm::cluster {
namespace {

// Worker -> rank 0: its thread count, once. A worker thread -> rank 0: asking for a task, with the outcome of its
// previous one (empty the first time). Rank 0 -> a worker: a task, or stop.
enum Tag : int { kHello = 1, kReady = 2, kTask = 3, kStop = 4 };

// Between polls a waiting thread sleeps: MPI's blocking calls spin and would take a core from the computing threads.
constexpr auto kPollInterval = std::chrono::milliseconds(1);

struct Message {
  int source = 0;
  int tag = 0;
  std::string text;
};

void send_text(const std::string& text, int destination, Tag tag) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, destination, tag, MPI_COMM_WORLD);
}

// The next message matching (source, tag), taken by one thread only (a matched probe); null when none is there yet.
std::optional<Message> poll(int source, int tag) {
  int found = 0;
  MPI_Message handle;
  MPI_Status status;
  MPI_Improbe(source, tag, MPI_COMM_WORLD, &found, &handle, &status);
  if (!found) return std::nullopt;
  int count = 0;
  MPI_Get_count(&status, MPI_CHAR, &count);
  Message message{status.MPI_SOURCE, status.MPI_TAG, std::string(static_cast<std::size_t>(count), '\0')};
  MPI_Mrecv(message.text.data(), count, MPI_CHAR, &handle, MPI_STATUS_IGNORE);
  return message;
}

Message wait_for(int source, int tag) {
  for (;;) {
    if (std::optional<Message> message = poll(source, tag)) return std::move(*message);
    std::this_thread::sleep_for(kPollInterval);
  }
}

int thread_count(const DesignSpec& spec) {
  return spec.threads > 0 ? spec.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

bool launched_by_mpi() {
  // Open MPI's mpirun, PMIx (Open MPI under srun), PMI-1/2 (Slurm's own, MPICH).
  for (const char* variable : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"})
    if (std::getenv(variable)) return true;
  return false;
}

// What an exception says, in one line.
std::string what_of(const std::exception_ptr& failure) {
  try {
    std::rethrow_exception(failure);
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "an exception that is not a std::exception";
  }
}

// Runs tasks on `threads` threads taking numbers from `next`; an exception in any of them ends every rank.
class LocalWorkers {
 public:
  LocalWorkers(const MpiDesign& session, int threads, int count, std::atomic<int>& next, std::function<void(int)> task)
      : task_(std::move(task)) {
    for (int t = 0; t < threads; ++t)
      pool_.emplace_back([this, &session, count, &next] {
        try {
          for (int i = next++; i < count; i = next++) task_(i);
        } catch (...) {
          session.abort_all(what_of(std::current_exception()));
        }
      });
  }
  ~LocalWorkers() {
    for (std::thread& thread : pool_) thread.join();
  }

 private:
  std::function<void(int)> task_;
  std::vector<std::thread> pool_;
};

}  // namespace

std::unique_ptr<MpiDesign> MpiDesign::join_if_launched() {
  if (!launched_by_mpi()) return nullptr;
  return std::unique_ptr<MpiDesign>(new MpiDesign());
}

MpiDesign::MpiDesign() {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_MULTIPLE, &provided);
  if (provided < MPI_THREAD_MULTIPLE) {
    MPI_Finalize();
    throw std::runtime_error("this MPI library does not support MPI_THREAD_MULTIPLE (each process's threads talk to rank 0)");
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiDesign::~MpiDesign() {
  // A rank 0 that failed before the design (a bad spec, an unwritable --out) exits non-zero, and the launcher ends the
  // others: waiting for them here could wait for ranks that failed the same way.
  if (is_root() && started_ && !stopped_) stop_workers();
  MPI_Finalize();
}

bool MpiDesign::same_as_root(std::uint64_t fingerprint) const {
  std::uint64_t root = fingerprint;
  MPI_Bcast(&root, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  return root == fingerprint;
}

int MpiDesign::first_failed(bool ok) const {
  int mine = ok ? size_ : rank_, first = size_;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  return first < size_ ? first : -1;
}

void MpiDesign::report_share() const {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const double cpu_s = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                       1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  char line[160];
  std::snprintf(line, sizeof line, "nnm design: rank %d evaluated %d tasks (%d continuations) in %.2f s CPU\n", rank_,
                tasks_.load(), continuations_.load(), cpu_s);
  std::cerr << line << std::flush;
}

void MpiDesign::abort_all(const std::string& what) const {
  std::cerr << ("nnm design: error: rank " + std::to_string(rank_) + ": " + what + "\n") << std::flush;
  MPI_Abort(MPI_COMM_WORLD, 1);
  std::abort();  // MPI_Abort does not return
}

std::vector<DesignSample> MpiDesign::evaluate(const Robot& robot, const DesignSpec& spec, const DesignTask& task,
                                              const DesignSampleSink& on_sample) {
  // Counted as reported: a polish run does not report the probes it takes over (their probe tasks did).
  const DesignSampleSink counted = [&](const DesignSample& s) {
    continuations_ += s.continued;
    if (on_sample) on_sample(s);
  };
  std::vector<DesignSample> samples = run_design_task(robot, spec, task, counted);
  ++tasks_;
  return samples;
}

DesignExecutor MpiDesign::executor(const Robot& robot, const DesignSpec& spec) {
  started_ = true;
  auto run = [this, &robot, &spec](const std::vector<DesignTask>& tasks, const DesignSampleSink& on_sample) {
    std::vector<std::vector<DesignSample>> outcomes(tasks.size());
    std::atomic<int> next{0};
    {
      LocalWorkers local(*this, thread_count(spec), static_cast<int>(tasks.size()), next,
                         [&](int i) { outcomes[i] = evaluate(robot, spec, tasks[i], on_sample); });
      hand_out(tasks, next, outcomes, on_sample);
    }  // the local threads joined
    return outcomes;
  };
  return {run, size_};
}

void MpiDesign::hand_out(const std::vector<DesignTask>& tasks, std::atomic<int>& next,
                         std::vector<std::vector<DesignSample>>& outcomes, const DesignSampleSink& on_sample) {
  const int count = static_cast<int>(tasks.size());
  int outstanding = 0;
  const auto give = [&](int rank) {
    const int i = next++;
    if (i >= count) return idle_.push_back(rank);
    send_text(task_to_wire(tasks[i]), rank, kTask);
    ++outstanding;
  };
  for (int rank : std::exchange(idle_, {})) give(rank);
  while (outstanding > 0 || next < count) {
    std::optional<Message> ready = poll(MPI_ANY_SOURCE, kReady);
    if (!ready) {
      std::this_thread::sleep_for(kPollInterval);
      continue;
    }
    if (!ready->text.empty()) {
      TaskOutcome outcome = outcome_from_wire(ready->text);
      --outstanding;
      for (const DesignSample& s : outcome.samples) on_sample(s);
      outcomes[outcome.number] = std::move(outcome.samples);
    }
    give(ready->source);
  }
}

void MpiDesign::stop_workers() {
  stopped_ = true;
  int slots = 0;
  for (int rank = 1; rank < size_; ++rank) slots += std::stoi(wait_for(rank, kHello).text);
  int stopped = 0;
  for (int rank : std::exchange(idle_, {})) {
    send_text("", rank, kStop);
    ++stopped;
  }
  for (; stopped < slots; ++stopped) send_text("", wait_for(MPI_ANY_SOURCE, kReady).source, kStop);
}

void MpiDesign::serve(const Robot& robot, const DesignSpec& spec) {
  const int threads = thread_count(spec);
  send_text(std::to_string(threads), 0, kHello);
  std::atomic<int> unused{0};
  const auto evaluate_until_stopped = [&](int) {
    std::string outcome;  // of the previous task: none the first time
    for (;;) {
      send_text(outcome, 0, kReady);
      const Message message = wait_for(0, MPI_ANY_TAG);
      if (message.tag == kStop) return;
      const DesignTask task = task_from_wire(message.text);
      outcome = outcome_to_wire({task.number, evaluate(robot, spec, task, nullptr)});
    }
  };
  LocalWorkers workers(*this, threads, threads, unused, evaluate_until_stopped);
}

}  // namespace nnm::cluster
