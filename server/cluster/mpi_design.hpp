#pragma once
// `nnm design` under mpirun / srun: rank 0 runs the design and hands its tasks out one at a time to whichever thread
// of any process asks next (setups differ in cost), computing on its own threads too; the other ranks only evaluate
// tasks. Without an MPI launcher nothing here starts MPI: nnm runs as a plain program.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/design/design.hpp"

namespace nnm::cluster {

class MpiDesign {
 public:
  // The MPI session when this process was started by an MPI launcher (mpirun, srun), else null.
  static std::unique_ptr<MpiDesign> join_if_launched();
  ~MpiDesign();  // rank 0 stops the other ranks first (once the design started); then MPI_Finalize
  MpiDesign(const MpiDesign&) = delete;
  MpiDesign& operator=(const MpiDesign&) = delete;

  bool is_root() const { return rank_ == 0; }
  int rank() const { return rank_; }
  int processes() const { return size_; }
  // Whether rank 0's fingerprint (of its inputs) equals this rank's (a collective, like first_failed).
  bool same_as_root(std::uint64_t fingerprint) const;
  // The lowest rank whose ok is false, or -1 when every rank is ok (a collective: every rank calls it once, before
  // the design, so that a rank that cannot start does not leave the others waiting for it).
  int first_failed(bool ok) const;
  // Rank 0: the executor that spreads the tasks over every process, spec.threads threads each.
  DesignExecutor executor(const Robot& robot, const DesignSpec& spec);
  // Other ranks: evaluate tasks on spec.threads threads until rank 0 says stop.
  void serve(const Robot& robot, const DesignSpec& spec);
  // One stderr line: the tasks and continuations this rank evaluated and the CPU time it took (all its threads).
  void report_share() const;
  // Once the design started, any exception on any rank ends every rank (MPI_Abort, non-zero exit) after one stderr
  // line naming this rank: a rank that stops any other way can leave the others waiting for it for ever.
  [[noreturn]] void abort_all(const std::string& what) const;

 private:
  MpiDesign();
  // Rank 0: hands tasks (numbers from next, shared with rank 0's own threads) to the other ranks' threads as each asks,
  // until every task is evaluated; their outcomes go to outcomes and on_sample.
  void hand_out(const std::vector<DesignTask>& tasks, std::atomic<int>& next,
                std::vector<std::vector<DesignSample>>& outcomes, const DesignSampleSink& on_sample);
  // Rank 0: a stop to every thread of every other rank once each asks for work again.
  void stop_workers();
  // run_design_task here, counted for report_share.
  std::vector<DesignSample> evaluate(const Robot& robot, const DesignSpec& spec, const DesignTask& task,
                                     const DesignSampleSink& on_sample);
  int rank_ = 0;
  int size_ = 1;
  bool started_ = false;  // rank 0: the executor exists, so the other ranks serve and must be stopped
  bool stopped_ = false;
  std::vector<int> idle_;  // rank 0: one entry per thread of another rank that asked for a task and has none yet
  std::atomic<int> tasks_{0}, continuations_{0};  // evaluated on this rank
};

}  // namespace nnm::cluster
