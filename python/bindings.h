// The parts of the module tetrabot (python/module.cc adds them in order).
#pragma once

#include <pybind11/pybind11.h>

namespace tetrabot::python {

void AddRecords(pybind11::module_& m);   // Record, SimulationResult, EvolveResult (records.cc)
void AddSpecs(pybind11::module_& m);     // RobotSpec, Model, Controller and their loaders (specs.cc)
void AddEpisodes(pybind11::module_& m);  // simulate, evaluate_batch (episodes.cc)
void AddEvolve(pybind11::module_& m);    // evolve, resume (evolve.cc)

}  // namespace tetrabot::python
