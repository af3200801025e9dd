//! End-to-end tests: build the workspace's plugins, drive the `host` binary, read its files.

mod support;

mod accuracy;
mod check;
mod compare;
mod conformance;
mod cplugin;
mod effects;
mod faults;
mod gpu;
mod layout;
mod list;
mod monitors;
mod nvtx;
mod overhead;
mod partition;
mod pathfinder;
mod report;
mod run;
mod sampling;
mod sandbox;
mod scripting;
mod stability;
mod system;
mod tessellation;
mod vello;
