//! The layout naga gives a WGSL struct, against its Rust mirror's: the
//! reflection tests of every uniform (`layout_of!` for the Rust side, as
//! encase lays out its [`crate::gpu::layout::ShaderType`], [`wgsl_layout`]
//! for the shader's, [`check_layout`] between). Members whose names start
//! with `_` are padding on either side (none is left in the uniforms).

use crate::wgpu::naga;

/// A struct's size and its members' byte offsets, in declaration order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StructLayout {
    pub size: u32,
    pub members: Vec<(String, u32)>,
}

/// The Rust side: `layout_of!(Type { field, … })` of a uniform deriving
/// [`crate::gpu::layout::ShaderType`], every field in declaration order:
/// the size and offsets encase writes it with (its own layout of WGSL's
/// rules, which the reflection test holds against naga's).
#[macro_export]
macro_rules! layout_of {
    ($ty:ty { $($field:ident),* $(,)? }) => {{
        use $crate::gpu::layout::ShaderType as _;
        let names = [$(stringify!($field)),*];
        // Each field must exist (a typo does not compile).
        let _ = |v: &$ty| { $(let _ = &v.$field;)* };
        $crate::gpu::reflect::StructLayout {
            size: <$ty>::min_size().get() as u32,
            members: names
                .iter()
                .enumerate()
                .map(|(i, n)| {
                    let offset = <$ty as $crate::gpu::reflect::Reflect>::offset(i);
                    (n.to_string(), offset as u32)
                })
                .collect(),
        }
    }};
}

/// A member's offset as encase lays the struct out (its metadata, pinned
/// to encase 0.13 by the workspace).
pub trait Reflect {
    fn offset(i: usize) -> u64;
}

impl<T, const N: usize> Reflect for T
where
    T: encase::ShaderType<ExtraMetadata = encase::private::StructMetadata<N>>,
{
    fn offset(i: usize) -> u64 {
        T::METADATA.offset(i)
    }
}

/// The layout of struct `name` in the WGSL `source`, as naga lays it out
/// for a uniform or storage buffer.
pub fn wgsl_layout(source: &str, name: &str) -> Result<StructLayout, String> {
    let module = naga::front::wgsl::parse_str(source).map_err(|e| e.emit_to_string(source))?;
    // Validated as the device will (the address spaces' layout rules too).
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::all(),
    )
    .validate(&module)
    .map_err(|e| e.emit_to_string(source))?;
    let ty = module
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some(name))
        .ok_or_else(|| format!("no struct `{name}` in the shader"))?;
    match &ty.1.inner {
        naga::TypeInner::Struct { members, span } => Ok(StructLayout {
            size: *span,
            members: members
                .iter()
                .map(|m| (m.name.clone().unwrap_or_default(), m.offset))
                .collect(),
        }),
        other => Err(format!("`{name}` is not a struct: {other:?}")),
    }
}

/// Every difference between the Rust layout `rust` and the WGSL layout
/// `wgsl` (size, a member missing on one side, an offset), padding left
/// out; empty where they agree.
pub fn layout_differences(rust: &StructLayout, wgsl: &StructLayout) -> Vec<String> {
    let real = |l: &StructLayout| -> Vec<(String, u32)> {
        l.members
            .iter()
            .filter(|(n, _)| !n.starts_with('_'))
            .cloned()
            .collect()
    };
    let (r, w) = (real(rust), real(wgsl));
    let mut out = Vec::new();
    if rust.size != wgsl.size {
        out.push(format!(
            "size: Rust {} bytes, WGSL {} bytes",
            rust.size, wgsl.size
        ));
    }
    for (name, offset) in &w {
        match r.iter().find(|(n, _)| n == name) {
            None => out.push(format!(
                "`{name}`: in the WGSL (offset {offset}), not in Rust"
            )),
            Some((_, o)) if o != offset => out.push(format!(
                "`{name}`: offset {o} in Rust, {offset} in the WGSL"
            )),
            Some(_) => {}
        }
    }
    for (name, offset) in &r {
        if !w.iter().any(|(n, _)| n == name) {
            out.push(format!(
                "`{name}`: in Rust (offset {offset}), not in the WGSL"
            ));
        }
    }
    out
}

/// Panics with every difference between `rust` and struct `wgsl_name` of
/// `source` (the reflection tests' assertion).
pub fn check_layout(rust: &StructLayout, source: &str, wgsl_name: &str) {
    let wgsl = wgsl_layout(source, wgsl_name).unwrap_or_else(|e| panic!("{wgsl_name}: {e}"));
    let diff = layout_differences(rust, &wgsl);
    assert!(
        diff.is_empty(),
        "WGSL `{wgsl_name}` and its Rust mirror differ:\n  {}",
        diff.join("\n  ")
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    const SHADER: &str =
        "struct S { a: vec4<f32>, b: f32, _pad0: f32, c: vec2<f32>, d: vec3<f32> }\n\
                          @group(0) @binding(0) var<uniform> s: S;\n";

    use crate::gpu::layout::{Vec2f, Vec4f};

    #[derive(crate::gpu::layout::ShaderType)]
    struct S {
        a: Vec4f,
        b: f32,
        _pad: f32,
        c: Vec2f,
        d: glam_free::Vec3f,
    }

    /// The members of `S` in another order (a mirror that drifted).
    #[derive(crate::gpu::layout::ShaderType)]
    struct Reordered {
        a: Vec4f,
        c: Vec2f,
        b: f32,
        d: glam_free::Vec3f,
    }

    mod glam_free {
        /// A vec3 for the test only (the uniforms use none).
        #[derive(Debug, Clone, Copy, Default)]
        pub struct Vec3f(pub [f32; 3]);
        impl AsRef<[f32; 3]> for Vec3f {
            fn as_ref(&self) -> &[f32; 3] {
                &self.0
            }
        }
        impl AsMut<[f32; 3]> for Vec3f {
            fn as_mut(&mut self) -> &mut [f32; 3] {
                &mut self.0
            }
        }
        impl From<[f32; 3]> for Vec3f {
            fn from(v: [f32; 3]) -> Self {
                Vec3f(v)
            }
        }
        encase::impl_vector!(3, Vec3f, f32; using AsRef AsMut From);
    }

    /// naga's offsets follow WGSL's alignment rules (vec3 aligned to 16,
    /// the struct rounded to its alignment).
    #[test]
    fn naga_lays_out_wgsl_alignment() {
        let l = wgsl_layout(SHADER, "S").unwrap();
        let offsets: Vec<u32> = l.members.iter().map(|m| m.1).collect();
        assert_eq!(offsets, [0, 16, 20, 24, 32]);
        assert_eq!(l.size, 48);
        assert!(wgsl_layout(SHADER, "T").is_err());
    }

    #[test]
    fn a_matching_mirror_passes_and_a_reordered_one_is_named() {
        let wgsl = wgsl_layout(SHADER, "S").unwrap();
        let good = crate::layout_of!(S { a, b, _pad, c, d });
        assert_eq!(layout_differences(&good, &wgsl), Vec::<String>::new());
        let bad = crate::layout_of!(Reordered { a, c, b, d });
        let diff = layout_differences(&bad, &wgsl);
        assert!(diff.iter().any(|d| d.starts_with("`c`")), "{diff:?}");
        assert!(diff.iter().any(|d| d.starts_with("`b`")), "{diff:?}");
        assert!(!diff.iter().any(|d| d.starts_with("`a`")), "{diff:?}");
        // A member the shader lacks is named too.
        let mut extra = good.clone();
        extra.members.push(("e".into(), 44));
        let diff = layout_differences(&extra, &wgsl);
        assert!(diff.iter().any(|d| d.starts_with("`e`")), "{diff:?}");
    }
}
