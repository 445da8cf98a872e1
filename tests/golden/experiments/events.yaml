# Golden: road events and shock metrics for several laws
# (experiments/events.yaml at smoke size; the shipped measured profile,
# outside this folder: run it with SUSPLAB_DATA_FILES=experiments, as the
# golden runner does).
name: g_events
ga:
  population: 24
  generations: 12
  hv_samples: 20000
grid:
  n: 25
objectives:
  nodes: 1000
courses:
  speed_bump:
    - {event: bump, height_m: 0.08, length_m: 3.7, speed_kmh: 30, lead_in_s: 0.5, duration_s: 4}
  pothole:
    - {event: pothole, depth_m: 0.05, length_m: 0.6, edge: rounded, edge_length_m: 0.1, speed_kmh: 50, lead_in_s: 0.5, duration_s: 3}
  kerb_step:
    - {event: step, height_m: 0.1, ramp_m: 0.05, speed_kmh: 10, lead_in_s: 0.5, duration_s: 3}
  chirp:
    - {event: chirp, amplitude_m: 0.01, f_start_hz: 0.5, f_end_hz: 20, sweep_s: 8, sweep: exponential, taper_s: 1, speed_kmh: 50, lead_in_s: 0.5, duration_s: 10}
  measured:
    - {event: measured, file: ../../../experiments/profiles/generated.csv, speed_kmh: 72, lead_in_s: 0.5, duration_s: 5}
  mixed:
    - {s0: 64.0e-6, speed_kmh: 30, duration_s: 5}
    - {event: bump, height_m: 0.08, length_m: 3.7, speed_kmh: 30, lead_in_s: 0.5, duration_s: 4}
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
    - {name: passive, law: passive, cs_ns_per_m: 3000}
    - {name: lookup_table, law: lookup_table}
    - {name: skyhook_continuous, law: skyhook_continuous, c_sky_ns_per_m: 4000}
    - {name: groundhook_on_off, law: groundhook_on_off}
    - {name: clipped_lqr, law: clipped_lqr, lqr: {q_accel: 1, q_tire: 1.0e5, q_stroke: 0, r: 1.0e-6}}
