# Road events and the shock metrics of ISO 2631-1: the thesis car at
# 504.5 kg, the passive baseline, the lookup table and every law of
# experiments/controllers.yaml, over discrete events instead of random road:
# a speed bump at 30 km/h, a pothole at 50 km/h, a kerb step at 10 km/h, a
# chirp from 0.5 to 20 Hz, a profile "measured" on a generated ISO 8608
# class C road (experiments/profiles/generated.csv, `make events-profile`)
# and a random road with a bump in it. Events are deterministic, so one
# road seed suffices except on the mixed course (no interval from one seed).
# The GA, grid and selection run for the lookup table's designs and
# thresholds. Time histories of every law on every course: seed 0, .rrd.
name: events
description: Speed bump, pothole, kerb step, chirp and a measured profile; VDV, MTVV, peaks, tyre load and settling per controller.
ga:
  population: 100
  generations: 100
  seed: 1
grid:
  n: 200
courses:
  speed_bump:
    - {event: bump, height_m: 0.08, length_m: 3.7, speed_kmh: 30, lead_in_s: 0.5, duration_s: 6}
  pothole:
    - {event: pothole, depth_m: 0.05, length_m: 0.6, edge: rounded, edge_length_m: 0.1, speed_kmh: 50, lead_in_s: 0.5, duration_s: 5}
  kerb_step:
    - {event: step, height_m: 0.1, ramp_m: 0.05, speed_kmh: 10, lead_in_s: 0.5, duration_s: 5}
  chirp:
    - {event: chirp, amplitude_m: 0.01, f_start_hz: 0.5, f_end_hz: 20, sweep_s: 40, sweep: exponential, taper_s: 1, speed_kmh: 50, lead_in_s: 0.5, duration_s: 45}
  measured:
    - {event: measured, file: profiles/generated.csv, speed_kmh: 72, lead_in_s: 0.5, duration_s: 5}
  mixed:
    - {s0: 64.0e-6, speed_kmh: 30, duration_s: 10}
    - {event: bump, height_m: 0.08, length_m: 3.7, speed_kmh: 30, lead_in_s: 0.5, duration_s: 6}
sweep:
  mass_kg: [504.5]
  course: [speed_bump, pothole, kerb_step, chirp, measured, mixed]
  seed: [0]
outputs:
  rrd_seeds: [0]
targets: [controllers]
controllers:
  baseline: passive
  laws:
    - {name: passive_soft, law: passive, cs_ns_per_m: 1500}
    - {name: passive, law: passive, cs_ns_per_m: 3000}
    - {name: passive_hard, law: passive, cs_ns_per_m: 4500}
    - {name: lookup_table, law: lookup_table}
    - {name: lookup_skyhook, law: lookup_skyhook, c_sky_ns_per_m: 4000}
    - {name: skyhook_on_off, law: skyhook_on_off}
    - {name: skyhook_continuous, law: skyhook_continuous, c_sky_ns_per_m: 4000}
    - {name: groundhook_on_off, law: groundhook_on_off}
    - {name: hybrid, law: hybrid, gain_ns_per_m: 4000, alpha: 0.5}
    - {name: add, law: add}
    - {name: sh_add, law: sh_add, crossover_hz: 1.5}
    - {name: clipped_lqr, law: clipped_lqr, lqr: {q_accel: 1, q_tire: 1.0e5, q_stroke: 0, r: 1.0e-6}}
    - {name: wide_lookup_skyhook, law: lookup_skyhook, c_sky_ns_per_m: 4000, damper_ns_per_m: [300, 4500]}
    - {name: wide_skyhook_on_off, law: skyhook_on_off, damper_ns_per_m: [300, 4500]}
    - {name: wide_skyhook_continuous, law: skyhook_continuous, c_sky_ns_per_m: 4000, damper_ns_per_m: [300, 4500]}
    - {name: wide_groundhook_on_off, law: groundhook_on_off, damper_ns_per_m: [300, 4500]}
    - {name: wide_hybrid, law: hybrid, gain_ns_per_m: 4000, alpha: 0.5, damper_ns_per_m: [300, 4500]}
    - {name: wide_add, law: add, damper_ns_per_m: [300, 4500]}
    - {name: wide_sh_add, law: sh_add, crossover_hz: 1.5, damper_ns_per_m: [300, 4500]}
    - {name: wide_clipped_lqr, law: clipped_lqr, lqr: {q_accel: 1, q_tire: 1.0e5, q_stroke: 0, r: 1.0e-6}, damper_ns_per_m: [300, 4500]}
acknowledge:
  - field: thresholds.speed_kmh
    reason: the lookup table is the thesis controller as the thesis tuned it (thresholds derived at 100 km/h on random road); here it drives events at 10-72 km/h, off the speed its thresholds were derived for, so its rows compare the thesis controller as built, not one tuned per event
  - field: sweep.seed
    reason: the events are deterministic profiles, so one seed gives their values exactly; only the mixed course has a random part, and its rows carry no interval
