// The engine registry: each engine's factory, or why this build lacks it.
#include <array>

#include "engines.h"
#include "episode_parts.h"
#include "tetrabot/io/error.h"

namespace tetrabot::sim {
namespace {

using Factory = std::unique_ptr<const Engine> (*)(const model::Model&, const Scene&);

struct Entry {
  Factory make;      // nullptr when not built
  const char* hint;  // how to get it when not built
};

// in the order of EngineKind
constexpr std::array<Entry, kEngineNames.size()> kEngines{{
    {&MakeOdeEngine, ""},
#ifdef TETRABOT_HAVE_MUJOCO
    {&MakeMujocoEngine, ""},
#else
    {nullptr,
     "this build has no MuJoCo: install Debian's libmujoco-dev (scripts/setup does) and "
     "rebuild (scripts/build)"},
#endif
    {&MakeNativeEngine, ""},
}};

const Entry& At(EngineKind kind) { return kEngines.at(static_cast<std::size_t>(kind)); }

}  // namespace

std::unique_ptr<const detail::EpisodeKernel> Engine::MakeKernel(const EpisodeSettings&) const {
  return nullptr;
}

bool EngineBuilt(EngineKind kind) { return At(kind).make != nullptr; }

std::string EngineHint(EngineKind kind) { return At(kind).hint; }

EngineKind ParseEngine(const std::string& name, const std::string& where) {
  const auto kind = kEngineNames.Parse(name);
  if (!kind) {
    throw io::InputError(where + ": '" + name + "' is not allowed, allowed " + kEngineNames.List());
  }
  if (!EngineBuilt(*kind)) throw io::InputError(where + ": '" + name + "': " + EngineHint(*kind));
  return *kind;
}

std::unique_ptr<const Engine> MakeEngine(EngineKind kind, const model::Model& model,
                                         const Scene& scene) {
  const Entry& e = At(kind);
  if (e.make == nullptr) {
    throw EngineUnavailable(std::string("engine '") + ToString(kind) + "' unavailable: " + e.hint);
  }
  return e.make(model, scene);
}

}  // namespace tetrabot::sim
