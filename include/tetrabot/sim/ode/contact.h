// The model's engine-neutral contact (model::ContactSpec: stiffness and
// damping per contact point, friction, points per pair) in ODE's terms. No
// ODE header: `robot show` and the surfaces experiment use it too.
#pragma once

#include "tetrabot/model/model.h"

namespace tetrabot::sim::ode {

// The model's soft contact (stiffness kp, N/m, and damping kd, N*s/m, per
// contact point) in ODE's terms at time step dt (s): the error reduction
// parameter ERP = dt kp / (dt kp + kd) (1) and the constraint force mixing
// CFM = 1 / (dt kp + kd) (s/kg, as ODE reads it for a contact). The ODE
// engine uses them (sim/ode/ode_engine.cc, which says how the rest of the
// contact maps); `robot show` prints them. dt > 0 and kp, kd not both 0, as
// a valid spec has; throws nothing.
struct SoftContact {
  double erp = 0;  // 1
  double cfm = 0;  // s/kg
};
SoftContact ContactSoftness(const model::ContactSpec& contact, double dt);

// The inverse, for a surface given in ODE's terms (an experiment that varies
// Table I's CFM): the stiffness kp = ERP / (CFM dt) and damping kd = (1 -
// ERP) / CFM per contact point that ContactSoftness maps back to erp and cfm
// at dt. cfm > 0 and dt > 0; throws nothing.
struct StiffnessDamping {
  double stiffness = 0;  // N/m
  double damping = 0;    // N*s/m
};
StiffnessDamping ContactFromSoftness(double erp, double cfm, double dt);

}  // namespace tetrabot::sim::ode
