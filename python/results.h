// The module's result objects: a Record (a field table's values with units)
// and the two that carry more (python/records.cc binds them).
#pragma once

#include <string>

#include "convert.h"
#include "tetrabot/control/controller.h"

namespace tetrabot::python {

// What simulate returns: the episode's record (records::EpisodeFields),
// its engine and controller, and with trajectory=True the recorded samples
// as a Record of arrays (formats::TrajectoryChannels).
struct SimulationResult : Record {
  std::string engine;
  control::Controller controller;
  py::object trajectory = py::none();
};

// What evolve and resume return: the run's result.json record
// (records::RunResultFields), its directory and the best genome.
struct EvolveResult : Record {
  std::string dir;
  py::array_t<double> best_genome;
};

}  // namespace tetrabot::python
