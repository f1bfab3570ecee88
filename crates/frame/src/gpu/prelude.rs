//! WGSL constants written from their Rust definitions, so that a value
//! shared by a shader and its CPU twin has one source: each shader is
//! compiled with a prelude of `const` declarations made here.

use std::fmt::Write as _;

/// A block of WGSL `const` declarations.
#[derive(Debug, Clone, Default)]
pub struct Prelude(String);

impl Prelude {
    pub fn new() -> Self {
        Self::default()
    }

    /// `const NAME: f32 = value;` (the f64 rounded to f32, as the shader
    /// would round a literal; printed so that WGSL parses it back exactly).
    pub fn f32(mut self, name: &str, value: f64) -> Self {
        let v = value as f32;
        assert!(v.is_finite(), "{name} = {value}: not a finite f32");
        writeln!(self.0, "const {name}: f32 = {v:e};").expect("a String");
        self
    }

    pub fn u32(mut self, name: &str, value: u32) -> Self {
        writeln!(self.0, "const {name}: u32 = {value}u;").expect("a String");
        self
    }

    pub fn i32(mut self, name: &str, value: i32) -> Self {
        writeln!(self.0, "const {name}: i32 = {value}i;").expect("a String");
        self
    }

    /// An enum's codes, `const PREFIX_NAME: u32 = code;` each (the Rust
    /// enum is `#[repr(u32)]` and its `as u32` is the code).
    pub fn codes(mut self, prefix: &str, codes: &[(&str, u32)]) -> Self {
        for (name, code) in codes {
            self = self.u32(&format!("{prefix}_{name}"), *code);
        }
        self
    }

    /// The prelude followed by `source`.
    pub fn then(self, source: &str) -> String {
        format!("{}\n{source}", self.0)
    }

    pub fn as_str(&self) -> &str {
        &self.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wgpu::naga;

    /// The constants parse as WGSL and hold the Rust values (f32 rounded).
    #[test]
    fn constants_parse_back_to_their_values() {
        let p = Prelude::new()
            .f32("A", std::f64::consts::PI)
            .f32("TINY", 1e-30)
            .u32("N", 7)
            .i32("M", -3)
            .codes("MODE", &[("ONE", 1), ("TWO", 2)]);
        let module = naga::front::wgsl::parse_str(p.as_str()).expect("valid WGSL");
        let value = |name: &str| {
            let (_, c) = module
                .constants
                .iter()
                .find(|(_, c)| c.name.as_deref() == Some(name))
                .unwrap_or_else(|| panic!("{name}"));
            module.global_expressions[c.init].clone()
        };
        use naga::{Expression, Literal};
        assert!(
            matches!(value("A"), Expression::Literal(Literal::F32(v)) if v == std::f32::consts::PI)
        );
        assert!(matches!(value("TINY"), Expression::Literal(Literal::F32(v)) if v == 1e-30f32));
        assert!(matches!(value("N"), Expression::Literal(Literal::U32(7))));
        assert!(matches!(value("M"), Expression::Literal(Literal::I32(-3))));
        assert!(matches!(
            value("MODE_TWO"),
            Expression::Literal(Literal::U32(2))
        ));
    }
}
