//! Test oracle: an independent event-driven RK4 integration of the two-mass equations of
//! motion (Eq. 6) as printed, with stick–slip switching, used to check the exact solver.
//! It shares no code with [`super::stick_slip`] or the elongation reduction.

use crate::physics::quarter::QuarterCase;
use std::f64::consts::TAU;

/// Two-mass state $(x_g, \dot x_g, x_a, \dot x_a)$.
pub type State4 = [f64; 4];

pub struct TwoMass {
    mg: f64,
    ma: f64,
    b: f64,
    k: f64,
    ff: f64,
    f: f64,
    w: f64,
}

#[derive(Clone, Copy, PartialEq, Debug)]
enum Mode {
    Slip(f64),
    Stick,
}

impl TwoMass {
    pub fn new(case: &QuarterCase) -> Self {
        Self {
            mg: case.model.gearbox_mass_kg / 4.0,
            ma: case.model.airframe_mass_kg / 4.0,
            b: case.point.inertance_kg,
            k: case.model.strut_stiffness_n_per_m,
            ff: case.point.friction_n,
            f: case.point.forcing_n / 4.0,
            w: TAU * case.point.excitation_hz,
        }
    }

    /// Accelerations $(\ddot x_g, \ddot x_a)$ from Eq. (6) in `mode`.
    fn accel(&self, t: f64, y: &State4, mode: Mode) -> (f64, f64) {
        let force = self.f * (self.w * t).sin();
        match mode {
            Mode::Stick => {
                let a = force / (self.mg + self.ma);
                (a, a)
            }
            Mode::Slip(s) => {
                let spring = self.k * (y[0] - y[2]);
                let r1 = force - spring - self.ff * s;
                let r2 = spring + self.ff * s;
                let (m11, m12, m22) = (self.mg + self.b, -self.b, self.ma + self.b);
                let det = m11 * m22 - m12 * m12;
                ((m22 * r1 - m12 * r2) / det, (-m12 * r1 + m11 * r2) / det)
            }
        }
    }

    fn rk4(&self, t: f64, y: &State4, h: f64, mode: Mode) -> State4 {
        let f = |t: f64, y: &State4| {
            let (ag, aa) = self.accel(t, y, mode);
            [y[1], ag, y[3], aa]
        };
        let add = |y: &State4, k: &State4, c: f64| [y[0] + c * k[0], y[1] + c * k[1], y[2] + c * k[2], y[3] + c * k[3]];
        let k1 = f(t, y);
        let k2 = f(t + 0.5 * h, &add(y, &k1, 0.5 * h));
        let k3 = f(t + 0.5 * h, &add(y, &k2, 0.5 * h));
        let k4 = f(t + h, &add(y, &k3, h));
        let mut out = *y;
        for i in 0..4 {
            out[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        out
    }

    /// Friction force needed to keep the terminals locked.
    fn holding(&self, t: f64, y: &State4) -> f64 {
        self.ma / (self.mg + self.ma) * self.f * (self.w * t).sin() - self.k * (y[0] - y[2])
    }

    fn mode_after_stop(&self, t: f64, y: &State4) -> Mode {
        let r = self.holding(t, y);
        if r.abs() <= self.ff { Mode::Stick } else { Mode::Slip(r.signum()) }
    }

    /// Switching function of `mode`: its sign change ends the mode.
    fn switch(&self, t: f64, y: &State4, mode: Mode) -> f64 {
        match mode {
            Mode::Slip(s) => s * (y[1] - y[3]),
            Mode::Stick => self.ff - self.holding(t, y).abs(),
        }
    }

    /// Integrate `n_cycles` periods from `y0` with `steps_per_cycle` RK4 steps, events
    /// located by bisection on the step length. Returns the airframe acceleration sampled
    /// at the grid of the last period (`steps_per_cycle` + 1 points) and the final state.
    pub fn integrate(&self, y0: State4, n_cycles: usize, steps_per_cycle: usize) -> (Vec<f64>, State4) {
        let h = TAU / self.w / steps_per_cycle as f64;
        let mut y = y0;
        let mut t = 0.0;
        let mut mode = if y[1] != y[3] { Mode::Slip((y[1] - y[3]).signum()) } else { self.mode_after_stop(0.0, &y) };
        let mut last = Vec::with_capacity(steps_per_cycle + 1);
        let last_start = (n_cycles - 1) * steps_per_cycle;
        if last_start == 0 {
            last.push(self.accel(0.0, &y, mode).1);
        }
        for step in 0..n_cycles * steps_per_cycle {
            let t_end = (step + 1) as f64 * h;
            while t < t_end {
                let dt = t_end - t;
                let trial = self.rk4(t, &y, dt, mode);
                if self.switch(t_end, &trial, mode) > 0.0 || dt < 1e-14 * h {
                    (t, y) = (t_end, trial);
                    break;
                }
                let (mut lo, mut hi) = (0.0, dt);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if self.switch(t + mid, &self.rk4(t, &y, mid, mode), mode) > 0.0 { lo = mid } else { hi = mid }
                }
                y = self.rk4(t, &y, hi, mode);
                t += hi;
                mode = match mode {
                    Mode::Slip(_) => {
                        let v = 0.5 * (y[1] + y[3]);
                        (y[1], y[3]) = (v, v);
                        self.mode_after_stop(t, &y)
                    }
                    Mode::Stick => Mode::Slip(self.holding(t, &y).signum()),
                };
            }
            if step + 1 >= last_start {
                last.push(self.accel(t, &y, mode).1);
            }
        }
        (last, y)
    }

    /// First-harmonic amplitude of samples over one period (trapezoid, periodic).
    pub fn first_harmonic(samples: &[f64]) -> f64 {
        let n = samples.len() - 1;
        let (mut re, mut im) = (0.0, 0.0);
        for (i, a) in samples[..n].iter().enumerate() {
            let phase = TAU * i as f64 / n as f64;
            re += a * phase.cos();
            im += a * phase.sin();
        }
        2.0 * (re * re + im * im).sqrt() / n as f64
    }

    /// Two-mass state with the given elongation state and the centre of mass on its
    /// periodic (drift-free) motion at $t = 0$.
    pub fn state_from_elongation(&self, z: f64, v: f64) -> State4 {
        let total = self.mg + self.ma;
        let vc = -self.f / (total * self.w);
        [self.ma / total * z, vc + self.ma / total * v, -self.mg / total * z, vc - self.mg / total * v]
    }
}
