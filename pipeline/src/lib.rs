//! # susplab: the engine
//!
//! Experiment files, the stage DAG, the content-addressed Parquet lake,
//! rerun recordings, progress and the command line. The engine knows the
//! list of stages it wires up and nothing of their maths, which lives in the
//! `stages` crate.

pub mod claims;
pub mod cli;
pub mod compare;
pub mod dag;
pub mod exec;
pub mod experiment;
pub mod fields;
pub mod figures;
pub mod fingerprint;
pub mod fsutil;
pub mod lake;
pub mod montecarlo;
pub mod mr_loops;
pub mod nodes;
pub mod planview;
pub mod plot;
pub mod progress;
pub mod published;
pub mod recording;
pub mod reference;
pub mod slurm;
pub mod stage;
pub mod table;
pub mod yamlpath;
