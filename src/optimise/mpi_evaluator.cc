#include "tetrabot/optimise/mpi_evaluator.h"

#include <mpi.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "tetrabot/model/model.h"
#include "tetrabot/model/spec_io.h"

namespace tetrabot::optimise {
namespace {

// rank 0 -> worker: [count, K, P, K*P condition values..., index..., genes...]
// (K = 0: the nominal episode; else the K conditions of P values each)
constexpr int kTagWork = 1;
// worker -> rank 0: [count, index..., fitness..., healthy..., second...]
// (second: the second objective, NaN where there is none)
constexpr int kTagResult = 2;
constexpr int kTagStop = 3;     // rank 0 -> worker: the run is over
constexpr int kTagHello = 4;    // worker -> rank 0: [threads]

// Waits for a request without spinning a core: MPI_Test with short sleeps.
void Wait(MPI_Request& request, MPI_Status* status) {
  int done = 0;
  auto pause = std::chrono::microseconds(20);
  for (;;) {
    MPI_Test(&request, &done, status);
    if (done) return;
    std::this_thread::sleep_for(pause);
    if (pause < std::chrono::microseconds(2000)) pause *= 2;
  }
}

// Probes for a message from `source` (or any) without spinning; returns its status.
MPI_Status WaitProbe(int source, int tag) {
  int flag = 0;
  MPI_Status status;
  auto pause = std::chrono::microseconds(20);
  for (;;) {
    MPI_Iprobe(source, tag, MPI_COMM_WORLD, &flag, &status);
    if (flag) return status;
    std::this_thread::sleep_for(pause);
    if (pause < std::chrono::microseconds(2000)) pause *= 2;
  }
}

std::vector<double> Receive(const MPI_Status& probe) {
  int count = 0;
  MPI_Get_count(&probe, MPI_DOUBLE, &count);
  std::vector<double> data(count);
  MPI_Request req;
  MPI_Irecv(data.data(), count, MPI_DOUBLE, probe.MPI_SOURCE, probe.MPI_TAG, MPI_COMM_WORLD, &req);
  Wait(req, MPI_STATUS_IGNORE);
  return data;
}

void Send(const std::vector<double>& data, int dest, int tag) {
  MPI_Request req;
  MPI_Isend(data.data(), static_cast<int>(data.size()), MPI_DOUBLE, dest, tag, MPI_COMM_WORLD,
            &req);
  Wait(req, MPI_STATUS_IGNORE);
}

// the job, broadcast from rank 0: [go, robot YAML size, config YAML size]
// then both texts (the config carries sines, duration, engine, seed and
// conditions)
struct Job {
  bool go = false;
  std::string robot_yaml;
  std::string config_yaml;
};

void BroadcastText(std::string& text) {
  MPI_Request req;
  MPI_Ibcast(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, MPI_COMM_WORLD, &req);
  Wait(req, MPI_STATUS_IGNORE);
}

void BroadcastJob(Job& job) {
  double head[3] = {job.go ? 1.0 : 0.0, static_cast<double>(job.robot_yaml.size()),
                    static_cast<double>(job.config_yaml.size())};
  MPI_Request req;
  MPI_Ibcast(head, 3, MPI_DOUBLE, 0, MPI_COMM_WORLD, &req);
  Wait(req, MPI_STATUS_IGNORE);
  job.go = head[0] != 0.0;
  job.robot_yaml.resize(static_cast<size_t>(head[1]));
  job.config_yaml.resize(static_cast<size_t>(head[2]));
  if (!job.go) return;
  BroadcastText(job.robot_yaml);
  BroadcastText(job.config_yaml);
}

}  // namespace

MpiSession::MpiSession() {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() { MPI_Finalize(); }

void MpiSession::Abort(const std::string& why) {
  std::fprintf(stderr, "tetrabot: error: %s; stopping every rank\n", why.c_str());
  MPI_Abort(MPI_COMM_WORLD, 1);
  std::abort();
}

MpiEvaluator::MpiEvaluator(const MpiSession& session, int threads)
    : session_(session), threads_(threads) {
  if (session.size() == 1) local_ = MakeEvaluator(threads);
}

MpiEvaluator::~MpiEvaluator() {
  if (session_.size() == 1) return;
  if (!started_) {
    Job none;  // bad input before the job: tell the workers there is none
    BroadcastJob(none);
    return;
  }
  for (int w = 1; w < session_.size(); ++w) Send({}, w, kTagStop);
}

void MpiEvaluator::Start(const std::string& robot_yaml, const EvolveConfig& config) {
  if (started_ || session_.size() == 1) return;
  Job job{true, robot_yaml, ToYaml(config)};
  BroadcastJob(job);
  started_ = true;
  for (int w = 1; w < session_.size(); ++w) {
    const std::vector<double> hello = Receive(WaitProbe(w, kTagHello));
    remote_workers_ += static_cast<int>(hello.at(0));
  }
}

int MpiEvaluator::workers() const { return local_ ? local_->workers() : remote_workers_; }

std::vector<Evaluation> MpiEvaluator::Evaluate(const Problem& p, const std::vector<Genome>& genomes) {
  if (local_) return local_->Evaluate(p, genomes);
  std::vector<Evaluation> out(genomes.size());
  if (genomes.empty()) return out;
  // one per thread, or one batch of the problem's lanes per thread (the
  // native engine's SIMD batches)
  const size_t chunk = static_cast<size_t>(std::max(1, remote_workers_ / (session_.size() - 1))) *
                       static_cast<size_t>(std::max(1, p.batch_size()));
  size_t next = 0;
  int outstanding = 0;
  // the conditions every item is scored in
  std::vector<double> head;
  const std::vector<robust::Condition>& drawn = p.drawn();
  head.push_back(static_cast<double>(drawn.size()));
  head.push_back(drawn.empty() ? 0.0 : static_cast<double>(drawn[0].values.size()));
  for (const robust::Condition& c : drawn) head.insert(head.end(), c.values.begin(), c.values.end());
  auto give = [&](int worker) {
    if (next >= genomes.size()) return;
    const size_t n = std::min(chunk, genomes.size() - next);
    std::vector<double> msg{static_cast<double>(n)};
    msg.insert(msg.end(), head.begin(), head.end());
    for (size_t i = 0; i < n; ++i) msg.push_back(static_cast<double>(next + i));
    for (size_t i = 0; i < n; ++i) msg.insert(msg.end(), genomes[next + i].begin(), genomes[next + i].end());
    next += n;
    Send(msg, worker, kTagWork);
    ++outstanding;
  };
  // two items in flight per worker: the next waits in its queue while it
  // computes, so no worker idles for a round trip
  for (int round = 0; round < 2; ++round) {
    for (int w = 1; w < session_.size(); ++w) give(w);
  }
  while (outstanding > 0) {
    const MPI_Status probe = WaitProbe(MPI_ANY_SOURCE, kTagResult);
    const std::vector<double> msg = Receive(probe);
    --outstanding;
    const size_t n = static_cast<size_t>(msg.at(0));
    for (size_t i = 0; i < n; ++i) {
      const size_t index = static_cast<size_t>(msg.at(1 + i));
      const double second = msg.at(1 + 3 * n + i);
      out.at(index) = {msg.at(1 + n + i), msg.at(1 + 2 * n + i) != 0.0,
                       std::isnan(second) ? std::nullopt : std::optional(second)};
    }
    give(probe.MPI_SOURCE);  // the rank that finished gets the next item at once
  }
  return out;
}

bool RunMpiWorker(const MpiSession& session, int threads) {
  Job job;
  BroadcastJob(job);
  if (!job.go) return false;
  const model::RobotSpec robot = model::ParseRobotSpec(job.robot_yaml, "robot from rank 0");
  const auto model = std::make_shared<const model::Model>(model::Compile(robot));
  const EvolveConfig config = ParseEvolveConfig(job.config_yaml, "config from rank 0");
  Problem problem(model, config.sines_per_motor, EpisodeSettingsOf(config));
  problem.SetSecondObjective(SecondObjectiveOf(config));
  std::uint64_t made = 0;  // robust::SetId of the conditions the problem holds
  const std::unique_ptr<Evaluator> evaluator = MakeEvaluator(threads);
  Send({static_cast<double>(evaluator->workers())}, 0, kTagHello);
  const int length = problem.dimension();
  for (;;) {
    const MPI_Status probe = WaitProbe(0, MPI_ANY_TAG);
    const std::vector<double> msg = Receive(probe);
    if (probe.MPI_TAG == kTagStop) return true;
    const size_t n = static_cast<size_t>(msg.at(0));
    // rank 0's conditions: made here when they change (once a generation)
    const size_t k = static_cast<size_t>(msg.at(1)), values = static_cast<size_t>(msg.at(2));
    const size_t at = 3 + k * values;  // the indices
    if (k > 0) {
      std::vector<robust::Condition> drawn(k);
      for (size_t c = 0; c < k; ++c) {
        drawn[c].values.assign(msg.begin() + static_cast<std::ptrdiff_t>(3 + c * values),
                               msg.begin() + static_cast<std::ptrdiff_t>(3 + (c + 1) * values));
      }
      if (robust::SetId(drawn) != made) {
        made = robust::SetId(drawn);
        auto scenarios = ScenariosOf(config, robot, drawn, "conditions from rank 0");
        // the epoch names the set in a cache; a worker has none
        problem.SetConditions(std::move(scenarios), *config.conditions, std::move(drawn), 0);
      }
    }
    std::vector<Genome> genomes(n);
    for (size_t i = 0; i < n; ++i) {
      const double* g = msg.data() + at + n + i * length;
      genomes[i].assign(g, g + length);
    }
    const std::vector<Evaluation> evals = evaluator->Evaluate(problem, genomes);
    std::vector<double> reply{static_cast<double>(n)};
    for (size_t i = 0; i < n; ++i) reply.push_back(msg[at + i]);
    for (const Evaluation& e : evals) reply.push_back(e.fitness);
    for (const Evaluation& e : evals) reply.push_back(e.healthy ? 1.0 : 0.0);
    for (const Evaluation& e : evals) reply.push_back(e.second.value_or(std::nan("")));
    Send(reply, 0, kTagResult);
  }
  (void)session;
}

}  // namespace tetrabot::optimise
