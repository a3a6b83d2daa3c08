#include "tetrabot/control/controller.h"

#include <numbers>
#include <sstream>

#include "tetrabot/io/error.h"
#include "tetrabot/io/number.h"

namespace tetrabot::control {

void CheckResolvedAt(const Controller& c, double dt, const std::string& source) {
  const double most = std::numbers::pi / 4.0 / dt;
  for (int motor = 0; motor < model::kMotors; ++motor) {
    for (int term = 0; term < c.sines_per_motor; ++term) {
      const double f = c.genome[GeneIndex(c.sines_per_motor, motor, term, kFrequency)];
      if (f > most) {
        throw io::InputError(source + ": field 'terms[" + std::to_string(motor) + "][" +
                             std::to_string(term) + "].frequency': " + io::Shortest(f) +
                             " rad/s is too fast for the time step " + io::Shortest(dt) +
                             " s (8 steps a period at the least), allowed [0, " +
                             io::Shortest(most) + "] rad/s");
      }
    }
  }
}

void Validate(const Controller& c, const std::string& source) {
  using io::InputError;
  if (c.sines_per_motor < 1 || c.sines_per_motor > 64) {
    throw InputError(source + ": field 'sines_per_motor': " + std::to_string(c.sines_per_motor) +
                     " is out of range, allowed [1, 64]");
  }
  const int expected = GenomeLength(c.sines_per_motor);
  if (static_cast<int>(c.genome.size()) != expected) {
    throw InputError(source + ": field 'genome': length " + std::to_string(c.genome.size()) +
                     ", expected " + std::to_string(expected) + " (4 params x 4 motors x " +
                     std::to_string(c.sines_per_motor) + " sines)");
  }
  for (int i = 0; i < expected; ++i) {
    if (!std::isfinite(c.genome[i])) {
      throw InputError(source + ": field 'genome[" + std::to_string(i) + "]': not a finite number");
    }
    if (i % kParamsPerTerm == kFrequency && c.genome[i] < 0.0) {
      throw InputError(source + ": field 'genome[" + std::to_string(i) +
                       "]' (frequency): must be >= 0 rad/s");
    }
  }
  std::array<bool, model::kMotors> seen{};
  for (int p : c.permutation) {
    if (p < 0 || p >= model::kMotors || seen[p]) {
      throw InputError(source + ": field 'permutation': must be a permutation of 0, 1, 2, 3");
    }
    seen[p] = true;
  }
}

Controller ControllerOfGenome(std::vector<double> genome, const std::string& source) {
  const int per_sine = GenomeLength(1);
  const auto length = static_cast<long long>(genome.size());
  if (length == 0 || length % per_sine != 0) {
    throw io::InputError(source + ": length " + std::to_string(length) +
                         ", expected a positive multiple of " + std::to_string(per_sine) +
                         " (4 params x 4 motors x n sines)");
  }
  Controller c;
  c.sines_per_motor = static_cast<int>(length / per_sine);
  c.genome = std::move(genome);
  Validate(c, source);
  return c;
}

GenomeBounds Bounds(const model::GenomeSpec& s, int n) {
  GenomeBounds b;
  const int len = GenomeLength(n);
  b.lower.resize(len);
  b.upper.resize(len);
  const double lo[kParamsPerTerm] = {s.offset_min, s.amplitude_min, s.frequency_min, s.phase_min};
  const double hi[kParamsPerTerm] = {s.offset_max, s.amplitude_max, s.frequency_max, s.phase_max};
  for (int i = 0; i < len; ++i) {
    b.lower[i] = lo[i % kParamsPerTerm];
    b.upper[i] = hi[i % kParamsPerTerm];
  }
  return b;
}

void HoldTopMotorIdle(GenomeBounds& b, int n) {
  for (int term = 0; term < n; ++term) {
    for (int param : {kOffset, kAmplitude}) {
      const int i = GeneIndex(n, 0, term, param);
      b.lower[i] = 0.0;
      b.upper[i] = 0.0;
    }
  }
}

bool TopMotorIdle(const Controller& c) {
  for (int term = 0; term < c.sines_per_motor; ++term) {
    for (int param : {kOffset, kAmplitude}) {
      if (c.genome[GeneIndex(c.sines_per_motor, 0, term, param)] != 0.0) return false;
    }
  }
  return true;
}

Permutation ParsePermutation(const std::string& text, const std::string& source) {
  Permutation p{};
  std::stringstream in(text);
  std::string item;
  int count = 0;
  while (std::getline(in, item, ',')) {
    if (count >= model::kMotors) break;
    try {
      size_t used = 0;
      p[count] = std::stoi(item, &used);
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw io::InputError(source + ": '" + text +
                           "' is not a permutation of 0,1,2,3 (e.g. 1,2,0,3)");
    }
    ++count;
  }
  if (count != model::kMotors || in.rdbuf()->in_avail() != 0) {
    throw io::InputError(source + ": '" + text + "' must list 4 motors, e.g. 1,2,0,3");
  }
  Controller c = ZeroController(1);
  c.permutation = p;
  Validate(c, source);
  return p;
}

Controller ZeroController(int n) {
  Controller c;
  c.sines_per_motor = n;
  c.genome.assign(GenomeLength(n), 0.0);
  return c;
}

}  // namespace tetrabot::control
