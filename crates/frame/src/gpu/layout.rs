//! GPU buffer layouts derived, not padded by hand: a uniform derives
//! encase's [`ShaderType`], which places each member by WGSL's alignment
//! rules, and is written with [`uniform_bytes`]. Its vector and matrix
//! members are the newtypes here (encase 0.13 has no glam impls); they
//! deref to their arrays. [`crate::gpu::reflect`] checks each uniform
//! against naga's layout of the shader's struct.

pub use encase::ShaderType;

macro_rules! vector {
    ($name:ident, $el:ty, $n:literal, $what:literal) => {
        #[doc = $what]
        #[derive(Debug, Clone, Copy, PartialEq, Default, bytemuck::Zeroable)]
        pub struct $name(pub [$el; $n]);

        impl AsRef<[$el; $n]> for $name {
            fn as_ref(&self) -> &[$el; $n] {
                &self.0
            }
        }

        impl AsMut<[$el; $n]> for $name {
            fn as_mut(&mut self) -> &mut [$el; $n] {
                &mut self.0
            }
        }

        impl From<[$el; $n]> for $name {
            fn from(v: [$el; $n]) -> Self {
                $name(v)
            }
        }

        impl std::ops::Deref for $name {
            type Target = [$el; $n];
            fn deref(&self) -> &[$el; $n] {
                &self.0
            }
        }

        impl std::ops::DerefMut for $name {
            fn deref_mut(&mut self) -> &mut [$el; $n] {
                &mut self.0
            }
        }

        encase::impl_vector!($n, $name, $el; using AsRef AsMut From);
    };
}

vector!(Vec2f, f32, 2, "WGSL `vec2<f32>`.");
vector!(Vec4f, f32, 4, "WGSL `vec4<f32>`.");
vector!(Vec4u, u32, 4, "WGSL `vec4<u32>`.");
vector!(Vec4i, i32, 4, "WGSL `vec4<i32>`.");

/// WGSL `mat4x4<f32>`, column-major (glam's `to_cols_array_2d`).
#[derive(Debug, Clone, Copy, PartialEq, Default, bytemuck::Zeroable)]
pub struct Mat4f(pub [[f32; 4]; 4]);

impl AsRef<[[f32; 4]; 4]> for Mat4f {
    fn as_ref(&self) -> &[[f32; 4]; 4] {
        &self.0
    }
}

impl AsMut<[[f32; 4]; 4]> for Mat4f {
    fn as_mut(&mut self) -> &mut [[f32; 4]; 4] {
        &mut self.0
    }
}

impl From<[[f32; 4]; 4]> for Mat4f {
    fn from(m: [[f32; 4]; 4]) -> Self {
        Mat4f(m)
    }
}

encase::impl_matrix!(4, 4, Mat4f, f32; using AsRef AsMut From);

/// The bytes of `value` as a uniform buffer holds them.
pub fn uniform_bytes<T>(value: &T) -> Vec<u8>
where
    T: ShaderType + encase::internal::WriteInto,
{
    let mut buffer = encase::UniformBuffer::new(Vec::new());
    buffer
        .write(value)
        .expect("a Vec grows to any uniform's size");
    buffer.into_inner()
}
