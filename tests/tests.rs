//! Integration tests, one binary: physics against the literature and against an independent
//! discretisation, and the command line end to end.

mod bending;
mod bridge;
mod charts;
mod cli;
mod cli_frf;
mod cli_identify;
mod cli_identify_mr;
mod cli_run;
mod cli_spec;
mod cli_sweep;
mod common;
mod devices;
mod forced;
mod fuzz;
mod galerkin;
mod gpu;
mod gpu_functions;
mod hardening;
mod hardening_outputs;
mod limits;
mod list_run;
mod list_simulate;
mod literature;
mod mr;
mod one_result;
mod optimize;
mod reproduce;
mod simulate;
mod simulate_cli;
mod spec;
mod sweep;
