//! Bracketed root finding shared by the analyses: the Illinois (modified regula falsi) method
//! (Dowell & Jarratt 1971), used for the threshold speed and the contact-loss speed.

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
}
