//! Control laws for the semi-active quarter car, one file each, behind one
//! interface ([`Law`]) so the lookup table and the fast laws run on the
//! same simulator loop ([`crate::closed_loop`]).
//!
//! Notation (all laws): `ż_s` body velocity, `ż_us` wheel velocity,
//! `ż_def = ż_s - ż_us` stroke rate, `z̈_s` body acceleration, `z_def`
//! stroke \[m, m/s, m/s²\]. The damper force is `F = c·ż_def` with
//! `c ∈ [c_min, c_max]` ([`DamperRange`]); a law that wants a force the
//! damper cannot dissipate (`F·ż_def <= 0`) gets `c_min`.
//!
//! | law | file | command |
//! |-----|------|---------|
//! | passive (fixed design) | [`passive`] | design |
//! | lookup table (thesis App. C) | [`lookup_table`] | design |
//! | skyhook on-off | [`skyhook_on_off`] | design (soft / hard) |
//! | skyhook continuous | [`skyhook_continuous`] | coefficient |
//! | groundhook on-off | [`groundhook_on_off`] | design (soft / hard) |
//! | hybrid skyhook–groundhook | [`hybrid`] | coefficient |
//! | ADD | [`add`] | design (soft / hard) |
//! | mixed SH-ADD | [`sh_add`] | design (soft / hard) |
//! | clipped LQR | [`clipped_lqr`] | coefficient |
//! | lookup table + skyhook | [`lookup_skyhook`] | coefficient on a table spring |
//!
//! On-off laws command one of two designs, `(ks, c_min)` and `(ks, c_max)`,
//! each discretised exactly ([`on_off_designs`]); continuous laws command a
//! coefficient on the design `(ks, c_min)` (the force-input path of
//! [`crate::plant`]).
//!
//! A new law is one new file here: a type implementing [`Law`] with a
//! validating constructor, plus its line in the table above and in
//! [`AnyLaw`].
//!
//! **Dispatch.** [`AnyLaw`] holds any of the laws (the experiment runner's
//! choice at run time). [`AnyLaw::visit`] matches once and hands the
//! concrete law to a [`LawVisitor`]; [`crate::closed_loop::run_any`] runs
//! the loop compiled for that law this way, whose step is then fully inlined with the
//! readings in registers. `AnyLaw` also implements [`Law`] (a `match` per
//! step), and any law runs through `&mut dyn Law`; both pass the readings
//! and the command through memory on the loop's critical path, which
//! costs up to twice the step time of a continuous law (see
//! `benches/laws.rs`).

pub mod add;
pub mod clipped_lqr;
pub mod groundhook_on_off;
pub mod hybrid;
pub mod lookup_skyhook;
pub mod lookup_table;
pub mod passive;
pub mod sh_add;
pub mod skyhook_continuous;
pub mod skyhook_on_off;
pub mod spec;

#[cfg(test)]
mod reference_case;
#[cfg(test)]
pub mod testkit;

pub use add::Add;
pub use clipped_lqr::{ClippedLqr, LqrWeights};
pub use groundhook_on_off::GroundhookOnOff;
pub use hybrid::Hybrid;
pub use lookup_skyhook::LookupSkyhook;
pub use lookup_table::LookupTableLaw;
pub use passive::Passive;
pub use sh_add::ShAdd;
pub use skyhook_continuous::SkyhookContinuous;
pub use skyhook_on_off::SkyhookOnOff;
pub use spec::{LawSpec, LookupParts};

use crate::error::{ModelError, non_negative, positive};
pub use crate::hardware::Measured;
use crate::plant::Command;
use crate::vehicle::Suspension;
use serde::{Deserialize, Serialize};

/// A controller of the quarter car: it names the designs it may command by
/// index, and at every control sample turns the latest sensor readings
/// into a [`Command`]. A law value serves one run (it may hold state, e.g.
/// the lookup table's window).
pub trait Law {
    /// The table of designs the law's commands refer to by index; the plant
    /// discretises each exactly once.
    fn designs(&self) -> Vec<Suspension>;
    /// Prepares a run with control period `period` \[s\] and returns the
    /// command in force before the first sample (the car starts in its
    /// stationary response to it).
    fn start(&mut self, period: f64) -> Result<Command, ModelError>;
    /// The command for the control period that starts at control sample
    /// `tick` (0, 1, ...), from the readings `m` taken there.
    fn command(&mut self, tick: usize, m: &Measured) -> Command;
    /// Whether the law commands [`Command::Spring`] (a stiffness between
    /// its designs'): the loop then refuses a plant that does not
    /// [`crate::plant::QuarterPlant::holds_any_stiffness`] and a lagging
    /// damper, before the first step.
    fn commands_spring(&self) -> bool {
        false
    }
}

/// A computation generic over the law, for [`AnyLaw::visit`]: a closure
/// cannot be generic, a trait method can.
pub trait LawVisitor {
    /// What the computation returns.
    type Output;
    /// Runs it with the concrete law.
    fn visit<L: Law>(self, law: &mut L) -> Self::Output;
}

/// Declares [`AnyLaw`] with one variant per law, its [`Law`] forwarding
/// and a `From` conversion from each law.
macro_rules! any_law {
    ($($(#[$doc:meta])* $variant:ident($ty:ty)),* $(,)?) => {
        /// Any of the laws of this module, dispatched by `match` (module
        /// doc).
        #[derive(Debug, Clone)]
        pub enum AnyLaw {
            $($(#[$doc])* $variant($ty)),*
        }

        impl Law for AnyLaw {
            fn designs(&self) -> Vec<Suspension> {
                match self {
                    $(AnyLaw::$variant(l) => l.designs()),*
                }
            }
            fn start(&mut self, period: f64) -> Result<Command, ModelError> {
                match self {
                    $(AnyLaw::$variant(l) => l.start(period)),*
                }
            }
            #[inline(always)]
            fn command(&mut self, tick: usize, m: &Measured) -> Command {
                match self {
                    $(AnyLaw::$variant(l) => l.command(tick, m)),*
                }
            }
            fn commands_spring(&self) -> bool {
                match self {
                    $(AnyLaw::$variant(l) => l.commands_spring()),*
                }
            }
        }

        impl AnyLaw {
            /// Calls `f` with the law held, dispatched once: what `f` runs
            /// is compiled for each law, its step fully inlined
            /// ([`crate::closed_loop::run_any`] runs the loop this way).
            pub fn visit<F: LawVisitor>(&mut self, f: F) -> F::Output {
                match self {
                    $(AnyLaw::$variant(l) => f.visit(l)),*
                }
            }
        }

        $(impl From<$ty> for AnyLaw {
            fn from(l: $ty) -> Self {
                AnyLaw::$variant(l)
            }
        })*
    };
}

any_law! {
    /// [`passive`].
    Passive(Passive),
    /// [`lookup_table`].
    LookupTable(LookupTableLaw),
    /// [`skyhook_on_off`].
    SkyhookOnOff(SkyhookOnOff),
    /// [`skyhook_continuous`].
    SkyhookContinuous(SkyhookContinuous),
    /// [`groundhook_on_off`].
    GroundhookOnOff(GroundhookOnOff),
    /// [`hybrid`].
    Hybrid(Hybrid),
    /// [`add`].
    Add(Add),
    /// [`sh_add`].
    ShAdd(ShAdd),
    /// [`clipped_lqr`].
    ClippedLqr(ClippedLqr),
    /// [`lookup_skyhook`].
    LookupSkyhook(LookupSkyhook),
}

impl AnyLaw {
    /// The law's name, as the experiment file and the tables write it.
    pub fn name(&self) -> &'static str {
        match self {
            AnyLaw::Passive(_) => "passive",
            AnyLaw::LookupTable(_) => "lookup_table",
            AnyLaw::SkyhookOnOff(_) => "skyhook_on_off",
            AnyLaw::SkyhookContinuous(_) => "skyhook_continuous",
            AnyLaw::GroundhookOnOff(_) => "groundhook_on_off",
            AnyLaw::Hybrid(_) => "hybrid",
            AnyLaw::Add(_) => "add",
            AnyLaw::ShAdd(_) => "sh_add",
            AnyLaw::ClippedLqr(_) => "clipped_lqr",
            AnyLaw::LookupSkyhook(_) => "lookup_skyhook",
        }
    }
}

/// The damper's coefficient range `[c_min, c_max]` \[N·s/m\].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DamperRange {
    c_min: f64,
    c_max: f64,
}

impl DamperRange {
    /// Validates `0 <= c_min < c_max`, both finite.
    pub fn new(c_min: f64, c_max: f64) -> Result<Self, ModelError> {
        non_negative("damper minimum coefficient", "c_min", c_min, "N·s/m")?;
        positive("damper maximum coefficient", "c_max", c_max, "N·s/m")?;
        if c_max <= c_min {
            return Err(ModelError {
                quantity: "damper maximum coefficient",
                symbol: "c_max",
                value: c_max,
                unit: "N·s/m",
                allowed: format!("greater than c_min = {c_min} N·s/m"),
            });
        }
        Ok(Self { c_min, c_max })
    }
    /// Lower bound \[N·s/m\].
    pub fn c_min(&self) -> f64 {
        self.c_min
    }
    /// Upper bound \[N·s/m\].
    pub fn c_max(&self) -> f64 {
        self.c_max
    }
    /// `clip(c) = min(max(c, c_min), c_max)`; NaN gives `c_min`.
    #[inline(always)]
    pub fn clip(&self, c: f64) -> f64 {
        at_most(at_least(c, self.c_min), self.c_max)
    }
    /// The coefficient that realises a desired force `f` \[N\] where the
    /// damper can dissipate it: `clip(f / ż_def)` if `f·ż_def > 0`, else
    /// `c_min`. Computed as `clip(f / ż_def)` alone, without a branch: a
    /// non-dissipative force gives a ratio `<= 0` (or NaN for `0/0`) that
    /// the clip sends to `c_min`. At `ż_def = 0` exactly, `±f/0 = ±∞` may
    /// give `c_max`; there every coefficient gives the same (zero) force.
    #[inline(always)]
    pub fn realise(&self, f: f64, stroke_vel: f64) -> f64 {
        self.clip(f / stroke_vel)
    }
}

/// `max(x, lo)`, `lo` for a NaN `x`. Written as a comparison so it maps
/// to one machine instruction (`f64::max` handles NaN in either operand
/// and costs three): the laws sit on the simulator's critical path.
#[inline(always)]
pub fn at_least(x: f64, lo: f64) -> f64 {
    if x > lo { x } else { lo }
}

/// `min(x, hi)`, `hi` for a NaN `x` (see [`at_least`]).
#[inline(always)]
pub fn at_most(x: f64, hi: f64) -> f64 {
    if x < hi { x } else { hi }
}

/// Index of the soft design `(ks, c_min)` in [`on_off_designs`].
pub const SOFT: usize = 0;
/// Index of the hard design `(ks, c_max)` in [`on_off_designs`].
pub const HARD: usize = 1;

/// The two designs of an on-off law on spring `ks` \[N/m\]: `[(ks, c_min),
/// (ks, c_max)]`.
pub fn on_off_designs(ks: f64, range: &DamperRange) -> Result<[Suspension; 2], ModelError> {
    Ok([
        Suspension::new(ks, range.c_min)?,
        Suspension::new(ks, range.c_max)?,
    ])
}

/// The command of an on-off law: the hard design when `hard`, else the
/// soft one.
#[inline(always)]
pub fn on_off(hard: bool) -> Command {
    Command::Design(if hard { HARD } else { SOFT })
}

/// Validates a fixed spring `ks` \[N/m\] (> 0).
pub fn spring(ks: f64) -> Result<f64, ModelError> {
    positive("suspension stiffness", "ks", ks, "N/m")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn range_validates_and_clips() {
        let r = DamperRange::new(300.0, 3000.0).unwrap();
        assert_eq!(r.clip(100.0), 300.0);
        assert_eq!(r.clip(5000.0), 3000.0);
        assert_eq!(r.clip(1000.0), 1000.0);
        assert_eq!(r.realise(-10.0, 0.1), 300.0);
        assert_eq!(r.realise(10.0, -0.1), 300.0);
        assert_eq!(r.realise(-100.0, -0.1), 1000.0);
        assert_eq!(r.realise(100.0, 0.1), 1000.0);
        assert_eq!(r.realise(0.0, 0.0), 300.0);
        assert_eq!(r.realise(0.0, 0.1), 300.0);
        let e = DamperRange::new(3000.0, 3000.0).unwrap_err();
        assert_eq!(e.symbol, "c_max");
        assert!(e.to_string().contains("greater than c_min = 3000"), "{e}");
        assert_eq!(DamperRange::new(-1.0, 3000.0).unwrap_err().symbol, "c_min");
        assert!(DamperRange::new(0.0, f64::INFINITY).is_err());
        assert_eq!(r.clip(f64::NAN), 300.0);
        assert_eq!(at_least(f64::NAN, 0.0), 0.0);
        assert_eq!(at_most(f64::NAN, 1.0), 1.0);
    }
}
