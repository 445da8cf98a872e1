//! Every law, built: the test fixture shared by the checks that must cover
//! each law of [`AnyLaw`] ([`crate::invariant_points`], the pneumatic
//! plant's tests). A law added to [`LawSpec`] or [`AnyLaw`] does not
//! compile here until it is given its parameters and a place in the chain,
//! and [`ANY_LAWS`] counts it.

use super::{AnyLaw, LawSpec, LookupParts, LqrWeights};
use crate::controller::{LookupSettings, Thresholds};
use crate::estimators::testkit;
use crate::road::Band;
use crate::thresholds::{Placement, derive};
use crate::vehicle::Vehicle;

/// The number of laws of [`AnyLaw`] (the arms of [`any_name`]): a law
/// added there must be linked into [`after`] and counted here.
pub(crate) const ANY_LAWS: usize = 10;

/// The lookup laws' inputs: Table 3-6's designs and the thresholds the
/// thesis pipeline derives for them on `v` (class bounds, 100 km/h).
pub(crate) fn lookup_parts(v: &Vehicle) -> LookupParts {
    let designs = testkit::designs();
    let t = derive(
        v,
        &designs,
        Placement::ClassBound,
        100.0 / 3.6,
        Band::THESIS,
    );
    LookupParts {
        settings: LookupSettings::default(),
        thresholds: Thresholds::new(t).unwrap(),
        designs,
    }
}

/// Every law, as a chain: `after(None)` is the first law, `after(Some(l))`
/// the one after `l`, `None` after the last. The match is exhaustive, so a
/// law added to [`LawSpec`] does not compile here until it is given its
/// parameters and a place in the chain. Parameters are the controllers
/// experiment's (`experiments/controllers.yaml`): spring 26.4 kN/m, damper
/// `[c_min, c_max]`; the passive law sits at the range's middle (3000 N·s/m
/// on the thesis range, the thesis' passive car).
pub(crate) fn after(law: Option<&LawSpec>, damper: [f64; 2]) -> Option<LawSpec> {
    let ks = 26400.0;
    let Some(law) = law else {
        return Some(LawSpec::Passive {
            ks,
            cs: 0.5 * (damper[0] + damper[1]),
        });
    };
    Some(match law {
        LawSpec::Passive { .. } => LawSpec::LookupTable,
        LawSpec::LookupTable => LawSpec::LookupSkyhook {
            damper,
            c_sky: 4000.0,
        },
        LawSpec::LookupSkyhook { .. } => LawSpec::SkyhookOnOff { ks, damper },
        LawSpec::SkyhookOnOff { .. } => LawSpec::SkyhookContinuous {
            ks,
            damper,
            c_sky: 4000.0,
        },
        LawSpec::SkyhookContinuous { .. } => LawSpec::GroundhookOnOff { ks, damper },
        LawSpec::GroundhookOnOff { .. } => LawSpec::Hybrid {
            ks,
            damper,
            gain: 4000.0,
            alpha: 0.5,
        },
        LawSpec::Hybrid { .. } => LawSpec::Add { ks, damper },
        LawSpec::Add { .. } => LawSpec::ShAdd {
            ks,
            damper,
            crossover_hz: 1.5,
        },
        LawSpec::ShAdd { .. } => LawSpec::ClippedLqr {
            ks,
            damper,
            weights: LqrWeights::diagonal(1.0, 1e5, 0.0, 1e-6),
        },
        LawSpec::ClippedLqr { .. } => return None,
    })
}

/// The law's name from the built law itself (exhaustive over [`AnyLaw`],
/// so a law added there does not compile here either).
pub(crate) fn any_name(law: &AnyLaw) -> &'static str {
    law.name()
}

/// Every law of the chain on `damper`.
pub(crate) fn all_laws(damper: [f64; 2]) -> Vec<LawSpec> {
    std::iter::successors(after(None, damper), |l| after(Some(l), damper)).collect()
}

/// The thesis car, 504.5 / 45.45 kg, `kt` 170 kN/m: the closed-loop
/// equivalence tests' vehicle.
pub(crate) fn thesis_vehicle() -> Vehicle {
    Vehicle::new(504.5, 45.45, 170e3).unwrap()
}

/// Four designs and thresholds that take the lookup table through several
/// states: the closed-loop equivalence tests' table (the linear and the
/// pneumatic plant).
pub(crate) fn switching_designs() -> [crate::vehicle::Suspension; 4] {
    use crate::vehicle::Suspension;
    [
        Suspension::new(20000.0, 2000.0).unwrap(),
        Suspension::new(22000.0, 2500.0).unwrap(),
        Suspension::new(28000.0, 3300.0).unwrap(),
        Suspension::new(35200.0, 4500.0).unwrap(),
    ]
}

/// The thresholds of [`switching_designs`]'s table.
pub(crate) fn switching_thresholds() -> Thresholds {
    Thresholds::new([
        [20.0, 10.0, 5.0],
        [16.0, 8.0, 4.0],
        [15.0, 7.5, 3.75],
        [12.0, 6.0, 3.0],
    ])
    .unwrap()
}

/// Noisy and biased sensors with leaky-integrated velocities (0.2 Hz leak)
/// and the stroke rate low-passed at 100 Hz, fixed seed: the realistic
/// sensor set of the closed-loop tests.
pub(crate) fn realistic_sensors() -> crate::hardware::Sensors {
    use crate::hardware::{Channel, Sensors, VelocityEstimate};
    Sensors {
        body_accel: Channel {
            noise_rms: 0.02,
            bias: 0.01,
        },
        wheel_accel: Channel {
            noise_rms: 0.2,
            bias: 0.0,
        },
        stroke: Channel {
            noise_rms: 1e-5,
            bias: 0.0,
        },
        velocity: VelocityEstimate::Filtered {
            leak_hz: 0.2,
            stroke_rate_cutoff_hz: Some(100.0),
        },
        seed: 4,
    }
}

/// Realistic hardware: a 20 Hz damper, the law at 500 Hz and
/// [`realistic_sensors`].
pub(crate) fn realistic_hardware() -> crate::hardware::Hardware {
    use crate::hardware::{Damper, Hardware};
    Hardware {
        damper: Damper::from_bandwidth_hz(20.0).unwrap(),
        sensors: realistic_sensors(),
        control_rate_hz: Some(500.0),
    }
}
