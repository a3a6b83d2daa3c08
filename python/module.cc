// The Python module `tetrabot` (pybind11): the library's specs, episodes,
// batches and evolve runs for experiments written in Python. A front end
// like the CLI (apps/tetrabot/): it parses, calls and converts; what a value
// means and what is refused is the library's. Bad input raises ValueError
// with the one-line message the CLI prints after "tetrabot: error: ".
#include <pybind11/pybind11.h>

#include <filesystem>

#include "bindings.h"
#include "tetrabot/io/error.h"
#include "tetrabot/sim/engine.h"
#include "tetrabot/version.h"

namespace py = pybind11;

PYBIND11_MODULE(tetrabot, m) {
  using namespace tetrabot;
  m.doc() =
      "Tetrabot: simulation and evolution of resonance-driven locomotion (Neubert et al.). "
      "load_robot, compile, load_controller, genome_bounds; simulate (one episode), "
      "evaluate_batch (the fitness of a 2-D array of genomes); evolve and resume (run "
      "directories). Bad input raises ValueError with the CLI's one-line message.";
  m.attr("__version__") = Version();
  py::list engines;
  for (int i = 0; i < static_cast<int>(sim::kEngineNames.size()); ++i) {
    const auto e = static_cast<sim::EngineKind>(i);
    if (sim::EngineBuilt(e)) engines.append(sim::ToString(e));
  }
  m.attr("ENGINES") = py::tuple(engines);

  // the CLI's exit code 2 (bad input) is ValueError, 4 (cannot write) OSError
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const io::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const io::WriteError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const std::filesystem::filesystem_error& e) {
      PyErr_SetString(PyExc_OSError,
                      (e.path1().string() + ": " + e.code().message()).c_str());
    } catch (const sim::EngineUnavailable& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  python::AddRecords(m);
  python::AddSpecs(m);
  python::AddEpisodes(m);
  python::AddEvolve(m);
}
