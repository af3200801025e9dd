//! A scene serialized without its SVG source, for a worker that does not need it.
//!
//! A tessellator works from the display list alone, and the scaling suite's scenes carry
//! megabytes of SVG each: writing and reading that once per scene and job cost the host seconds
//! a run. [`Scene::without_svg`] serializes exactly as the scene would with an empty
//! [`Scene::svg`], without copying the scene first.

use serde::ser::{Serialize, SerializeStruct, Serializer};

use crate::Scene;

/// A borrowed scene that serializes with an empty `svg` (see [`Scene::without_svg`]).
pub struct SceneWithoutSvg<'a>(&'a Scene);

impl Scene {
    /// This scene for serialization with an empty [`Scene::svg`]: the same bytes as the scene
    /// with its `svg` cleared (serde and bincode alike), without a copy.
    pub fn without_svg(&self) -> SceneWithoutSvg<'_> {
        SceneWithoutSvg(self)
    }
}

impl Serialize for SceneWithoutSvg<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        // Every field by name: a field added to `Scene` fails to compile here until it is
        // written below, in declaration order (the unit test checks the order).
        let Scene {
            width,
            height,
            paths,
            commands,
            clips,
            masks,
            patterns,
            filters,
            features,
            svg: _,
            file_name,
            base_dir,
            resource_roots,
        } = self.0;
        let mut st = s.serialize_struct("Scene", 13)?;
        st.serialize_field("width", width)?;
        st.serialize_field("height", height)?;
        st.serialize_field("paths", paths)?;
        st.serialize_field("commands", commands)?;
        st.serialize_field("clips", clips)?;
        st.serialize_field("masks", masks)?;
        st.serialize_field("patterns", patterns)?;
        st.serialize_field("filters", filters)?;
        st.serialize_field("features", features)?;
        st.serialize_field("svg", &EmptyBytes)?;
        st.serialize_field("file_name", file_name)?;
        st.serialize_field("base_dir", base_dir)?;
        st.serialize_field("resource_roots", resource_roots)?;
        st.end()
    }
}

/// No bytes, written as `svg_bytes` writes an empty source.
struct EmptyBytes;

impl Serialize for EmptyBytes {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_bytes(&[])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use abi_stable::std_types::{RString, RVec};

    #[test]
    fn a_scene_without_svg_serializes_as_the_scene_with_its_svg_cleared() {
        let mut scene = Scene {
            width: 10.0,
            height: 20.0,
            paths: RVec::new(),
            commands: RVec::new(),
            clips: RVec::new(),
            masks: RVec::new(),
            patterns: RVec::new(),
            filters: RVec::new(),
            features: Default::default(),
            svg: b"<svg/>".to_vec().into(),
            file_name: RString::from("a.svg"),
            base_dir: RString::from("/tmp"),
            resource_roots: vec![RString::from("/tmp")].into(),
        };
        let view_bin = bincode::serialize(&scene.without_svg()).unwrap();
        scene.svg = RVec::new();
        // bincode writes fields in order without names: equal bytes mean the same order.
        assert_eq!(view_bin, bincode::serialize(&scene).unwrap(), "same bytes");
        let back: Scene = bincode::deserialize(&view_bin).unwrap();
        assert_eq!(back, scene);
    }
}
