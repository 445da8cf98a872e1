# The events of experiments/events.yaml on real hardware: the thesis car at
# 504.5 kg over the speed bump, the pothole, the kerb step and the measured
# profile (the events study's shapes, speeds and lead-ins), the passive car
# and two laws, on three corners swept on the same profiles
# (controllers.corner):
# - `linear`: the thesis' corner (linear damper, no stops, a bilateral
#   point-contact tyre): the events study's own model;
# - `hardware`: bump and rebound stops, a tyre that leaves the road and
#   envelops the obstacles over a 0.25 m contact patch, the laws' own
#   linear damper;
# - `mr`: the same with an MR damper (the modified Bouc–Wen model of
#   Spencer et al. 1997 with its coil lag), its forces scaled by 0.65 so
#   that its equivalent coefficient spans about the thesis band (1500 to
#   4450 N·s/m at 0.3 m/s and 2.5 Hz).
# The baseline is the passive car at 3000 N·s/m, the middle of the thesis'
# damper box, on each corner. The events are deterministic, so one profile
# gives their values exactly (no interval). docs/studies/events.md.
name: events_hardware
description: The events study's obstacles on stops, a unilateral enveloping tyre and an MR damper.
courses:
  speed_bump:
    - {event: bump, height_m: 0.08, length_m: 3.7, speed_kmh: 30, lead_in_s: 0.5, duration_s: 6}
  pothole:
    - {event: pothole, depth_m: 0.05, length_m: 0.6, edge: rounded, edge_length_m: 0.1, speed_kmh: 50, lead_in_s: 0.5, duration_s: 5}
  kerb_step:
    - {event: step, height_m: 0.1, ramp_m: 0.05, speed_kmh: 10, lead_in_s: 0.5, duration_s: 5}
  measured:
    - {event: measured, file: profiles/generated.csv, speed_kmh: 72, lead_in_s: 0.5, duration_s: 5}
sweep:
  mass_kg: [504.5]
  course: [speed_bump, pothole, kerb_step, measured]
  seed: [0]
  fields:
    controllers.corner:
      - null
      - stops: &stops
          travel_m: [-0.08, 0.10]
          bump: {form: polynomial, k1_n_per_m: 5.0e4, k3_n_per_m3: 5.0e8}
          rebound: {form: polynomial, k1_n_per_m: 2.0e5, k3_n_per_m3: 1.0e9}
          damping_ns_per_m: 500
        tyre: unilateral
        enveloping: &patch {contact: moving_average, length_m: 0.25}
      - stops: *stops
        tyre: unilateral
        enveloping: *patch
        mr: {force_scale: 0.65}
  names: [linear, hardware, mr]
outputs:
  rrd_seeds: [0]
targets: [controllers]
controllers:
  baseline: passive
  metrics: {settle_s: 0}
  laws:
    - {name: passive, law: passive, cs_ns_per_m: 3000}
    - {name: skyhook_continuous, law: skyhook_continuous, c_sky_ns_per_m: 4000}
    - {name: sh_add, law: sh_add, crossover_hz: 1.5}
acknowledge:
  - field: sweep.seed
    reason: the events are deterministic profiles, so one seed gives their values exactly; the tables carry no interval
