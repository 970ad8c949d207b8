//! Golden-section search for the minimum of a unimodal function on an interval.

/// Point of `[a, b]` minimising the unimodal `h`, to a bracket of `rel_tol`·|b|
/// (at most 100 iterations); returns `(x, h(x))`.
pub fn minimize(h: impl Fn(f64) -> f64, mut a: f64, mut b: f64, rel_tol: f64) -> (f64, f64) {
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - ratio * (b - a), a + ratio * (b - a));
    let (mut hc, mut hd) = (h(c), h(d));
    for _ in 0..100 {
        if hc < hd {
            (b, d, hd) = (d, c, hc);
            c = b - ratio * (b - a);
            hc = h(c);
        } else {
            (a, c, hc) = (c, d, hd);
            d = a + ratio * (b - a);
            hd = h(d);
        }
        if b - a < rel_tol * b.abs() {
            break;
        }
    }
    if hc < hd { (c, hc) } else { (d, hd) }
}

#[cfg(test)]
mod tests {
    #[test]
    fn finds_the_vertex_of_a_parabola() {
        let (x, y) = super::minimize(|x| (x - 1.3).powi(2) + 2.0, 0.0, 4.0, 1e-12);
        assert!((x - 1.3).abs() < 1e-6 && (y - 2.0).abs() < 1e-12);
    }
}
