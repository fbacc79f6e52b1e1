//! The figures of a wall's pressure history (seed 003 sections 5.1-5.5): the shock peak,
//! raw and low-passed at 1 MHz as the seed filters its tilt results, the shock duration
//! (how long the centre pressure stays above half the Hugoniot pressure), and the
//! steady-state pressure averaged over [T/3, 2T/3], T = length / speed.

// biquad 0.6 (0.5.0 put the cut-off a factor 4 low: its from_params divided f0 by 2 fs).
use biquad::{Biquad, Coefficients, DirectForm2Transposed, ToHertz, Type, Q_BUTTERWORTH_F64};

/// A second-order Butterworth low-pass run forward and backward (zero phase, fourth-order
/// roll-off), on the signal resampled to a uniform step (the smallest of the series, at
/// most 2000 samples per cut-off period). Returns (times, filtered values); the input
/// when it is too short or the cut-off is above the Nyquist frequency.
pub fn low_pass(t: &[f64], y: &[f64], cutoff_hz: f64) -> (Vec<f64>, Vec<f64>) {
    if t.len() < 4 || t.len() != y.len() {
        return (t.to_vec(), y.to_vec());
    }
    let span = t[t.len() - 1] - t[0];
    let min_dt = t
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|d| *d > 0.0)
        .fold(f64::INFINITY, f64::min);
    let dt = min_dt.max(1.0 / (2000.0 * cutoff_hz)).max(span / 1.0e6);
    let fs = 1.0 / dt;
    if span <= 0.0 || span.is_nan() || cutoff_hz >= 0.45 * fs {
        return (t.to_vec(), y.to_vec());
    }
    let n = (span / dt).floor() as usize + 1;
    let mut ts = Vec::with_capacity(n);
    let mut ys = Vec::with_capacity(n);
    let mut k = 0;
    for q in 0..n {
        let tq = t[0] + q as f64 * dt;
        while k + 2 < t.len() && t[k + 1] < tq {
            k += 1;
        }
        let f = if t[k + 1] > t[k] {
            ((tq - t[k]) / (t[k + 1] - t[k])).clamp(0.0, 1.0)
        } else {
            0.0
        };
        ts.push(tq);
        ys.push(y[k] + f * (y[k + 1] - y[k]));
    }
    let Ok(c) =
        Coefficients::<f64>::from_params(Type::LowPass, fs.hz(), cutoff_hz.hz(), Q_BUTTERWORTH_F64)
    else {
        return (t.to_vec(), y.to_vec());
    };
    // Forward, then backward; each pass starts from the signal's own end value (a wall
    // record starts at zero, so this is the physical initial state).
    let mut f = DirectForm2Transposed::<f64>::new(c);
    let first = ys[0];
    let mut out: Vec<f64> = ys.iter().map(|&v| f.run(v - first) + first).collect();
    let mut b = DirectForm2Transposed::<f64>::new(c);
    let last = out[out.len() - 1];
    for v in out.iter_mut().rev() {
        *v = b.run(*v - last) + last;
    }
    (ts, out)
}

/// (peak value, its time).
pub fn peak(t: &[f64], y: &[f64]) -> Option<(f64, f64)> {
    y.iter()
        .zip(t)
        .fold(None, |best: Option<(f64, f64)>, (&v, &tt)| match best {
            Some((b, _)) if b >= v => best,
            _ => Some((v, tt)),
        })
}

/// How long `y` stays at or above `level` from its first crossing: (start, end), the end
/// interpolated to where it drops below again (the series end when it never does).
pub fn duration_above(t: &[f64], y: &[f64], level: f64) -> Option<(f64, f64)> {
    let first = y.iter().position(|&v| v >= level)?;
    let cross = |k: usize| -> f64 {
        // Between k - 1 (above or at) and k (below).
        let (y0, y1) = (y[k - 1], y[k]);
        let f = if y0 != y1 {
            (y0 - level) / (y0 - y1)
        } else {
            0.0
        };
        t[k - 1] + f * (t[k] - t[k - 1])
    };
    let start = if first == 0 {
        t[0]
    } else {
        let (y0, y1) = (y[first - 1], y[first]);
        let f = (level - y0) / (y1 - y0);
        t[first - 1] + f * (t[first] - t[first - 1])
    };
    for k in first + 1..y.len() {
        if y[k] < level {
            return Some((start, cross(k)));
        }
    }
    Some((start, t[t.len() - 1]))
}

/// Time-weighted mean of `y` over [a, b] (trapezoids of the samples inside, with the
/// window ends interpolated); None when the series does not reach b.
pub fn window_mean(t: &[f64], y: &[f64], a: f64, b: f64) -> Option<f64> {
    if t.is_empty() || t[t.len() - 1] < b * (1.0 - 1e-9) || b <= a {
        return None;
    }
    let at = |x: f64| -> f64 {
        let k = t.partition_point(|&v| v < x).clamp(1, t.len() - 1);
        let (t0, t1) = (t[k - 1], t[k]);
        let f = if t1 > t0 {
            ((x - t0) / (t1 - t0)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        y[k - 1] + f * (y[k] - y[k - 1])
    };
    let mut pts: Vec<(f64, f64)> = vec![(a, at(a))];
    for (&tt, &v) in t.iter().zip(y) {
        if tt > a && tt < b {
            pts.push((tt, v));
        }
    }
    pts.push((b, at(b)));
    let integral: f64 = pts
        .windows(2)
        .map(|w| 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0))
        .sum();
    Some(integral / (b - a))
}

/// The relative drift over the steady window beyond which `hugoniot run` warns that the
/// window's mean is not a steady pressure. The centre cell of the V5 example (a 100 mm bird)
/// drifts by -19% over its [T/3, 2T/3] at 0.8 mm; that of the same bird 200 mm long, whose
/// window lies in its steady phase, by -0.3%.
pub const STEADY_DRIFT_WARN: f64 = 0.1;

/// How far a signal is from steady over a window: the means of its first and last thirds,
/// and their difference over the mean of the whole window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drift {
    pub first_third: f64,
    pub last_third: f64,
    /// (last_third - first_third) / |mean|; None when the mean is zero.
    pub relative: Option<f64>,
}

/// The [`Drift`] of `y` over [a, b] (each third a [`window_mean`]); None when the series
/// does not reach b. A steady signal has a relative drift near 0; the centre pressure of a
/// bird that is still settling, or already releasing, over [T/3, 2T/3] does not.
pub fn window_drift(t: &[f64], y: &[f64], a: f64, b: f64) -> Option<Drift> {
    let third = (b - a) / 3.0;
    let mean = window_mean(t, y, a, b)?;
    let first_third = window_mean(t, y, a, a + third)?;
    let last_third = window_mean(t, y, b - third, b)?;
    let relative = (mean != 0.0).then(|| (last_third - first_third) / mean.abs());
    Some(Drift {
        first_third,
        last_third,
        relative,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn low_pass_keeps_a_plateau_and_removes_fast_ringing() {
        // A 4 us pulse of 1 with a 20 MHz ripple of 0.5 on it, sampled at 10 ns.
        let t: Vec<f64> = (0..1001).map(|k| k as f64 * 1e-8).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&x| {
                if (1e-6..5e-6).contains(&x) {
                    1.0 + 0.5 * (2.0 * std::f64::consts::PI * 2e7 * x).sin()
                } else {
                    0.0
                }
            })
            .collect();
        let (tf, yf) = low_pass(&t, &y, 1e6);
        let mid = tf.iter().position(|&x| x >= 3e-6).unwrap();
        assert!((yf[mid] - 1.0).abs() < 0.01, "{}", yf[mid]);
        let (p, _) = peak(&tf, &yf).unwrap();
        assert!(p < 1.1, "ripple left: peak {p}");
        let (a, b) = duration_above(&tf, &yf, 0.5).unwrap();
        assert!(
            (a - 1e-6).abs() < 0.1e-6 && (b - 5e-6).abs() < 0.1e-6,
            "{a} {b}"
        );
    }

    #[test]
    fn duration_and_window_mean_of_a_ramp() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0];
        let y = [0.0, 2.0, 2.0, 2.0, 0.0];
        assert_eq!(duration_above(&t, &y, 1.0), Some((0.5, 3.5)));
        assert_eq!(window_mean(&t, &y, 1.0, 3.0), Some(2.0));
        assert_eq!(window_mean(&t, &y, 0.0, 2.0), Some(1.5));
        assert_eq!(window_mean(&t, &y, 1.0, 5.0), None);
        assert_eq!(peak(&t, &y), Some((2.0, 1.0)));
    }

    #[test]
    fn the_drift_of_a_ramp_and_of_a_constant() {
        // y = t on [0, 3]: thirds average 0.5 and 2.5, the window 1.5.
        let t = [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0];
        let d = window_drift(&t, &t, 0.0, 3.0).unwrap();
        assert!((d.first_third - 0.5).abs() < 1e-12, "{d:?}");
        assert!((d.last_third - 2.5).abs() < 1e-12, "{d:?}");
        assert!((d.relative.unwrap() - 2.0 / 1.5).abs() < 1e-12, "{d:?}");
        // A falling signal drifts negative, whatever its sign.
        let y: Vec<f64> = t.iter().map(|v| -1.0 - v).collect();
        let d = window_drift(&t, &y, 0.0, 3.0).unwrap();
        assert!((d.relative.unwrap() + 2.0 / 2.5).abs() < 1e-12, "{d:?}");
        let flat = [4.0; 7];
        let d = window_drift(&t, &flat, 1.0, 2.5).unwrap();
        assert_eq!(
            (d.first_third, d.last_third, d.relative),
            (4.0, 4.0, Some(0.0))
        );
        assert_eq!(
            window_drift(&t, &[0.0; 7], 0.0, 3.0).unwrap().relative,
            None
        );
        assert_eq!(window_drift(&t, &t, 1.0, 3.5), None);
    }
}
