//! Spectra: a [`WavelengthSet`] (the wavelengths a spectral atmosphere is
//! sampled at, nm) and a [`Spectrum`] (one value per wavelength of a set,
//! in the unit its quantity names). How the tables store a spectrum — three
//! channels per texture, so N wavelengths are ⌈N / 3⌉ groups — is the set's
//! business alone: [`WavelengthSet::groups`] says which wavelengths each
//! group's channels are, [`WavelengthSet::from_groups`] puts the groups'
//! values side by side, and [`WavelengthSet::group_of`] takes a group's
//! back out.

use crate::error::{Error, Result};
use glam::DVec3;
use std::ops::{Add, Deref, DerefMut, Mul, Sub};

/// The fewest wavelengths of a set: one group of three channels.
pub const MIN_WAVELENGTHS: usize = 3;
/// The most: 96 (32 groups, 5 nm steps over the visible).
pub const MAX_WAVELENGTHS: usize = 96;

/// Ascending, finite, positive wavelengths (nm), 3 to 96 of them.
#[derive(Debug, Clone, PartialEq)]
pub struct WavelengthSet {
    nm: Vec<f64>,
}

impl WavelengthSet {
    /// The set of `nm`, checked: an error names the input and the reason.
    pub fn new(nm: Vec<f64>) -> Result<Self> {
        let n = nm.len();
        if !(MIN_WAVELENGTHS..=MAX_WAVELENGTHS).contains(&n) {
            return Err(Error::invalid(
                "wavelengths_nm",
                format!("{n} wavelengths; a spectrum has {MIN_WAVELENGTHS} to {MAX_WAVELENGTHS}"),
            ));
        }
        if let Some(w) = nm.iter().find(|w| !(w.is_finite() && **w > 0.0)) {
            return Err(Error::invalid(
                "wavelengths_nm",
                format!("{w} nm is not a finite, positive wavelength"),
            ));
        }
        if nm.windows(2).any(|w| w[1] <= w[0]) {
            return Err(Error::invalid(
                "wavelengths_nm",
                format!("need ascending wavelengths, got {nm:?}"),
            ));
        }
        Ok(WavelengthSet { nm })
    }

    /// `n` wavelengths evenly spaced from 360 to 830 nm.
    pub fn visible(n: usize) -> Result<Self> {
        Self::new(super::visible_wavelengths_nm(n))
    }

    pub fn nm(&self) -> &[f64] {
        &self.nm
    }

    /// How many table groups of three channels hold a spectrum of the set.
    pub fn group_count(&self) -> usize {
        self.nm.len().div_ceil(3)
    }

    /// Which wavelength (index into a spectrum) group `g`'s channels are
    /// (longest first, as every atmosphere; the last group repeats its
    /// last wavelength where N is not a multiple of 3).
    pub fn group(&self, g: usize) -> [usize; 3] {
        let n = self.nm.len();
        [(3 * g + 2).min(n - 1), (3 * g + 1).min(n - 1), 3 * g]
    }

    /// [`Self::group`] of every group.
    pub fn groups(&self) -> Vec<[usize; 3]> {
        (0..self.group_count()).map(|g| self.group(g)).collect()
    }

    /// The wavelengths of group `g`'s channels, nm.
    pub fn group_nm(&self, g: usize) -> DVec3 {
        let c = self.group(g);
        DVec3::new(self.nm[c[0]], self.nm[c[1]], self.nm[c[2]])
    }

    /// The spectrum whose group `g` channels are `per_group(g)`.
    pub fn from_groups(&self, mut per_group: impl FnMut(usize) -> DVec3) -> Spectrum {
        let mut out = Spectrum::zeros(self.nm.len());
        for g in 0..self.group_count() {
            let v = per_group(g);
            for (k, &i) in self.group(g).iter().enumerate() {
                out[i] = v[k];
            }
        }
        out
    }

    /// Group `g`'s channels of `spectrum` (a spectrum of this set).
    pub fn group_of(&self, spectrum: &Spectrum, g: usize) -> DVec3 {
        let c = self.group(g);
        DVec3::new(spectrum[c[0]], spectrum[c[1]], spectrum[c[2]])
    }
}

impl Deref for WavelengthSet {
    type Target = [f64];
    fn deref(&self) -> &[f64] {
        &self.nm
    }
}

/// Values stored inline up to this many wavelengths (the 15 of the
/// spectral presets fit), on the heap beyond.
const INLINE: usize = 16;

/// One value per wavelength of a [`WavelengthSet`], in the unit of its
/// quantity (W m⁻² sr⁻¹ nm⁻¹ for a radiance, 1 for a transmittance).
#[derive(Clone)]
pub struct Spectrum(Repr);

#[derive(Clone)]
enum Repr {
    Inline { len: u8, values: [f64; INLINE] },
    Heap(Vec<f64>),
}

impl Spectrum {
    pub fn zeros(n: usize) -> Self {
        if n <= INLINE {
            Spectrum(Repr::Inline {
                len: n as u8,
                values: [0.0; INLINE],
            })
        } else {
            Spectrum(Repr::Heap(vec![0.0; n]))
        }
    }

    pub fn from_fn(n: usize, mut f: impl FnMut(usize) -> f64) -> Self {
        let mut s = Self::zeros(n);
        for (i, v) in s.iter_mut().enumerate() {
            *v = f(i);
        }
        s
    }

    pub fn from_slice(values: &[f64]) -> Self {
        Self::from_fn(values.len(), |i| values[i])
    }

    pub fn as_slice(&self) -> &[f64] {
        match &self.0 {
            Repr::Inline { len, values } => &values[..*len as usize],
            Repr::Heap(v) => v,
        }
    }

    pub fn as_mut_slice(&mut self) -> &mut [f64] {
        match &mut self.0 {
            Repr::Inline { len, values } => &mut values[..*len as usize],
            Repr::Heap(v) => v,
        }
    }

    /// Whether the values are stored inline (no allocation).
    pub fn is_inline(&self) -> bool {
        matches!(self.0, Repr::Inline { .. })
    }

    /// `f` of each value.
    pub fn map(&self, mut f: impl FnMut(f64) -> f64) -> Self {
        Self::from_fn(self.len(), |i| f(self[i]))
    }

    /// `f` of each pair of values of two spectra of one set.
    pub fn zip_map(&self, other: &Spectrum, mut f: impl FnMut(f64, f64) -> f64) -> Self {
        assert_eq!(self.len(), other.len(), "spectra of different sets");
        Self::from_fn(self.len(), |i| f(self[i], other[i]))
    }

    pub fn to_vec(&self) -> Vec<f64> {
        self.as_slice().to_vec()
    }
}

impl Deref for Spectrum {
    type Target = [f64];
    fn deref(&self) -> &[f64] {
        self.as_slice()
    }
}

impl DerefMut for Spectrum {
    fn deref_mut(&mut self) -> &mut [f64] {
        self.as_mut_slice()
    }
}

impl PartialEq for Spectrum {
    fn eq(&self, other: &Self) -> bool {
        self.as_slice() == other.as_slice()
    }
}

impl PartialEq<Vec<f64>> for Spectrum {
    fn eq(&self, other: &Vec<f64>) -> bool {
        self.as_slice() == other.as_slice()
    }
}

impl std::fmt::Debug for Spectrum {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.as_slice().fmt(f)
    }
}

impl From<Vec<f64>> for Spectrum {
    fn from(v: Vec<f64>) -> Self {
        if v.len() <= INLINE {
            Self::from_slice(&v)
        } else {
            Spectrum(Repr::Heap(v))
        }
    }
}

impl FromIterator<f64> for Spectrum {
    fn from_iter<I: IntoIterator<Item = f64>>(iter: I) -> Self {
        iter.into_iter().collect::<Vec<f64>>().into()
    }
}

impl<'a> IntoIterator for &'a Spectrum {
    type Item = &'a f64;
    type IntoIter = std::slice::Iter<'a, f64>;
    fn into_iter(self) -> Self::IntoIter {
        self.as_slice().iter()
    }
}

impl serde::Serialize for Spectrum {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        self.as_slice().serialize(s)
    }
}

impl Add for &Spectrum {
    type Output = Spectrum;
    fn add(self, other: &Spectrum) -> Spectrum {
        self.zip_map(other, |a, b| a + b)
    }
}

impl Sub for &Spectrum {
    type Output = Spectrum;
    fn sub(self, other: &Spectrum) -> Spectrum {
        self.zip_map(other, |a, b| a - b)
    }
}

/// Value by value (a radiance times a transmittance).
impl Mul for &Spectrum {
    type Output = Spectrum;
    fn mul(self, other: &Spectrum) -> Spectrum {
        self.zip_map(other, |a, b| a * b)
    }
}

impl Mul<f64> for &Spectrum {
    type Output = Spectrum;
    fn mul(self, k: f64) -> Spectrum {
        self.map(|a| a * k)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_set_is_checked_and_names_its_input() {
        for bad in [
            vec![500.0, 600.0],
            vec![500.0, 600.0, 600.0],
            vec![600.0, 500.0, 700.0],
            vec![500.0, f64::NAN, 700.0],
            vec![-1.0, 500.0, 700.0],
            (0..97).map(|i| 360.0 + i as f64).collect(),
        ] {
            let e = WavelengthSet::new(bad.clone()).unwrap_err().to_string();
            assert!(e.contains("wavelengths_nm"), "{bad:?}: {e}");
        }
        assert_eq!(WavelengthSet::visible(96).unwrap().len(), 96);
    }

    /// The groups' values side by side and back: every wavelength once,
    /// whatever N is (a padded last group included).
    #[test]
    fn groups_round_trip() {
        for n in [3, 4, 5, 15, 16, 17, 96] {
            let set = WavelengthSet::visible(n).unwrap();
            assert_eq!(set.group_count(), n.div_ceil(3));
            let s = set.from_groups(|g| set.group_nm(g));
            assert_eq!(s.as_slice(), set.nm(), "n = {n}");
            assert_eq!(s.is_inline(), n <= INLINE);
            for g in 0..set.group_count() {
                assert_eq!(set.group_of(&s, g), set.group_nm(g));
            }
        }
    }

    #[test]
    fn arithmetic_is_value_by_value() {
        let a = Spectrum::from_slice(&[1.0, 2.0, 3.0, 4.0]);
        let b: Spectrum = (0..4).map(|i| 0.5 * i as f64).collect();
        assert_eq!(&a + &b, vec![1.0, 2.5, 4.0, 5.5]);
        assert_eq!(&a - &b, vec![1.0, 1.5, 2.0, 2.5]);
        assert_eq!(&a * &b, vec![0.0, 1.0, 3.0, 6.0]);
        assert_eq!(&a * 2.0, vec![2.0, 4.0, 6.0, 8.0]);
        let big: Spectrum = (0..40).map(f64::from).collect();
        assert!(!big.is_inline());
        assert_eq!((&big * 1.0).as_slice(), big.as_slice());
        assert_eq!(serde_json::to_string(&a).unwrap(), "[1.0,2.0,3.0,4.0]");
    }
}
