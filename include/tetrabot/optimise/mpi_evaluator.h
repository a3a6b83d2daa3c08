// Distributed evaluation over MPI (built with TETRABOT_MPI). Rank 0 runs the
// algorithm and owns the run directory; it hands work items (a few genomes
// each, by index) to the other ranks as they ask for more, so that faster
// ranks are never idle while a slow one finishes; each worker rank evaluates
// its items with its own thread pool. Results are stored by index, so a run
// is byte-identical to a single-process run with the same seed.
//
// Errors: MPI's default error handler ends every rank on a failed MPI call,
// so these functions throw nothing of their own; a run that must stop on one
// rank calls MpiSession::Abort.
#pragma once

#include <memory>
#include <string>

#include "tetrabot/optimise/config.h"
#include "tetrabot/optimise/evaluator.h"

namespace tetrabot::optimise {

// MPI_Init_thread on construction, MPI_Finalize on destruction.
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  int rank() const { return rank_; }
  int size() const { return size_; }
  // ends every rank at once (a fatal error on one of them)
  [[noreturn]] static void Abort(const std::string& why);

 private:
  int rank_ = 0;
  int size_ = 1;
};

// Rank 0's evaluator. Start() sends the job (robot spec YAML, sines per
// motor, episode duration and engine) to the workers; the destructor tells them to stop
// (or, if no job was ever sent, that there is none). Evaluate must follow
// Start; with a single rank it evaluates locally on `threads_per_rank`
// threads (0: every core) and throws what that evaluator throws.
class MpiEvaluator final : public Evaluator {
 public:
  MpiEvaluator(const MpiSession& session, int threads_per_rank);
  ~MpiEvaluator() override;
  void Start(const std::string& robot_yaml, const EvolveConfig& config);
  std::vector<Evaluation> Evaluate(const Problem& p, const std::vector<Genome>& genomes) override;
  int workers() const override;
  // Start was called (with several ranks): the destructor ends the job;
  // otherwise it tells the workers there is none
  bool started() const { return started_; }

 private:
  const MpiSession& session_;
  int threads_;
  bool started_ = false;
  std::unique_ptr<Evaluator> local_;  // a single rank evaluates by itself
  int remote_workers_ = 0;            // summed thread counts of the worker ranks
};

// The loop of a worker rank: waits for the job, evaluates work items until
// told to stop. Returns when the run ends (true) or when told there is no
// job (false): a worker that serves several runs in turn (`tetrabot
// experiment --mpi`, one MpiEvaluator per run) calls it until it returns
// false. Throws io::InputError if rank 0's robot spec does not parse (rank 0
// validated it, so a bug), and what its evaluator throws.
bool RunMpiWorker(const MpiSession& session, int threads);

}  // namespace tetrabot::optimise
