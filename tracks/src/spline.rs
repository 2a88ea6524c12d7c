//! A periodic interpolating cubic spline: C2 everywhere, through every control point.

/// A closed C2 cubic spline through points, parameterised by cumulative chord length.
#[derive(Debug, Clone)]
pub struct PeriodicSpline {
    /// Knot parameters t_0 = 0 < t_1 < ... < t_n = period.
    knots: Vec<f64>,
    /// Per coordinate, the values at the knots (n of them; periodic).
    values: Vec<Vec<f64>>,
    /// Per coordinate, the second derivatives at the knots.
    second: Vec<Vec<f64>>,
}

impl PeriodicSpline {
    /// Fits a spline through `points` (each of `dim` coordinates); the parameter spacing is the
    /// chord length of the first two coordinates. Needs at least 3 points, no two coincident.
    pub fn fit(points: &[Vec<f64>], dim: usize) -> Self {
        let n = points.len();
        let mut knots = Vec::with_capacity(n + 1);
        knots.push(0.0);
        for i in 0..n {
            let a = &points[i];
            let b = &points[(i + 1) % n];
            let h = (b[0] - a[0]).hypot(b[1] - a[1]).max(1e-9);
            knots.push(knots[i] + h);
        }
        let h: Vec<f64> = (0..n).map(|i| knots[i + 1] - knots[i]).collect();
        let mut values = Vec::with_capacity(dim);
        let mut second = Vec::with_capacity(dim);
        for d in 0..dim {
            let y: Vec<f64> = points.iter().map(|p| p[d]).collect();
            second.push(solve_periodic_second_derivatives(&h, &y));
            values.push(y);
        }
        PeriodicSpline {
            knots,
            values,
            second,
        }
    }

    /// The parameter period (total chord length).
    pub fn period(&self) -> f64 {
        *self.knots.last().unwrap()
    }

    /// Value and first and second derivatives of coordinate `d` at parameter `t` (the
    /// centreline samples through a [`SplineCursor`], which gives the same bits).
    #[cfg(test)]
    pub fn eval(&self, d: usize, t: f64) -> (f64, f64, f64) {
        let t = t.rem_euclid(self.period());
        self.eval_in(d, self.locate(t), t)
    }

    /// A cursor for parameters that mostly increase: it finds the knot interval by stepping on
    /// from the last one instead of searching, and gives the same intervals (and so the same
    /// bits) as `eval`.
    pub fn cursor(&self) -> SplineCursor<'_> {
        SplineCursor { spline: self, i: 0 }
    }

    /// The knot interval of `t` (in `[0, period)`): the last knot at or before `t`, at most
    /// n - 1.
    fn locate(&self, t: f64) -> usize {
        let n = self.knots.len() - 1;
        match self.knots.binary_search_by(|k| k.partial_cmp(&t).unwrap()) {
            Ok(i) => i.min(n - 1),
            Err(i) => i.saturating_sub(1).min(n - 1),
        }
    }

    /// Coordinate `d`'s cubic on knot interval `i`, at `t`.
    #[inline(always)]
    fn piece(&self, d: usize, i: usize, t: f64) -> Piece {
        let n = self.knots.len() - 1;
        let h = self.knots[i + 1] - self.knots[i];
        Piece {
            h,
            a: (self.knots[i + 1] - t) / h,
            b: (t - self.knots[i]) / h,
            y: [self.values[d][i], self.values[d][(i + 1) % n]],
            m: [self.second[d][i], self.second[d][(i + 1) % n]],
        }
    }

    #[inline(always)]
    fn eval_in(&self, d: usize, i: usize, t: f64) -> (f64, f64, f64) {
        let p = self.piece(d, i, t);
        let (h, a, b, [y0, y1], [m0, m1]) = (p.h, p.a, p.b, p.y, p.m);
        let dv =
            (y1 - y0) / h - (3.0 * a * a - 1.0) / 6.0 * h * m0 + (3.0 * b * b - 1.0) / 6.0 * h * m1;
        let ddv = a * m0 + b * m1;
        (p.value(), dv, ddv)
    }
}

/// One coordinate's cubic on one knot interval, at one parameter: the interval's length `h`,
/// the weights `a`, `b` of its two knots, and the values and second derivatives there.
struct Piece {
    h: f64,
    a: f64,
    b: f64,
    y: [f64; 2],
    m: [f64; 2],
}

impl Piece {
    #[inline(always)]
    fn value(&self) -> f64 {
        let (h, a, b, [y0, y1], [m0, m1]) = (self.h, self.a, self.b, self.y, self.m);
        a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0
    }
}

/// Evaluates a [`PeriodicSpline`] along parameters that mostly increase (see
/// [`PeriodicSpline::cursor`]).
pub struct SplineCursor<'a> {
    spline: &'a PeriodicSpline,
    /// The knot interval of the last parameter.
    i: usize,
}

impl SplineCursor<'_> {
    /// The interval of `t` (in `[0, period)`), stepping on from the last one; a parameter
    /// before it searches afresh. Knots increase strictly, so the last knot at or before `t`
    /// is the one the search finds.
    fn locate(&mut self, t: f64) -> usize {
        let knots = &self.spline.knots;
        let last = knots.len() - 2;
        if t < knots[self.i] {
            self.i = self.spline.locate(t);
            return self.i;
        }
        while self.i < last && knots[self.i + 1] <= t {
            self.i += 1;
        }
        self.i
    }

    /// Value and first and second derivatives of coordinate `d` at parameter `t`.
    pub fn eval(&mut self, d: usize, t: f64) -> (f64, f64, f64) {
        let t = t.rem_euclid(self.spline.period());
        let i = self.locate(t);
        self.spline.eval_in(d, i, t)
    }

    /// The values of coordinates 0 and 1 at parameter `t`: the same bits as `eval`'s values,
    /// without the derivatives.
    pub fn eval_xy(&mut self, t: f64) -> (f64, f64) {
        let t = t.rem_euclid(self.spline.period());
        let i = self.locate(t);
        (
            self.spline.piece(0, i, t).value(),
            self.spline.piece(1, i, t).value(),
        )
    }
}

/// Solves the cyclic tridiagonal system for the second derivatives of a periodic cubic spline
/// (Sherman-Morrison on the Thomas algorithm).
fn solve_periodic_second_derivatives(h: &[f64], y: &[f64]) -> Vec<f64> {
    let n = y.len();
    // Row i couples M_{i-1}, M_i, M_{i+1} (indices mod n), with h_{i-1} before knot i.
    let mut a = vec![0.0; n]; // sub-diagonal
    let mut b = vec![0.0; n]; // diagonal
    let mut c = vec![0.0; n]; // super-diagonal
    let mut r = vec![0.0; n];
    for i in 0..n {
        let hp = h[(i + n - 1) % n];
        let hn = h[i];
        a[i] = hp / 6.0;
        b[i] = (hp + hn) / 3.0;
        c[i] = hn / 6.0;
        r[i] = (y[(i + 1) % n] - y[i]) / hn - (y[i] - y[(i + n - 1) % n]) / hp;
    }
    let alpha = c[n - 1]; // bottom-left corner
    let beta = a[0]; // top-right corner
    let gamma = -b[0];
    let mut bb = b.clone();
    bb[0] = b[0] - gamma;
    bb[n - 1] = b[n - 1] - alpha * beta / gamma;
    let x = thomas(&a, &bb, &c, &r);
    let mut u = vec![0.0; n];
    u[0] = gamma;
    u[n - 1] = alpha;
    let z = thomas(&a, &bb, &c, &u);
    let fact = (x[0] + beta * x[n - 1] / gamma) / (1.0 + z[0] + beta * z[n - 1] / gamma);
    x.iter().zip(&z).map(|(xi, zi)| xi - fact * zi).collect()
}

fn thomas(a: &[f64], b: &[f64], c: &[f64], r: &[f64]) -> Vec<f64> {
    let n = b.len();
    let mut cp = vec![0.0; n];
    let mut dp = vec![0.0; n];
    cp[0] = c[0] / b[0];
    dp[0] = r[0] / b[0];
    for i in 1..n {
        let m = b[i] - a[i] * cp[i - 1];
        cp[i] = c[i] / m;
        dp[i] = (r[i] - a[i] * dp[i - 1]) / m;
    }
    let mut x = vec![0.0; n];
    x[n - 1] = dp[n - 1];
    for i in (0..n - 1).rev() {
        x[i] = dp[i] - cp[i] * x[i + 1];
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_is_c2_at_knots() {
        let pts: Vec<Vec<f64>> = (0..8)
            .map(|i| {
                let a = i as f64 / 8.0 * std::f64::consts::TAU;
                vec![5.0 * a.cos(), 3.0 * a.sin()]
            })
            .collect();
        let s = PeriodicSpline::fit(&pts, 2);
        for (i, p) in pts.iter().enumerate() {
            let t = s.knots[i];
            assert!((s.eval(0, t).0 - p[0]).abs() < 1e-9);
            assert!((s.eval(1, t).0 - p[1]).abs() < 1e-9);
            // Continuity of first and second derivatives across the knot.
            let e = 1e-7;
            let (_, d0, dd0) = s.eval(0, t - e);
            let (_, d1, dd1) = s.eval(0, t + e);
            assert!((d0 - d1).abs() < 1e-5, "first derivative jumps at knot {i}");
            assert!(
                (dd0 - dd1).abs() < 1e-4,
                "second derivative jumps at knot {i}"
            );
        }
    }

    /// The cursor finds the interval the search finds, so its values are the same bits, for
    /// parameters that increase through every knot (including exactly on knots), jump back, and
    /// wrap past the period.
    #[test]
    fn the_cursor_gives_the_bits_of_the_search() {
        let pts: Vec<Vec<f64>> = (0..11)
            .map(|i| {
                let a = i as f64 / 11.0 * std::f64::consts::TAU;
                let r = 10.0 + 3.0 * (3.0 * a).sin();
                vec![r * a.cos(), 0.7 * r * a.sin(), 3.0 + (2.0 * a).cos()]
            })
            .collect();
        let s = PeriodicSpline::fit(&pts, 3);
        let p = s.period();
        let mut ts: Vec<f64> = (0..=997).map(|k| p * k as f64 / 997.0).collect();
        ts.extend(s.knots.iter().copied());
        ts.extend([0.3 * p, 0.1 * p, 1.7 * p, -0.2 * p, p]);
        let mut cursor = s.cursor();
        for &t in &ts {
            for d in 0..3 {
                let (a, b) = (cursor.eval(d, t), s.eval(d, t));
                assert_eq!(
                    [a.0, a.1, a.2].map(f64::to_bits),
                    [b.0, b.1, b.2].map(f64::to_bits),
                    "coordinate {d} at {t}"
                );
            }
            let (x, y) = cursor.eval_xy(t);
            assert_eq!(x.to_bits(), s.eval(0, t).0.to_bits(), "x at {t}");
            assert_eq!(y.to_bits(), s.eval(1, t).0.to_bits(), "y at {t}");
        }
    }
}
