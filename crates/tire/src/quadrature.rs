//! Quadrature rules, nodes computed once at model construction: Gauss–Legendre on `[-1, 1]`,
//! the same rule mapped to absorb an algebraic endpoint singularity ([`EndpointRule`]), and
//! adaptive Gauss–Kronrod ([`adaptive_gauss_kronrod`]), the converged reference that the
//! fixed rules are tested against.

/// An `n`-point Gauss–Legendre rule on `[-1, 1]`, exact for polynomials of degree `2n − 1`.
/// Nodes are stored in increasing order and are exactly symmetric (`x[n-1-i] == -x[i]`),
/// which the rigid wheel relies on to share the normal stress of mirrored nodes.
#[derive(Debug, Clone, PartialEq)]
pub struct GaussLegendre {
    nodes: Vec<f64>,
    weights: Vec<f64>,
}

impl GaussLegendre {
    /// Builds the `n`-point rule (`n ≥ 1`) by Newton iteration on the Legendre polynomial.
    pub fn new(n: usize) -> Self {
        let n = n.max(1);
        let mut nodes = vec![0.0; n];
        let mut weights = vec![0.0; n];
        let nf = n as f64;
        for i in 0..n.div_ceil(2) {
            // Tricomi's initial guess for the i-th largest root, then Newton to machine precision.
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (nf + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (p, d) = legendre(n, x);
                dp = d;
                let dx = p / d;
                x -= dx;
                if dx.abs() <= 1e-16 {
                    break;
                }
            }
            let (_, d) = legendre(n, x);
            if d.is_finite() {
                dp = d;
            }
            let w = 2.0 / ((1.0 - x * x) * dp * dp);
            nodes[n - 1 - i] = x;
            nodes[i] = -x;
            weights[n - 1 - i] = w;
            weights[i] = w;
        }
        if n % 2 == 1 {
            nodes[n / 2] = 0.0;
        }
        Self { nodes, weights }
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Always false: a rule has at least one node.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// Nodes on `[-1, 1]`, increasing.
    pub fn nodes(&self) -> &[f64] {
        &self.nodes
    }

    /// Weights, summing to 2.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// `∫_a^b f` by this rule (a convenience for tests and non-hot paths).
    pub fn integrate(&self, a: f64, b: f64, mut f: impl FnMut(f64) -> f64) -> f64 {
        let half = 0.5 * (b - a);
        let mid = 0.5 * (a + b);
        self.nodes
            .iter()
            .zip(&self.weights)
            .map(|(&x, &w)| w * f(mid + half * x))
            .sum::<f64>()
            * half
    }
}

/// A Gauss–Legendre rule on `[0, 1]` after the change of variable `t = u^p`, for
/// `∫_0^1 f(t) dt` where `f` behaves like `t^α` (any `α > −1`) at `t = 0` and is smooth
/// elsewhere.
///
/// The contact stresses vanish at the entry and exit angles like a power of the distance to
/// them (`σ ∝ z^n`, `z ∝ θ_e − θ`), which caps a plain rule's convergence at `N^{−2n−2}`. In
/// `u` the integrand is `p u^{p(α+1)−1}·(smooth)`, so the singularity weakens with `p`, while
/// an integrand that is smooth in `t` stays smooth (analytic) in `u`. The contacts use
/// `p = 2`: on the paper's soils, 12 nodes per piece reach 3e-7 of the converged integrals
/// with `p = 2` and 3e-6 with `p = 3` (which spends nodes on the steep end that the smooth
/// shear terms need elsewhere). `p = 1` is the plain rule on `[0, 1]`.
#[derive(Debug, Clone, PartialEq)]
pub struct EndpointRule {
    /// Abscissae `t_k = u_k^p` in `(0, 1)`, increasing.
    t: Vec<f64>,
    /// Weights `w_k p u_k^{p−1}` for `dt`, summing to 1.
    w: Vec<f64>,
}

impl EndpointRule {
    /// The `n`-point rule (`n ≥ 1`) with the power `p ≥ 1` of the change of variable.
    pub fn new(n: usize, p: i32) -> Self {
        let gl = GaussLegendre::new(n);
        let p = p.max(1);
        let (t, w) = gl
            .nodes()
            .iter()
            .zip(gl.weights())
            .map(|(&x, &wx)| {
                let u = 0.5 * (1.0 + x);
                (u.powi(p), 0.5 * wx * f64::from(p) * u.powi(p - 1))
            })
            .unzip();
        Self { t, w }
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Always false: a rule has at least one node.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Abscissae `t_k ∈ (0, 1)`, increasing, clustered at 0 for `p > 1`.
    pub fn abscissae(&self) -> &[f64] {
        &self.t
    }

    /// Weights for `dt` on `[0, 1]`, summing to 1.
    pub fn weights(&self) -> &[f64] {
        &self.w
    }
}

/// Gauss–Kronrod 15-point nodes on `[0, 1]` (the positive half; the rule is symmetric),
/// the 7-point Gauss nodes being the odd entries. Values as tabulated in QUADPACK
/// (Piessens et al., 1983).
const GK15_NODES: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
/// Kronrod weights of [`GK15_NODES`].
const GK15_WEIGHTS: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_2,
    0.140_653_259_715_525_9,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_8,
];
/// Gauss 7-point weights of the nodes `GK15_NODES[1], [3], [5], [7]`.
const G7_WEIGHTS: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

/// One Gauss–Kronrod 15 step on `[a, b]` for `M` integrands at once: the Kronrod estimate and
/// its difference from the embedded Gauss 7 estimate.
fn gk15<const M: usize>(a: f64, b: f64, f: &mut impl FnMut(f64) -> [f64; M]) -> ([f64; M], f64) {
    let half = 0.5 * (b - a);
    let mid = 0.5 * (a + b);
    let mut k = [0.0; M];
    let mut g = [0.0; M];
    for (i, (&x, &wk)) in GK15_NODES.iter().zip(&GK15_WEIGHTS).enumerate() {
        let points: &[f64] = if x == 0.0 { &[0.0] } else { &[-1.0, 1.0] };
        for &sign in points {
            let v = f(mid + sign * half * x);
            for m in 0..M {
                k[m] += wk * v[m];
                if i % 2 == 1 {
                    g[m] += G7_WEIGHTS[i / 2] * v[m];
                }
            }
        }
    }
    let mut err = 0.0f64;
    for m in 0..M {
        k[m] *= half;
        g[m] *= half;
        err = err.max((k[m] - g[m]).abs());
    }
    (k, err)
}

/// Most bisections of one [`adaptive_gauss_kronrod`] call.
const MAX_BISECTIONS: usize = 4000;

/// `∫_a^b f` for `M` integrands at once by globally adaptive Gauss–Kronrod (7/15): the
/// interval with the largest error estimate is bisected until the estimates sum to at most
/// `rel_tol · max_m |∫f_m|`, or to the rounding floor `1e-14 · max_m ∫|f_m|`, or for at most
/// 4000 bisections. Robust to endpoint singularities and kinks (it bisects towards them) and
/// slow: the converged reference of the tests, not a hot path. Allocates its intervals.
pub fn adaptive_gauss_kronrod<const M: usize>(
    a: f64,
    b: f64,
    rel_tol: f64,
    mut f: impl FnMut(f64) -> [f64; M],
) -> [f64; M] {
    /// One interval: its ends, estimates and error, ordered by error for the heap.
    struct Part<const M: usize> {
        lo: f64,
        hi: f64,
        value: [f64; M],
        err: f64,
    }
    impl<const M: usize> PartialEq for Part<M> {
        fn eq(&self, other: &Self) -> bool {
            self.err.total_cmp(&other.err).is_eq()
        }
    }
    impl<const M: usize> Eq for Part<M> {}
    impl<const M: usize> PartialOrd for Part<M> {
        fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
            Some(self.cmp(other))
        }
    }
    impl<const M: usize> Ord for Part<M> {
        fn cmp(&self, other: &Self) -> std::cmp::Ordering {
            self.err.total_cmp(&other.err)
        }
    }
    let mut total = [0.0; M];
    if b <= a {
        return total;
    }
    let mut eval = |lo: f64, hi: f64| {
        let (value, err) = gk15(lo, hi, &mut f);
        Part { lo, hi, value, err }
    };
    let size = |parts: &std::collections::BinaryHeap<Part<M>>| {
        let (mut sum, mut abs, mut err) = ([0.0; M], 0.0f64, 0.0);
        for p in parts {
            for (s, v) in sum.iter_mut().zip(&p.value) {
                *s += v;
            }
            abs += p.value.iter().fold(0.0f64, |acc, v| acc.max(v.abs()));
            err += p.err;
        }
        (sum, abs, err)
    };
    let mut parts = std::collections::BinaryHeap::new();
    parts.push(eval(a, b));
    let mut err = parts.peek().map_or(0.0, |p| p.err);
    let (mut sum, mut abs, _) = size(&parts);
    for k in 0..MAX_BISECTIONS {
        let target =
            (rel_tol * sum.iter().fold(0.0f64, |acc, v| acc.max(v.abs()))).max(1e-14 * abs);
        if err <= target {
            break;
        }
        let Some(worst) = parts.pop() else { break };
        let mid = 0.5 * (worst.lo + worst.hi);
        if !(mid > worst.lo && mid < worst.hi) {
            parts.push(worst);
            break;
        }
        let (left, right) = (eval(worst.lo, mid), eval(mid, worst.hi));
        err += left.err + right.err - worst.err;
        for (m, s) in sum.iter_mut().enumerate() {
            *s += left.value[m] + right.value[m] - worst.value[m];
        }
        parts.push(left);
        parts.push(right);
        // Re-add from scratch now and then, so that the running sums do not drift.
        if k % 64 == 63 {
            (sum, abs, err) = size(&parts);
        }
    }
    for p in &parts {
        for (t, v) in total.iter_mut().zip(&p.value) {
            *t += v;
        }
    }
    total
}

/// `(P_n(x), P_n'(x))` by the three-term recurrence.
fn legendre(n: usize, x: f64) -> (f64, f64) {
    let mut p0 = 1.0;
    let mut p1 = x;
    for k in 2..=n {
        let kf = k as f64;
        let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
        p0 = p1;
        p1 = p2;
    }
    if n == 0 {
        return (1.0, 0.0);
    }
    let d = n as f64 * (x * p1 - p0) / (x * x - 1.0);
    (p1, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_to_degree_2n_minus_1() {
        for n in [1usize, 2, 4, 8, 16, 48, 96] {
            let rule = GaussLegendre::new(n);
            for deg in 0..(2 * n) {
                let exact = if deg % 2 == 1 {
                    0.0
                } else {
                    2.0 / (deg as f64 + 1.0)
                };
                let got = rule.integrate(-1.0, 1.0, |x| x.powi(deg as i32));
                assert!(
                    (got - exact).abs() <= 1e-13,
                    "n = {n}, degree {deg}: {got} vs {exact}"
                );
            }
        }
    }

    #[test]
    fn endpoint_rule_absorbs_a_power_singularity() {
        // ∫_0^1 t^α (1 + t) dt = 1/(α+1) + 1/(α+2), for the exponents of the contact stresses.
        for alpha in [0.2f64, 0.5, 0.7, 0.97, 1.5] {
            let exact = 1.0 / (alpha + 1.0) + 1.0 / (alpha + 2.0);
            let rule = EndpointRule::new(12, 3);
            let got: f64 = rule
                .abscissae()
                .iter()
                .zip(rule.weights())
                .map(|(&t, &w)| w * t.powf(alpha) * (1.0 + t))
                .sum();
            assert!(
                (got / exact - 1.0).abs() < 1e-8,
                "alpha {alpha}: {got} vs {exact}"
            );
            // The plain rule of the same size is far off: the map is what converges.
            let plain = EndpointRule::new(12, 1);
            let got1: f64 = plain
                .abscissae()
                .iter()
                .zip(plain.weights())
                .map(|(&t, &w)| w * t.powf(alpha) * (1.0 + t))
                .sum();
            assert!((got1 / exact - 1.0).abs() > 1e-7, "alpha {alpha}");
        }
        let rule = EndpointRule::new(9, 3);
        assert!((rule.weights().iter().sum::<f64>() - 1.0).abs() < 1e-15);
        assert!(rule.abscissae().windows(2).all(|w| w[0] < w[1]));
    }

    #[test]
    fn gauss_kronrod_is_exact_to_degree_22_and_converges_on_singular_integrands() {
        // Kronrod 15 is exact to degree 22 and its Gauss 7 to degree 13, so one step of a
        // degree-13 polynomial reports no error and gets the integral exactly.
        for deg in 0..=22 {
            let exact = if deg % 2 == 1 {
                0.0
            } else {
                2.0 / (deg as f64 + 1.0)
            };
            let (v, err) = gk15(-1.0, 1.0, &mut |x: f64| [x.powi(deg)]);
            assert!(
                (v[0] - exact).abs() < 1e-14,
                "degree {deg}: {} vs {exact}",
                v[0]
            );
            if deg <= 13 {
                assert!(err < 1e-14, "degree {deg}: G7 differs by {err}");
            }
        }
        let v = adaptive_gauss_kronrod(0.0, 1.0, 1e-13, |t: f64| [t.powf(0.26), (t - 0.3).abs()]);
        assert!((v[0] - 1.0 / 1.26).abs() < 1e-12, "{}", v[0]);
        assert!((v[1] - (0.045 + 0.245)).abs() < 1e-12, "{}", v[1]);
    }

    #[test]
    fn nodes_are_exactly_symmetric_and_sorted() {
        for n in [4usize, 7, 48] {
            let rule = GaussLegendre::new(n);
            let x = rule.nodes();
            for i in 0..n {
                assert_eq!(x[i].abs().to_bits(), x[n - 1 - i].abs().to_bits());
                assert!(x[i] <= 0.0 || i >= n / 2);
            }
            assert!(x.windows(2).all(|w| w[0] < w[1]));
            assert!((rule.weights().iter().sum::<f64>() - 2.0).abs() < 1e-14);
        }
    }
}
