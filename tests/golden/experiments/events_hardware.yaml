# Golden: the events on real hardware (experiments/events_hardware.yaml
# without its measured profile): the pothole and the kerb step on the
# thesis' linear corner, on stops with a unilateral tyre enveloping the
# obstacles, and with the MR damper; the passive car and two laws.
name: g_events_hardware
courses:
  speed_bump:
    - {event: bump, height_m: 0.08, length_m: 3.7, speed_kmh: 30, lead_in_s: 0.5, duration_s: 6}
  pothole:
    - {event: pothole, depth_m: 0.05, length_m: 0.6, edge: rounded, edge_length_m: 0.1, speed_kmh: 50, lead_in_s: 0.5, duration_s: 5}
  kerb_step:
    - {event: step, height_m: 0.1, ramp_m: 0.05, speed_kmh: 10, lead_in_s: 0.5, duration_s: 5}
sweep:
  mass_kg: [504.5]
  course: [pothole, kerb_step]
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
