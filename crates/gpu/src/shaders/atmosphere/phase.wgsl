// Phase functions, sr⁻¹: the twins of aresky_atmosphere::physics::phase
// (the aerosol's model is chosen by a PHASE_* code).

// Paper eq. 2.
fn rayleigh_phase(nu: f32) -> f32 {
    return 3.0 / (16.0 * PI) * (1.0 + nu * nu);
}

// Paper eq. 5.
fn cornette_shanks_phase(g: vec3<f32>, nu: f32) -> vec3<f32> {
    let k = 3.0 / (8.0 * PI) * (1.0 - g * g) / (2.0 + g * g);
    let denom = max(1.0 + g * g - 2.0 * g * nu, vec3<f32>(1e-30));
    return k * (1.0 + nu * nu) / (denom * sqrt(denom));
}

fn henyey_greenstein_phase(g: vec3<f32>, nu: f32) -> vec3<f32> {
    let denom = max(1.0 + g * g - 2.0 * g * nu, vec3<f32>(1e-30));
    return (1.0 - g * g) / (4.0 * PI * denom * sqrt(denom));
}

// two_term_henyey_greenstein_phase: α HG(g1) + (1 − α) HG(g2).
fn two_term_henyey_greenstein_phase(g1: vec3<f32>, g2: vec3<f32>, alpha: vec3<f32>, nu: f32) -> vec3<f32> {
    return alpha * henyey_greenstein_phase(g1, nu) + (1.0 - alpha) * henyey_greenstein_phase(g2, nu);
}

// TabulatedPhase::evaluate: ln p linear in u = sin(θ/2).
fn tabulated_phase(nu: f32) -> vec3<f32> {
    let n = atmosphere.phase_points;
    let u = sqrt(max(0.5 * (1.0 - nu), 0.0));
    let x = min(u, 1.0) * f32(n - 1u);
    let i = min(u32(x), n - 2u);
    let f = x - f32(i);
    return exp(mix(phase_table[i].xyz, phase_table[i + 1u].xyz, f));
}

// AtmosphereParameters::mie_phase
fn mie_phase(nu: f32) -> vec3<f32> {
    switch atmosphere.mie_phase_model {
        case PHASE_CORNETTE_SHANKS: {
            return cornette_shanks_phase(atmosphere.mie_phase_g.xyz, nu);
        }
        case PHASE_HENYEY_GREENSTEIN: {
            return henyey_greenstein_phase(atmosphere.mie_phase_g.xyz, nu);
        }
        case PHASE_TABULATED: {
            return tabulated_phase(nu);
        }
        case PHASE_TWO_TERM_HENYEY_GREENSTEIN: {
            let a = atmosphere;
            return two_term_henyey_greenstein_phase(a.mie_phase_g.xyz, a.mie_phase_g2.xyz, a.mie_phase_alpha.xyz, nu);
        }
        default: {
            return vec3<f32>(0.0);
        }
    }
}
