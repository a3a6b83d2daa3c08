# Paper III.B: "this gait yields movement on a variety of surfaces including
# soft carpet and smooth tiled floor". The best controllers on a grid of
# friction coefficients and contact softness (ODE's soft CFM at the spec's
# time step, with the default ERP), against their speed on the default ground.
format: tetrabot-experiment
version: 1
name: surfaces
kind: surfaces
title: Speed on other surfaces (paper III.B)
robot: default
settings:
  controllers:
    - {best_of: optimisers}
    - {best_of: optimisers, sines: 2}
  mu: [0.3, 0.5, 1, 2, 5]          # Coulomb friction (default 5: Table I)
  cfm: [0.01, 0.02, 0.05, 0.1, 0.2] # soft CFM at dt (default 0.1: kp 2000 N/m, kd 8 N s/m)
  erp: 0.2                         # soft ERP kept at the default's
  duration: 7.5                    # s
scales:
  paper: {}
  quick: {}
  tiny:
    mu: [0.3, 5]
    cfm: [0.02, 0.2]
    duration: 1.0
