// The engines' factories, for the registry in engine.cc only. Each is defined
// in its engine's folder (src/sim/ode/, src/sim/mujoco/, src/sim/native/), the only code that
// includes that engine's headers.
#pragma once

#include <memory>

#include "tetrabot/sim/engine.h"

namespace tetrabot::sim {

std::unique_ptr<const Engine> MakeOdeEngine(const model::Model& model, const Scene& scene);
#ifdef TETRABOT_HAVE_MUJOCO
std::unique_ptr<const Engine> MakeMujocoEngine(const model::Model& model, const Scene& scene);
#endif
std::unique_ptr<const Engine> MakeNativeEngine(const model::Model& model, const Scene& scene);

}  // namespace tetrabot::sim
