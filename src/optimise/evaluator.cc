#include "tetrabot/optimise/evaluator.h"

#include <algorithm>
#include <cstring>

namespace tetrabot::optimise {

std::vector<Evaluation> SerialEvaluator::Evaluate(const Problem& p,
                                                  const std::vector<Genome>& genomes) {
  return p.EvaluateBatch(genomes);
}

ThreadEvaluator::ThreadEvaluator(int threads) : workers_(threads) {}

std::vector<Evaluation> ThreadEvaluator::Evaluate(const Problem& p,
                                                  const std::vector<Genome>& genomes) {
  std::vector<Evaluation> out(genomes.size());
  // one genome per task (or one batch of the problem's lanes: the native
  // engine's SIMD batches): episodes take milliseconds, so scheduling is
  // cheap and dynamic load balancing keeps every thread busy to the end of
  // a batch; each task writes its own slots, and a lane's result is the
  // genome's alone, so the results do not depend on which thread ran it
  const int lanes = p.batch_size();
  if (lanes <= 1) {
    workers_.For(static_cast<int>(genomes.size()), [&](int i) {
      out[static_cast<size_t>(i)] = p.Evaluate(genomes[static_cast<size_t>(i)]);
    });
    return out;
  }
  const size_t k = static_cast<size_t>(lanes);
  const int tasks = static_cast<int>((genomes.size() + k - 1) / k);
  workers_.For(tasks, [&](int t) {
    const size_t first = static_cast<size_t>(t) * k;
    const size_t last = std::min(genomes.size(), first + k);
    const std::vector<Genome> batch(genomes.begin() + static_cast<std::ptrdiff_t>(first),
                                    genomes.begin() + static_cast<std::ptrdiff_t>(last));
    const std::vector<Evaluation> r = p.EvaluateBatch(batch);
    std::copy(r.begin(), r.end(), out.begin() + static_cast<std::ptrdiff_t>(first));
  });
  return out;
}

std::unique_ptr<Evaluator> MakeEvaluator(int threads) {
  if (threads == 1) return std::make_unique<SerialEvaluator>();
  return std::make_unique<ThreadEvaluator>(threads);
}

std::string GenomeKey(const Genome& g) {
  std::string key(g.size() * sizeof(double), '\0');
  if (!g.empty()) std::memcpy(key.data(), g.data(), key.size());
  return key;
}

namespace {
// the cache's key: the engine's number, then the genome's bytes
std::string CacheKey(sim::EngineKind engine, const Genome& g) {
  return static_cast<char>(engine) + GenomeKey(g);
}
}  // namespace

const Evaluation* FitnessCache::Find(sim::EngineKind engine, const Genome& g) {
  if (capacity_ == 0) return nullptr;
  const auto it = index_.find(CacheKey(engine, g));
  if (it == index_.end()) return nullptr;
  entries_.splice(entries_.end(), entries_, it->second);  // now the most recently used
  return &it->second->second;
}

void FitnessCache::Insert(sim::EngineKind engine, const Genome& g, const Evaluation& e) {
  if (capacity_ == 0) return;
  std::string key = CacheKey(engine, g);
  if (index_.count(key)) return;
  entries_.emplace_back(key, e);
  index_.emplace(std::move(key), std::prev(entries_.end()));
  while (static_cast<int>(entries_.size()) > capacity_) {
    index_.erase(entries_.front().first);
    entries_.pop_front();
  }
}

std::vector<std::pair<Genome, Evaluation>> FitnessCache::Entries(sim::EngineKind engine) const {
  std::vector<std::pair<Genome, Evaluation>> out;
  out.reserve(entries_.size());
  for (const auto& [key, eval] : entries_) {
    if (key[0] != static_cast<char>(engine)) continue;
    Genome g((key.size() - 1) / sizeof(double));
    std::memcpy(g.data(), key.data() + 1, key.size() - 1);
    out.emplace_back(std::move(g), eval);
  }
  return out;
}

std::vector<Evaluation> CachedEvaluator::Evaluate(const Problem& p,
                                                  const std::vector<Genome>& genomes) {
  std::vector<Evaluation> out(genomes.size());
  std::vector<Genome> todo;
  std::vector<size_t> where;
  // answered by the cache, or simulated once even if repeated within the batch
  std::unordered_map<std::string, size_t> first_in_batch;
  std::vector<std::pair<size_t, size_t>> repeats;  // (index, index of its twin in todo)
  for (size_t i = 0; i < genomes.size(); ++i) {
    if (const Evaluation* e = cache_.Find(p.engine(), genomes[i])) {
      out[i] = *e;
      ++counts_.cache_hits;
      continue;
    }
    const auto [it, fresh] = first_in_batch.emplace(GenomeKey(genomes[i]), todo.size());
    if (!fresh && cache_.capacity() > 0) {
      repeats.emplace_back(i, it->second);
      ++counts_.cache_hits;
      continue;
    }
    todo.push_back(genomes[i]);
    where.push_back(i);
  }
  const std::vector<Evaluation> simulated = inner_.Evaluate(p, todo);
  for (size_t j = 0; j < todo.size(); ++j) {
    out[where[j]] = simulated[j];
    cache_.Insert(p.engine(), todo[j], simulated[j]);
    counts_.unhealthy += !simulated[j].healthy;
  }
  for (const auto& [i, j] : repeats) out[i] = simulated[j];
  counts_.evaluations += static_cast<std::int64_t>(genomes.size());
  counts_.simulations += static_cast<std::int64_t>(todo.size());
  return out;
}

}  // namespace tetrabot::optimise
