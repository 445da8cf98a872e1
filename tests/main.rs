//! susplab's integration tests: one binary (one link of the engine), a module
//! per subject, each test in its own scratch directory, driving the real
//! `susplab` executable where the behaviour is the command line's.

mod architecture;
mod build_info;
mod cli;
mod controllers;
mod golden;
mod input;
mod lake;
mod report;
mod slurm;
mod slurm_fake;
mod studies;
mod support;
mod thesis;
mod vehicles;
mod viewer;
