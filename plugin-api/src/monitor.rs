//! The Monitor interface: named numeric samples taken while a benchmark runs.

use abi_stable::{
    sabi_trait,
    std_types::{RBox, RResult, RString, RVec},
    StableAbi,
};
use serde::{Deserialize, Serialize};

use crate::{
    guard::{self, Poison},
    PluginError,
};

/// Static description of a monitor.
#[repr(C)]
#[derive(StableAbi, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MonitorInfo {
    /// Short unique name (`pressure`, `loadavg`).
    pub name: RString,
    /// Version.
    pub version: RString,
    /// The channels each poll reports, with units in the name (`cpu_some_avg10_pct`).
    pub channels: RVec<RString>,
    /// Suggested sampling frequency in Hz.
    pub default_hz: f64,
}

/// One sample of one channel.
#[repr(C)]
#[derive(StableAbi, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Channel name, one of [`MonitorInfo::channels`].
    pub channel: RString,
    /// Value.
    pub value: f64,
}

/// A monitor instance, as seen through the ABI.
#[sabi_trait]
pub trait Monitor {
    /// Static description.
    fn info(&self) -> RResult<MonitorInfo, PluginError>;
    /// Takes one sample of every channel. Must return quickly (well under a millisecond).
    #[sabi(last_prefix_field)]
    fn poll(&mut self) -> RResult<RVec<Sample>, PluginError>;
}

/// A boxed monitor trait object.
pub type MonitorBox = Monitor_TO<'static, RBox<()>>;

/// The monitor interface in plain Rust, for plugin authors.
pub trait MonitorPlugin: 'static {
    /// Static description.
    fn info(&self) -> MonitorInfo;
    /// Takes one sample of every channel.
    fn poll(&mut self) -> Result<Vec<Sample>, PluginError>;
}

/// Adapts a [`MonitorPlugin`] to the ABI, catching every panic.
pub struct GuardedMonitor<T> {
    inner: T,
    poison: Poison,
}

impl<T: MonitorPlugin> GuardedMonitor<T> {
    /// Wraps `inner` into the boxed trait object a factory returns.
    pub fn boxed(inner: T) -> MonitorBox {
        Monitor_TO::from_value(
            GuardedMonitor {
                inner,
                poison: Poison::default(),
            },
            abi_stable::sabi_trait::TD_Opaque,
        )
    }
}

impl<T: MonitorPlugin> Monitor for GuardedMonitor<T> {
    fn info(&self) -> RResult<MonitorInfo, PluginError> {
        guard::construct(|| Ok(self.inner.info()))
    }

    fn poll(&mut self) -> RResult<RVec<Sample>, PluginError> {
        let inner = &mut self.inner;
        guard::call(&mut self.poison, || inner.poll().map(RVec::from))
    }
}
