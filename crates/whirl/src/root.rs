//! Bracketed root finding shared by the analyses: the Illinois (modified regula falsi) method
//! (Dowell & Jarratt 1971), used for the threshold speed, the contact-loss speed and the
//! half-power points of a response peak; and the bracketed maximum of Brent's method (Brent
//! 1973, ch. 5), used for the response peaks themselves.

/// Refine a sign change of `f` between `neg` (f ≤ 0) and `pos` (f > 0), given as
/// `(x, f(x))` and in either order on the line, until `done(neg, pos)` or `max_iter`
/// evaluations, or an exact zero. Returns the final `(neg, pos)` and the evaluations used.
pub fn illinois<E>(
    mut f: impl FnMut(f64) -> Result<f64, E>,
    neg: (f64, f64),
    pos: (f64, f64),
    done: impl Fn(f64, f64) -> bool,
    max_iter: usize,
) -> Result<((f64, f64), usize), E> {
    let ((mut a, mut fa), (mut b, mut fb)) = (neg, pos);
    let mut side = 0;
    let mut n = 0;
    while n < max_iter && !done(a, b) {
        let mut x = (a * fb - b * fa) / (fb - fa);
        if !(x > a.min(b) && x < a.max(b)) {
            x = 0.5 * (a + b);
        }
        let fx = f(x)?;
        n += 1;
        if fx > 0.0 {
            b = x;
            fb = fx;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        } else {
            a = x;
            fa = fx;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        }
        if fx == 0.0 {
            break;
        }
    }
    Ok(((a, b), n))
}

/// The maximum of `f` on `[a, c]` from an interior point `b` with `f(b)` at least the ends'
/// (given as `(x, f(x))`): Brent's method, parabolic interpolation through the three best points
/// with a golden-section step whenever the parabola would not shrink the bracket enough (Brent
/// 1973, ch. 5), until the bracket is within `tol · |x| + 1e-12` of the best point `x`. Returns
/// `(x, f(x))` and the evaluations used.
pub fn maximize<E>(mut f: impl FnMut(f64) -> Result<f64, E>, a: f64, best: (f64, f64), c: f64, tol: f64, max_iter: usize) -> Result<((f64, f64), usize), E> {
    const GOLD: f64 = 0.381_966_011_250_105_1;
    let (mut a, mut b) = (a.min(c), a.max(c));
    // minimize g = −f: x the best point, w the second best, v the previous w
    let (mut x, mut gx) = (best.0, -best.1);
    let (mut w, mut gw, mut v, mut gv) = (x, gx, x, gx);
    let (mut d, mut e) = (0.0f64, 0.0f64);
    let mut n = 0;
    while n < max_iter {
        let xm = 0.5 * (a + b);
        let tol1 = tol * x.abs() + 1e-12;
        let tol2 = 2.0 * tol1;
        if (x - xm).abs() <= tol2 - 0.5 * (b - a) {
            break;
        }
        let golden = |x: f64| if x >= xm { a - x } else { b - x };
        if e.abs() > tol1 {
            let r = (x - w) * (gx - gv);
            let q = (x - v) * (gx - gw);
            let mut p = (x - v) * q - (x - w) * r;
            let mut q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            let e_before = e;
            e = d;
            if p.abs() >= (0.5 * q * e_before).abs() || p <= q * (a - x) || p >= q * (b - x) {
                e = golden(x);
                d = GOLD * e;
            } else {
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = tol1.copysign(xm - x);
                }
            }
        } else {
            e = golden(x);
            d = GOLD * e;
        }
        let u = if d.abs() >= tol1 { x + d } else { x + tol1.copysign(d) };
        let gu = -f(u)?;
        n += 1;
        if gu <= gx {
            if u >= x {
                a = x;
            } else {
                b = x;
            }
            (v, gv, w, gw, x, gx) = (w, gw, x, gx, u, gu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if gu <= gw || w == x {
                (v, gv, w, gw) = (w, gw, u, gu);
            } else if gu <= gv || v == x || v == w {
                (v, gv) = (u, gu);
            }
        }
    }
    Ok(((x, -gx), n))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_root_of_a_cubic_from_either_side() {
        let f = |x: f64| Ok::<f64, ()>(x * x * x - 2.0);
        let ((a, b), n) = illinois(f, (0.0, -2.0), (2.0, 6.0), |a, b| (a - b).abs() < 1e-12, 200).unwrap();
        assert!((0.5 * (a + b) - 2f64.cbrt()).abs() < 1e-12 && n < 40);
        // decreasing function: the f ≤ 0 end lies to the right
        let g = |x: f64| Ok::<f64, ()>(2.0 - x * x * x);
        let ((a, _), _) = illinois(g, (2.0, -6.0), (0.0, 2.0), |a, b| (a - b).abs() < 1e-12, 200).unwrap();
        assert!((a - 2f64.cbrt()).abs() < 1e-12);
    }

    /// The maximum of a sharp resonance, 1/√((1 − r²)² + (2ζr)²) with ζ = 0.004, from a bracket
    /// 50 half-widths wide: at r = √(1 − 2ζ²), of height 1/(2ζ√(1 − ζ²)).
    #[test]
    fn maximize_finds_a_sharp_peak() {
        let z = 0.004;
        let f = |r: f64| -> Result<f64, ()> { Ok(1.0 / ((1.0 - r * r).powi(2) + (2.0 * z * r).powi(2)).sqrt()) };
        let ((x, fx), n) = maximize(f, 0.8, (1.02, f(1.02).unwrap()), 1.2, 1e-10, 200).unwrap();
        let want = (1.0 - 2.0 * z * z).sqrt();
        assert!((x - want).abs() < 1e-8, "{x} {want}");
        assert!((fx - 1.0 / (2.0 * z * (1.0 - z * z).sqrt())).abs() < 1e-9 * fx, "{fx}");
        assert!(n < 60, "{n} evaluations");
    }
}
