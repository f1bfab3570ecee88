// The ray quadrature: the twins of aresky_atmosphere::precompute::quadrature
// and path. Every integral along a ray walks its nodes here.

const MAX_CUTS: u32 = 80u;
// MAX_POLAR, MAX_MODES (the largest density quadrature on the GPU: polar
// cells × azimuthal modes) and the uniforms' array sizes come from
// precompute::uniforms::array_sizes.

// A point at distance t along the ray (r, μ): radius, ρ = √(r² − bottom²)
// and altitude, from ρ₀² of the ray's start (exact for table texels) so
// that altitudes near the ground keep their precision in f32, where
// r − bottom would be below the resolution of r.
struct RayPoint {
    r: f32,
    rho: f32,
    h: f32,
}

// path::radius_at, with ρ and the altitude.
fn point_at(r: f32, mu: f32, rho2: f32, t: f32) -> RayPoint {
    let rho_t2 = max(t * t + 2.0 * r * mu * t + rho2, 0.0);
    let b = atmosphere.bottom_radius;
    let r_t = sqrt(rho_t2 + b * b);
    return RayPoint(r_t, sqrt(rho_t2), rho_t2 / (r_t + b));
}

struct Cuts {
    t: array<f32, MAX_CUTS>,
    count: u32,
}

// RayQuadrature::segments: the ray (r, μ) over [0, d] cut at the tangent
// point and where it crosses each level, sorted.
fn ray_cuts(r: f32, mu: f32, d: f32) -> Cuts {
    var c: Cuts;
    c.t[0] = 0.0;
    c.t[1] = d;
    c.count = 2u;
    let r_mu = r * mu;
    if -r_mu > 0.0 && -r_mu < d {
        c.t[c.count] = -r_mu;
        c.count++;
    }
    for (var i = 0u; i < medium.level_count; i++) {
        let rl = atmosphere.bottom_radius + medium.levels[i / 4u][i % 4u];
        let disc = r_mu * r_mu - (r - rl) * (r + rl);
        if disc < 0.0 {
            continue;
        }
        let s = sqrt(disc);
        for (var j = 0u; j < 2u; j++) {
            let t = select(-r_mu - s, -r_mu + s, j == 1u);
            if t > 0.0 && t < d && c.count < MAX_CUTS {
                c.t[c.count] = t;
                c.count++;
            }
        }
    }
    // Insertion sort (a few dozen values).
    for (var i = 1u; i < c.count; i++) {
        let v = c.t[i];
        var j = i;
        while j > 0u && c.t[j - 1u] > v {
            c.t[j] = c.t[j - 1u];
            j--;
        }
        c.t[j] = v;
    }
    return c;
}

// Number of pieces [a, b] is split into (RayQuadrature: ≤ max_segment_m).
// RayQuadrature::geometric_pieces.
fn piece_count(a: f32, b: f32) -> u32 {
    return max(u32(ceil((b - a) / medium.max_segment_m)), 1u);
}

// path::ladder_piece_end (its constants come from Rust, in the prelude):
// the end of piece k of [a, b] that starts at t0, entered at optical depth
// `depth` of the interval's deepest channel, `tau` over [a, b].
fn ladder_piece_end(t0: f32, a: f32, b: f32, k: u32, max_len: f32, tau: f32, depth: f32) -> f32 {
    let len = b - a;
    var step = max_len;
    if tau > 0.0 {
        step = min(max(depth, FIRST_PIECE_OPTICAL_DEPTH) / tau * len, max_len);
    }
    if k + 1u >= MAX_OPTICAL_PIECES || t0 + step >= b - 1e-9 * len {
        return b;
    }
    return t0 + step;
}

// path::scattering_segments, walked interval by interval: the optical
// depths so far in ExtinctionEnvelope's largest and smallest coefficients,
// and the interval's own (largest) with its longest piece, m.
struct Ladder {
    deepest: f32,
    shallowest: f32,
    tau: f32,
    max_len: f32,
}

// Enters the interval [a, b] of the walk's ray; false where the ray's
// integral stops (NEGLIGIBLE_OPTICAL_DEPTH in the smallest coefficients).
// The head of path::scattering_segments' loop over intervals.
fn ladder_enter(w: ptr<function, PathWalk>, a: f32, b: f32) -> bool {
    if (*w).ladder.shallowest >= NEGLIGIBLE_OPTICAL_DEPTH {
        return false;
    }
    let integrals = segment_density_integrals((*w).r, (*w).mu, (*w).rho2, a, b);
    (*w).ladder.tau = dot(medium.ladder_largest.xyz, integrals);
    (*w).ladder.shallowest += dot(medium.ladder_smallest.xyz, integrals);
    (*w).ladder.max_len = (b - a) / f32(piece_count(a, b));
    return true;
}

// The end of the walk's piece number `piece` of [a, b], which starts at
// t0; the ladder's depth moves past it.
// The body of path::scattering_segments' loop over pieces.
fn ladder_next(w: ptr<function, PathWalk>, t0: f32, a: f32, b: f32) -> f32 {
    let l = (*w).ladder;
    let t1 = ladder_piece_end(t0, a, b, (*w).piece, l.max_len, l.tau, l.deepest);
    (*w).ladder.deepest += l.tau * (t1 - t0) / (b - a);
    return t1;
}

// path::segment_density_integrals: ∫ ρ dt over [t0, t1] of the Rayleigh,
// Mie and absorption profiles, m.
fn segment_density_integrals(r: f32, mu: f32, rho2: f32, t0: f32, t1: f32) -> vec3<f32> {
    let half = 0.5 * (t1 - t0);
    let mid = 0.5 * (t1 + t0);
    var sum = vec3<f32>(0.0);
    for (var j = 0u; j < medium.rule_order; j++) {
        let h = point_at(r, mu, rho2, mid + half * medium.rule[j].x).h;
        sum += vec3<f32>(profile_density(0u, h), profile_density(1u, h), profile_density(2u, h)) * (half * medium.rule[j].y);
    }
    return sum;
}

// ∫ β_e dt over [t0, t1] along (r, μ) with the rule; ρ₀² = r² − bottom².
fn segment_optical_depth(r: f32, mu: f32, rho2: f32, t0: f32, t1: f32) -> vec3<f32> {
    let half = 0.5 * (t1 - t0);
    let mid = 0.5 * (t1 + t0);
    var tau = vec3<f32>(0.0);
    for (var j = 0u; j < medium.rule_order; j++) {
        let t = mid + half * medium.rule[j].x;
        tau += extinction_at(point_at(r, mu, rho2, t).h) * (half * medium.rule[j].y);
    }
    return tau;
}

// path::optical_depth over [0, d].
fn optical_depth(r: f32, mu: f32, rho2: f32, d: f32) -> vec3<f32> {
    let cuts = ray_cuts(r, mu, d);
    var tau = vec3<f32>(0.0);
    for (var c = 0u; c + 1u < cuts.count; c++) {
        let a = cuts.t[c];
        let b = cuts.t[c + 1u];
        if b - a <= 1e-7 * d {
            continue;
        }
        let n = piece_count(a, b);
        let step = (b - a) / f32(n);
        for (var k = 0u; k < n; k++) {
            let t1 = select(a + f32(k + 1u) * step, b, k + 1u == n);
            tau += segment_optical_depth(r, mu, rho2, a + f32(k) * step, t1);
        }
    }
    return tau;
}

// The nearest boundary along (r, μ): the ground for a ray that meets it.
fn distance_to_nearest_boundary(r: f32, mu: f32, ground: bool) -> f32 {
    if ground {
        return distance_to_bottom_boundary(r, mu);
    }
    return distance_to_top_boundary(r, mu);
}

// path::scattering_segments and path::trace_path, one node at a time: the
// quadrature of every scattering integral along a ray, written once. A
// kernel starts a walk with path_walk and reads each node after path_next:
//
//     var w = path_walk(r, mu, rho2, d);
//     while path_next(&w) { ... w.t, w.weight, w.optical_depth, w.at ... }
//
// The nodes are made as they are read, not collected into an array first:
// a 128-piece private array made the precomputation 2.6× slower on
// lavapipe.
struct PathWalk {
    // The ray: origin radius, m; zenith cosine; ρ₀² = r² − bottom², m²;
    // length, m.
    r: f32,
    mu: f32,
    rho2: f32,
    d: f32,
    cuts: Cuts,
    // The interval [cuts.t[interval], cuts.t[interval + 1]] being walked,
    // its piece [t0, t1] (number `piece`) and the piece's next node.
    interval: u32,
    piece: u32,
    node: u32,
    t0: f32,
    t1: f32,
    // Whether a piece is being walked (false before the first interval).
    open: bool,
    // The end of the ladder's piece that [t0, t1] is part of, and at most
    // two distances where that piece is split further (negative: none).
    piece_end: f32,
    splits: vec2<f32>,
    ladder: Ladder,
    // Optical depth from the origin to t0 (per channel).
    depth_before: vec3<f32>,
    // The node: its distance from the origin, m; its weight, m; the
    // optical depth from the origin to it; its point.
    t: f32,
    weight: f32,
    optical_depth: vec3<f32>,
    at: RayPoint,
}

// path::scattering_segments and path::trace_path begin: the walk of the ray
// (r, μ) over [0, d].
fn path_walk(r: f32, mu: f32, rho2: f32, d: f32) -> PathWalk {
    return path_walk_split(r, mu, rho2, d, vec2<f32>(-1.0));
}

// path_walk with the ladder's pieces split at the distances `splits`
// (negative: none), as evaluate::single's split_at splits
// path::scattering_segments' pieces before path::trace_path.
fn path_walk_split(r: f32, mu: f32, rho2: f32, d: f32, splits: vec2<f32>) -> PathWalk {
    var w: PathWalk;
    w.splits = splits;
    w.r = r;
    w.mu = mu;
    w.rho2 = rho2;
    w.d = d;
    w.cuts = ray_cuts(r, mu, d);
    w.interval = 0u;
    w.open = false;
    w.ladder = Ladder(0.0, 0.0, 0.0, 0.0);
    w.depth_before = vec3<f32>(0.0);
    return w;
}

// The end of the walk's next piece from t0: the first split inside
// (t0, piece_end), else piece_end (the pieces of evaluate::single's
// split_at).
fn split_end(w: ptr<function, PathWalk>) -> f32 {
    var end = (*w).piece_end;
    for (var i = 0u; i < 2u; i++) {
        let s = (*w).splits[i];
        if s > (*w).t0 && s < end {
            end = s;
        }
    }
    return end;
}

// Moves the walk to its next node; false after the last (the ray's end,
// or NEGLIGIBLE_OPTICAL_DEPTH reached).
// path::trace_path's next node.
fn path_next(w: ptr<function, PathWalk>) -> bool {
    loop {
        if (*w).open && (*w).node < medium.rule_order {
            let half = 0.5 * ((*w).t1 - (*w).t0);
            let mid = 0.5 * ((*w).t1 + (*w).t0);
            let t = mid + half * medium.rule[(*w).node].x;
            (*w).t = t;
            (*w).weight = half * medium.rule[(*w).node].y;
            (*w).optical_depth = (*w).depth_before + segment_optical_depth((*w).r, (*w).mu, (*w).rho2, (*w).t0, t);
            (*w).at = point_at((*w).r, (*w).mu, (*w).rho2, t);
            (*w).node++;
            return true;
        }
        let b = (*w).cuts.t[(*w).interval + 1u];
        if (*w).open {
            // The piece is done: on to the rest of the ladder's piece, the
            // interval's next piece, or past it.
            (*w).depth_before += segment_optical_depth((*w).r, (*w).mu, (*w).rho2, (*w).t0, (*w).t1);
            if (*w).t1 < (*w).piece_end {
                (*w).t0 = (*w).t1;
                (*w).t1 = split_end(w);
                (*w).node = 0u;
                continue;
            }
            if (*w).t1 < b {
                let a = (*w).cuts.t[(*w).interval];
                (*w).piece++;
                (*w).t0 = (*w).t1;
                (*w).piece_end = ladder_next(w, (*w).t0, a, b);
                (*w).t1 = split_end(w);
                (*w).node = 0u;
                continue;
            }
            (*w).open = false;
            (*w).interval++;
        }
        // The next interval longer than 10⁻⁷ d.
        if (*w).interval + 1u >= (*w).cuts.count {
            return false;
        }
        let a = (*w).cuts.t[(*w).interval];
        let b_next = (*w).cuts.t[(*w).interval + 1u];
        if b_next - a <= 1e-7 * (*w).d {
            (*w).interval++;
            continue;
        }
        if !ladder_enter(w, a, b_next) {
            return false;
        }
        (*w).open = true;
        (*w).piece = 0u;
        (*w).t0 = a;
        (*w).piece_end = ladder_next(w, a, a, b_next);
        (*w).t1 = split_end(w);
        (*w).node = 0u;
    }
    // Not reached (every way out of the loop returns); naga asks for it.
    return false;
}
