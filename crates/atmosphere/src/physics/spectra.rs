//! Tabulated spectra (`data/spectra/`, sources and licences in its README):
//! the extraterrestrial solar spectrum (ASTM G173-03), the CIE 1931 2°
//! colour-matching functions and ozone's absorption cross-section, as piecewise-linear functions of the
//! wavelength, with the bin averages that N-wavelength tables need.

/// A function of wavelength given at ascending samples and linear between
/// them (0 outside).
#[derive(Debug, Clone, PartialEq)]
pub struct SampledSpectrum {
    pub wavelengths_nm: Vec<f64>,
    pub values: Vec<f64>,
}

impl SampledSpectrum {
    /// The value at `wavelength_nm` (linear between samples, 0 outside).
    pub fn at(&self, wavelength_nm: f64) -> f64 {
        let w = &self.wavelengths_nm;
        if !(wavelength_nm >= w[0] && wavelength_nm <= w[w.len() - 1]) {
            return 0.0;
        }
        let i = w
            .partition_point(|&x| x <= wavelength_nm)
            .clamp(1, w.len() - 1);
        let t = (wavelength_nm - w[i - 1]) / (w[i] - w[i - 1]);
        self.values[i - 1] + t * (self.values[i] - self.values[i - 1])
    }

    /// ∫ f dλ over [`lo_nm`, `hi_nm`], exact for the piecewise-linear f
    /// (trapezoids between the samples and the bin's ends).
    pub fn integral(&self, lo_nm: f64, hi_nm: f64) -> f64 {
        // 0 outside the samples: integrate over the overlap only (the
        // function steps at the table's ends).
        let w = &self.wavelengths_nm;
        let (lo_nm, hi_nm) = (lo_nm.max(w[0]), hi_nm.min(w[w.len() - 1]));
        if hi_nm <= lo_nm {
            return 0.0;
        }
        let mut knots = vec![lo_nm];
        knots.extend(
            self.wavelengths_nm
                .iter()
                .copied()
                .filter(|&w| w > lo_nm && w < hi_nm),
        );
        knots.push(hi_nm);
        knots
            .windows(2)
            .map(|k| 0.5 * (self.at(k[0]) + self.at(k[1])) * (k[1] - k[0]))
            .sum()
    }

    /// The mean of f over the bin [`lo_nm`, `hi_nm`] (0 outside the
    /// samples counts toward it).
    pub fn bin_mean(&self, lo_nm: f64, hi_nm: f64) -> f64 {
        self.integral(lo_nm, hi_nm) / (hi_nm - lo_nm)
    }
}

/// Parses `wavelength,value[,value…]` rows (after a header) into one
/// spectrum per value column.
fn parse_columns(csv: &str, columns: usize) -> Vec<SampledSpectrum> {
    let mut out = vec![
        SampledSpectrum {
            wavelengths_nm: Vec::new(),
            values: Vec::new(),
        };
        columns
    ];
    for line in csv.lines().skip(1).filter(|l| !l.trim().is_empty()) {
        let v: Vec<f64> = line
            .split(',')
            .map(|x| x.trim().parse().expect("the shipped tables parse"))
            .collect();
        for (c, s) in out.iter_mut().enumerate() {
            s.wavelengths_nm.push(v[0]);
            s.values.push(v[c + 1]);
        }
    }
    out
}

/// The extraterrestrial solar spectral irradiance at 1 AU, W m⁻² nm⁻¹,
/// 280–4000 nm (ASTM G173-03).
pub fn solar_irradiance_astm_g173() -> SampledSpectrum {
    let csv = include_str!("../../../../data/spectra/astm-g173-extraterrestrial.csv");
    parse_columns(csv, 1).remove(0)
}

/// The ozone absorption cross-section, m² per molecule, 342.5–845 nm
/// (WMO 1985 / JPL compilation, `data/spectra/ozone-cross-section.csv`,
/// given there in cm²).
pub fn ozone_cross_section_m2() -> SampledSpectrum {
    let csv = include_str!("../../../../data/spectra/ozone-cross-section.csv");
    let mut s = parse_columns(csv, 1).remove(0);
    s.values.iter_mut().for_each(|v| *v *= 1e-4);
    s
}

/// The CIE 1931 2° colour-matching functions [x̄, ȳ, z̄], 360–830 nm.
pub fn cie_1931_2deg() -> [SampledSpectrum; 3] {
    let csv = include_str!("../../../../data/spectra/cie-1931-2deg.csv");
    let mut c = parse_columns(csv, 3);
    let z = c.pop().expect("3 columns");
    let y = c.pop().expect("3 columns");
    let x = c.pop().expect("3 columns");
    [x, y, z]
}

/// The maximum luminous efficacy of radiation (555 nm), lm W⁻¹ (SI
/// definition of the candela: 683 lm W⁻¹ at 540 THz).
pub const MAX_LUMINOUS_EFFICACY_LM_PER_W: f64 = 683.0;

/// The boundaries of the bins around ascending sample wavelengths: the
/// midpoints between neighbours, and the outer samples' distances mirrored
/// (a bin per wavelength, together covering them without gaps).
pub fn bin_edges_nm(wavelengths_nm: &[f64]) -> Vec<f64> {
    let n = wavelengths_nm.len();
    let mut edges = Vec::with_capacity(n + 1);
    match n {
        0 => {}
        1 => edges.extend([wavelengths_nm[0] - 0.5, wavelengths_nm[0] + 0.5]),
        _ => {
            edges.push(wavelengths_nm[0] - 0.5 * (wavelengths_nm[1] - wavelengths_nm[0]));
            edges.extend(wavelengths_nm.windows(2).map(|w| 0.5 * (w[0] + w[1])));
            edges.push(
                wavelengths_nm[n - 1] + 0.5 * (wavelengths_nm[n - 1] - wavelengths_nm[n - 2]),
            );
        }
    }
    edges
}

/// CIE 1931 XYZ weights of sampled wavelengths: W_i = ∫_{bin i} (x̄, ȳ, z̄) dλ
/// (nm), so that X = Σ L_i W_i,x is the tristimulus value of a spectrum
/// taken constant over each bin (radiance in W m⁻² sr⁻¹ nm⁻¹ gives
/// W m⁻² sr⁻¹; × 683 lm W⁻¹ for Y in cd m⁻²). Bruneton 2017's precomputed
/// luminance converts tables with such weights.
pub fn xyz_weights(wavelengths_nm: &[f64]) -> Vec<[f64; 3]> {
    let cmf = cie_1931_2deg();
    bin_edges_nm(wavelengths_nm)
        .windows(2)
        .map(|e| std::array::from_fn(|c| cmf[c].integral(e[0], e[1])))
        .collect()
}
