# Tetrabot robot spec. Every field: value  # unit; source (paper table or assumption).
# Edit a copy, or start a file with 'extends: default' and give only what changes.
format: tetrabot-robot
version: 1
name: tetrabot-prototype

# rigid tetrahedral frame: one body, 4 vertex spheres + 6 edge tubes
frame:
  mass: 0.776                     # kg; Table II (776 g)
  side_length: 0.48               # m; Table II (480 mm), vertex centre to vertex centre
  vertex_radius: 0.02             # m; assumption: 2 cm rubber-coated vertex spheres (Fig. 2 (d), (g))
  tube_radius: 0.008              # m; assumption: 16 mm carbon-fibre tubes
  vertex_mass_share: 0.5          # 1; assumption: half of the frame mass in the printed ABS vertices, half in the tubes

# central sphere carrying the servos, controller and batteries
sphere:
  mass: 1.392                     # kg; Table II (1392 g)
  radius: 0.07                    # m; Table II (70 mm)

# four extension springs, vertex to mount point; they pull only
spring:
  stiffness: 360                  # N/m; Table II (360 N/m)
  rest_length: 0.15               # m; assumption: pre-stretched about 4 cm at rest, sphere sags about 2 cm
  damping: 0.2                    # N*s/m; assumption: light damping (0-0.5 keeps moderate gaits, 2 kills them)

# servo turning a disk (pulley) whose rim carries the spring mount point; angle 0 puts the mount point nearest the vertex
actuator:
  disk_radius: 0.03               # m; assumption: 3 cm disk (locomotion grows with disk size)
  disk_offset: 0.075              # m; assumption: disk centre 5 mm outside the sphere surface
  max_speed: 6.5                  # rad/s; assumption: a typical servo; the paper's literal 1.130 rad/s cannot move the robot (preset paper-literal-servo)
  max_acceleration: 200           # rad/s^2; assumption: the paper says only that the acceleration was smoothed
  angle_min: -2.6                 # rad; assumption: about 300 degrees of Dynamixel DX-117 travel
  angle_max: 2.6                  # rad; assumption: about 300 degrees of Dynamixel DX-117 travel

# ground contact, Table I: dContactApprox1 | dContactSoftCFM; softness as stiffness and damping so that ERP and CFM follow the time step
contact:
  mu: 5                           # 1; Table I (5.0)
  mu2: 5                          # 1; Table I (5.0)
  stiffness: 2000                 # N/m; Table I: soft CFM 0.1 with ODE's default ERP 0.2 at dt = 1 ms, kp = ERP/(CFM dt)
  damping: 8                      # N*s/m; Table I: kd = (1 - ERP)/CFM at dt = 1 ms
  max_contacts: 4                 # 1; assumption: contact points per geom pair

# time stepping (ODE dWorldStep, fixed step)
simulation:
  dt: 0.001                       # s; assumption: 1 ms, the step Table I's contact values refer to
  gravity: 9.81                   # m/s^2; standard gravity
  settle_time: 1                  # s; assumption: settling from the static solution before t = 0, motors at 0

# an episode beyond these bounds stops and is reported unhealthy
health:
  max_speed: 30                   # m/s; assumption: 10 times any speed seen in a healthy gait
  max_angular_speed: 300          # rad/s; assumption: far above any healthy gait
  max_penetration: 0.03           # m; assumption: deeper ground contact means the contact solver has failed

# search space of the sine-sum controller, equation (5): per motor n terms A + B sin(C t + D)
genome:
  sines_per_motor: 2              # 1; paper: n = 2 for the prototype gait (2, 4, 8 in the optimiser comparison)
  offset_min: -1.3                # rad; assumption: with n = 2 the offsets together span the servo range
  offset_max: 1.3                 # rad; assumption
  amplitude_min: 0                # rad; assumption
  amplitude_max: 1.3              # rad; assumption
  frequency_min: 0                # rad/s; assumption
  frequency_max: 40               # rad/s; assumption: up to 6.4 Hz, twice the vertical resonance
  phase_min: 0                    # rad; assumption
  phase_max: 6.283185307179586    # rad; assumption: 2 pi

# electrical power (analyze power): per servo a DC motor behind a gear train, P = I^2 R + k_t I omega_m, I = motor torque / k_t, no regeneration; plus the electronics' standing power; battery packs
power:
  standing_power: 0.77            # W; Table III, 'not moving' (0.77 W)
  supply_voltage: 15              # V; II.E: the 15 V battery packs feed the servos
  torque_constant: 0.009          # N*m/A; assumption: DX-117 class coreless motor; with the gear ratio a no-load disk speed of 8.7 rad/s at 15 V
  winding_resistance: 5           # ohm; assumption: stall current 3 A at 15 V, stall torque 3.6 N*m at the disk (DX-117 about 3.7 N*m)
  gear_ratio: 192.6               # 1; assumption: Dynamixel DX-117 gear reduction 1/192.6 (maker's data, not the paper)
  gear_efficiency: 0.7            # 1; assumption: a multi-stage spur gear train, both directions of power flow
  battery_packs: 2                # 1; II.E: two battery packs in the sphere
  battery_voltage: 15             # V; II.E: 15 V each
  battery_capacity: 2200          # mA*h; II.E: 2200 mAh each
