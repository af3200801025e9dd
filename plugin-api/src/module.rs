//! The root module every Rust plugin exports, and the macro that exports it.

use abi_stable::{
    declare_root_module_statics, library::RootModule, package_version_strings,
    sabi_types::VersionStrings, std_types::RResult, StableAbi,
};

use crate::{MonitorBox, PluginError, RendererBox, TessellatorBox};

/// Factory of a renderer instance.
pub type NewRenderer = extern "C" fn() -> RResult<RendererBox, PluginError>;
/// Factory of a tessellator instance.
pub type NewTessellator = extern "C" fn() -> RResult<TessellatorBox, PluginError>;
/// Factory of a monitor instance.
pub type NewMonitor = extern "C" fn() -> RResult<MonitorBox, PluginError>;

/// The root module: optional factories, one per role the plugin plays.
///
/// Fields may be added after `new_monitor` in later minor versions; older plugins then read
/// as `None` for them.
#[repr(C)]
#[derive(StableAbi)]
#[sabi(kind(Prefix(prefix_ref = PluginModuleRef)))]
#[sabi(missing_field(default))]
pub struct PluginModule {
    /// Creates a renderer, if the plugin is one.
    pub new_renderer: Option<extern "C" fn() -> RResult<RendererBox, PluginError>>,
    /// Creates a tessellator, if the plugin is one.
    pub new_tessellator: Option<extern "C" fn() -> RResult<TessellatorBox, PluginError>>,
    /// Creates a monitor, if the plugin is one.
    #[sabi(last_prefix_field)]
    pub new_monitor: Option<extern "C" fn() -> RResult<MonitorBox, PluginError>>,
}

impl RootModule for PluginModuleRef {
    declare_root_module_statics! {PluginModuleRef}
    const BASE_NAME: &'static str = "vgpu_plugin";
    const NAME: &'static str = "vgpu_plugin";
    const VERSION_STRINGS: VersionStrings = package_version_strings!();
}

/// The ABI version: this crate's version. Plugins built against another minor version (or
/// major, from 1.0) are refused at load time.
pub const ABI_VERSION: &str = env!("CARGO_PKG_VERSION");

/// Exports a plugin's root module. Each role takes an expression building the instance;
/// panics in it and in every later call are caught at the boundary.
///
/// ```text
/// vgpu_plugin_api::export_plugin! {
///     renderer: MyRenderer::default(),
/// }
/// ```
///
/// The plugin crate must depend on `abi_stable` (the export attribute names it).
#[macro_export]
macro_rules! export_plugin {
    (
        $(renderer: $renderer:expr,)?
        $(tessellator: $tessellator:expr,)?
        $(monitor: $monitor:expr,)?
    ) => {
        #[doc(hidden)]
        pub mod __vgpu_plugin_root {
        #[allow(unused_imports)]
        use super::*;
        #[::abi_stable::export_root_module]
        pub fn vgpu_plugin_root_module() -> $crate::PluginModuleRef {
            use ::abi_stable::prefix_type::PrefixTypeTrait;
            #[allow(unused_mut)]
            let mut module = $crate::PluginModule {
                new_renderer: None,
                new_tessellator: None,
                new_monitor: None,
            };
            $(
                extern "C" fn new_renderer()
                    -> ::abi_stable::std_types::RResult<$crate::RendererBox, $crate::PluginError>
                {
                    $crate::guard::construct(|| Ok($crate::GuardedRenderer::boxed($renderer)))
                }
                module.new_renderer = Some(new_renderer);
            )?
            $(
                extern "C" fn new_tessellator()
                    -> ::abi_stable::std_types::RResult<$crate::TessellatorBox, $crate::PluginError>
                {
                    $crate::guard::construct(|| Ok($crate::GuardedTessellator::boxed($tessellator)))
                }
                module.new_tessellator = Some(new_tessellator);
            )?
            $(
                extern "C" fn new_monitor()
                    -> ::abi_stable::std_types::RResult<$crate::MonitorBox, $crate::PluginError>
                {
                    $crate::guard::construct(|| Ok($crate::GuardedMonitor::boxed($monitor)))
                }
                module.new_monitor = Some(new_monitor);
            )?
            module.leak_into_prefix()
        }
        }
    };
}
