//! Tests of the run loop and integrators on simple force models with closed
//! forms, of turbulence statistics and of ensembles.

mod ensemble;
mod fixtures;
mod integrators;
mod run_loop;
mod turbulence;
