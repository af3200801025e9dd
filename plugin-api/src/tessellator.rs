//! The Tessellator interface: turn a scene's fills and strokes into triangles.
//!
//! One call per scene (calls across the ABI are coarse, never per path).

use abi_stable::{
    sabi_trait,
    std_types::{RBox, RResult, RSlice, RString, RVec},
    StableAbi,
};
use serde::{Deserialize, Serialize};

use crate::{
    guard::{self, Poison},
    Counter, KnobSetting, KnobSpec, PluginError, Point, Scene,
};

/// Static description of a tessellator.
#[repr(C)]
#[derive(StableAbi, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TessellatorInfo {
    /// Short unique name (`lyon`, `libtess2`).
    pub name: RString,
    /// Version of the library it wraps.
    pub version: RString,
    /// Whether it tessellates fills.
    pub fill: bool,
    /// Whether it tessellates strokes.
    pub stroke: bool,
    /// Its knobs (`tolerance`, ...).
    pub knobs: RVec<KnobSpec>,
}

/// The triangles of one fill or stroke command.
#[repr(C)]
#[derive(StableAbi, Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Mesh {
    /// Index of the command in [`Scene::commands`].
    pub command: u32,
    /// Vertices in path space (before the command's transform).
    pub vertices: RVec<Point>,
    /// Triangle list: three indices into `vertices` per triangle.
    pub indices: RVec<u32>,
}

/// The output of tessellating a scene.
#[repr(C)]
#[derive(StableAbi, Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Tessellation {
    /// One mesh per fill or stroke command the tessellator handled, in command order.
    pub meshes: RVec<Mesh>,
    /// Counters (`vertices`, `triangles`, `skipped_strokes`, ...).
    pub counters: RVec<Counter>,
}

/// A tessellator instance, as seen through the ABI.
#[sabi_trait]
pub trait Tessellator {
    /// Static description.
    fn info(&self) -> RResult<TessellatorInfo, PluginError>;
    /// Tessellates every fill (and stroke, where supported) of `scene`.
    #[sabi(last_prefix_field)]
    fn tessellate(
        &mut self,
        scene: &Scene,
        knobs: RSlice<'_, KnobSetting>,
    ) -> RResult<Tessellation, PluginError>;
}

/// A boxed tessellator trait object.
pub type TessellatorBox = Tessellator_TO<'static, RBox<()>>;

/// The tessellator interface in plain Rust, for plugin authors.
pub trait TessellatorPlugin: 'static {
    /// Static description.
    fn info(&self) -> TessellatorInfo;
    /// Tessellates a scene.
    fn tessellate(
        &mut self,
        scene: &Scene,
        knobs: &[KnobSetting],
    ) -> Result<Tessellation, PluginError>;
}

/// Adapts a [`TessellatorPlugin`] to the ABI, catching every panic.
pub struct GuardedTessellator<T> {
    inner: T,
    poison: Poison,
}

impl<T: TessellatorPlugin> GuardedTessellator<T> {
    /// Wraps `inner` into the boxed trait object a factory returns.
    pub fn boxed(inner: T) -> TessellatorBox {
        Tessellator_TO::from_value(
            GuardedTessellator {
                inner,
                poison: Poison::default(),
            },
            abi_stable::sabi_trait::TD_Opaque,
        )
    }
}

impl<T: TessellatorPlugin> Tessellator for GuardedTessellator<T> {
    fn info(&self) -> RResult<TessellatorInfo, PluginError> {
        guard::construct(|| Ok(self.inner.info()))
    }

    fn tessellate(
        &mut self,
        scene: &Scene,
        knobs: RSlice<'_, KnobSetting>,
    ) -> RResult<Tessellation, PluginError> {
        let inner = &mut self.inner;
        guard::call(&mut self.poison, || {
            inner.tessellate(scene, knobs.as_slice())
        })
    }
}
