//! The balance equations, their Jacobian and the Newton solve.

use super::aft::{add_phase_derivative, FourierGrid};
use super::{not_converged, BalanceCycle, BalanceSettings, Unknowns};
use crate::error::{invalid, Result};
use crate::flutter::harmonic_balance::{FlutterModel, HarmonicBalancePoint};
use crate::flutter::time_domain::{index::*, TimeDomainModel, STATES};
use faer::linalg::solvers::Solve;
use faer::Mat;

/// Relative step of the speed parameter in the Jacobian's speed column (forward difference:
/// the model's dependence on the speed is smooth, through `kα²` and the filters' constant).
const K_ALPHA_STEP: f64 = 1e-7;

/// How many times a full Newton step must cut the residual for its factored Jacobian to be
/// kept for the next step.
const CHORD_CONTRACTION: f64 = 8.0;

/// Modal states: the motion a driven solve holds.
const MODAL_STATES: usize = 4;

/// The balance of one model at a variable speed, with its grid and work buffers.
pub(crate) struct Balance {
    model: TimeDomainModel,
    grid: FourierGrid,
    states: usize,
    samples: Vec<f64>,
    rates: Vec<f64>,
    mean_filter_periods: f64,
    /// Work buffers of the Jacobian: every sample's, the samples of the entries that change
    /// packed, their harmonic blocks, and the equations' Jacobian (row-major).
    sampled: Vec<crate::flutter::time_domain::Jacobian>,
    packed: Vec<f64>,
    blocks: Vec<f64>,
    jacobian: Vec<f64>,
}

impl Balance {
    /// The balance of `equations` at `speed_mps` with the harmonics and grid of `settings`.
    pub(crate) fn new(
        equations: &FlutterModel,
        speed_mps: f64,
        settings: &BalanceSettings,
    ) -> Result<Self> {
        let model = TimeDomainModel::new(
            equations.clone(),
            speed_mps,
            equations.aero.r_mode,
            settings.mean_filter_periods,
        )?;
        let states = model.moving_states();
        let grid = FourierGrid::new(settings.harmonics, settings.samples());
        let n = grid.samples() * states;
        Ok(Self {
            model,
            grid,
            states,
            samples: vec![0.0; n],
            rates: vec![0.0; n],
            mean_filter_periods: settings.mean_filter_periods,
            sampled: Vec::new(),
            packed: Vec::new(),
            blocks: Vec::new(),
            jacobian: Vec::new(),
        })
    }

    fn width(&self) -> usize {
        self.grid.width()
    }

    /// Length of the coefficient part of the unknowns.
    fn coefficient_count(&self) -> usize {
        self.states * self.width()
    }

    /// The model at the speed parameter `k_alpha`, rebuilt when it has moved.
    fn set_k_alpha(&mut self, k_alpha: f64) -> Result<()> {
        if k_alpha.to_bits() == self.model.torsion_reduced_frequency().to_bits() {
            return Ok(());
        }
        if !(k_alpha.is_finite() && k_alpha > 0.0) {
            return Err(invalid(
                "k_alpha",
                k_alpha,
                "the speed left the positive range",
            ));
        }
        let eq = &self.model.equations;
        let speed = eq.omega_alpha * eq.semichord / k_alpha;
        self.model = TimeDomainModel::new(
            eq.clone(),
            speed,
            self.model.r_mode,
            self.mean_filter_periods,
        )?;
        Ok(())
    }

    /// The unknowns `[coefficients, k, kα]` of the thesis point's modal motion, the other
    /// states zero (a driven solve finds them).
    pub(crate) fn start_from_point(&self, point: &HarmonicBalancePoint) -> Vec<f64> {
        let w = self.width();
        let mut z = vec![0.0; self.coefficient_count() + 2];
        let [q1o, q2o, q1s, q1c, ka, k] = point.x;
        let q2s = point.q2s;
        let mut set = |state: usize, c: [f64; 3]| z[state * w..state * w + 3].copy_from_slice(&c);
        set(Q1, [q1o, q1c, q1s]);
        set(Q2, [q2o, 0.0, q2s]);
        set(Q1_RATE, [0.0, k * q1s, -k * q1c]);
        set(Q2_RATE, [0.0, k * q2s, 0.0]);
        let m = self.coefficient_count();
        z[m] = k;
        z[m + 1] = ka;
        z
    }

    /// The state at sample `j` of the sampled states.
    fn sample_state(&self, j: usize) -> [f64; STATES] {
        let nt = self.grid.samples();
        std::array::from_fn(|i| {
            if i < self.states {
                self.samples[i * nt + j]
            } else {
                0.0
            }
        })
    }

    /// `k dY/dθ - F(Y)`: the balance of every moving state's harmonics.
    fn balance_residual(&mut self, y: &[f64], k: f64) -> Vec<f64> {
        let (n, nt, w) = (self.states, self.grid.samples(), self.width());
        self.grid.to_samples(y, &mut self.samples);
        for j in 0..nt {
            let d = self.model.derivatives(&self.sample_state(j));
            for (i, v) in d.iter().take(n).enumerate() {
                self.rates[i * nt + j] = *v;
            }
        }
        let mut r = vec![0.0; n * w];
        self.grid.to_coefficients(&self.rates, &mut r);
        for v in &mut r {
            *v = -*v;
        }
        for (c, out) in y.chunks_exact(w).zip(r.chunks_exact_mut(w)) {
            add_phase_derivative(c, k, out);
        }
        r
    }

    /// `∂(k dY/dθ - F)/∂Y`: the negative of Hill's matrix, into `out` (row-major, `stride`
    /// columns, rows and columns `0..n (2H + 1)`; the caller has zeroed them). With
    /// `cell_averages`, the Jacobian at a sample whose cell a break of the static curves
    /// crosses is its average over the cell ([`Balance::cell_average_jacobian`]), not its value
    /// at the sample.
    fn fill_balance_jacobian(
        &mut self,
        y: &[f64],
        k: f64,
        cell_averages: bool,
        out: &mut [f64],
        stride: usize,
    ) {
        let (n, w) = (self.states, self.width());
        let varying = self.sample_jacobians(y, cell_averages);
        let jacobians = std::mem::take(&mut self.sampled);
        let first = jacobians[0];
        let mut moving = Vec::new();
        for r in 0..n {
            for c in 0..n {
                if varying[r][c] {
                    moving.push((r, c));
                } else if first[r][c] != 0.0 {
                    for a in 0..w {
                        out[(r * w + a) * stride + c * w + a] = -first[r][c];
                    }
                }
            }
        }
        let mut packed = std::mem::take(&mut self.packed);
        packed.clear();
        for &(r, c) in &moving {
            packed.extend(jacobians.iter().map(|jac| jac[r][c]));
        }
        let mut blocks = std::mem::take(&mut self.blocks);
        blocks.resize(moving.len() * w * w, 0.0);
        self.grid.operator_blocks(&packed, &mut blocks);
        for ((r, c), b) in moving.iter().zip(blocks.chunks_exact(w * w)) {
            for a in 0..w {
                let row = &mut out[(r * w + a) * stride + c * w..][..w];
                for (o, v) in row.iter_mut().zip(&b[a * w..(a + 1) * w]) {
                    *o = -v;
                }
            }
        }
        for r in 0..n {
            for h in 1..=self.grid.harmonics() {
                let (ic, is) = (r * w + 2 * h - 1, r * w + 2 * h);
                let kh = k * h as f64;
                out[ic * stride + is] += kh;
                out[is * stride + ic] -= kh;
            }
        }
        self.sampled = jacobians;
        self.packed = packed;
        self.blocks = blocks;
    }

    /// The Jacobian of the right-hand side at every sample of the cycle `y` (cell averages
    /// with `cell_averages`) into the work buffer `sampled`, and which entries change along
    /// the cycle.
    fn sample_jacobians(&mut self, y: &[f64], cell_averages: bool) -> [[bool; STATES]; STATES] {
        let nt = self.grid.samples();
        self.grid.to_samples(y, &mut self.samples);
        let angles: Vec<f64> = if cell_averages {
            (0..nt)
                .map(|j| self.model.stall_station_angle(&self.sample_state(j)))
                .collect()
        } else {
            Vec::new()
        };
        let mut varying = [[false; STATES]; STATES];
        let mut jacobians = std::mem::take(&mut self.sampled);
        jacobians.clear();
        for j in 0..nt {
            let state = self.sample_state(j);
            let jac = if cell_averages {
                self.cell_average_jacobian(&state, &angles, j)
            } else {
                self.model.jacobian(&state)
            };
            if let Some(first) = jacobians.first() {
                for ((v, a), b) in varying.iter_mut().zip(&jac).zip(first) {
                    for ((v, x), y) in v.iter_mut().zip(a).zip(b) {
                        *v |= x.to_bits() != y.to_bits();
                    }
                }
            }
            jacobians.push(jac);
        }
        self.sampled = jacobians;
        varying
    }

    /// The Jacobian at sample `j` (state `state`) averaged over its cell
    /// `[θ_j - Δ/2, θ_j + Δ/2]`: the slopes of the static curves jump where the angle crosses
    /// a break, and a sample stands for its whole cell in the transform, so the value at the
    /// sample puts the jump anywhere in the cell (an error of the order of the grid's step in
    /// the Floquet exponents); the average puts it where the angle, linear between the
    /// cell's edges and its sample, crosses the break (an error of the step's square). The
    /// Jacobian is affine in the slopes, so the average is the sum of the Jacobians at the
    /// sample with each piece's slopes, weighted by the share of the cell on that piece.
    fn cell_average_jacobian(
        &self,
        state: &[f64; STATES],
        angles: &[f64],
        j: usize,
    ) -> crate::flutter::time_domain::Jacobian {
        let nt = angles.len();
        let here = angles[j];
        let before = 0.5 * (angles[(j + nt - 1) % nt] + here);
        let after = 0.5 * (angles[(j + 1) % nt] + here);
        // The angle along the cell, s in [0, 1]: linear from `before` to `here` to `after`.
        let angle_at = |s: f64| {
            if s <= 0.5 {
                before + (here - before) * 2.0 * s
            } else {
                here + (after - here) * (2.0 * s - 1.0)
            }
        };
        let mut cuts = vec![0.0, 1.0];
        for &b in self.model.break_angles() {
            for (a0, a1, s0) in [(before, here, 0.0), (here, after, 0.5)] {
                if (a0 - b) * (a1 - b) < 0.0 {
                    cuts.push(s0 + 0.5 * (b - a0) / (a1 - a0));
                }
            }
        }
        if cuts.len() == 2 {
            return self.model.jacobian(state);
        }
        cuts.sort_by(f64::total_cmp);
        let mut sum = [[0.0; STATES]; STATES];
        for pair in cuts.windows(2) {
            let share = pair[1] - pair[0];
            if share <= 0.0 {
                continue;
            }
            let piece = self
                .model
                .jacobian_with_slopes_at(state, angle_at(0.5 * (pair[0] + pair[1])));
            for (row, p) in sum.iter_mut().zip(&piece) {
                for (v, x) in row.iter_mut().zip(p) {
                    *v += share * x;
                }
            }
        }
        sum
    }

    /// The stall-station angle's first cosine and sine coefficients, with their gradients
    /// in the coefficients (as `(state, coefficient, weight)`).
    fn first_harmonic_angle(&self, y: &[f64]) -> ([f64; 2], [[(usize, f64); 3]; 2]) {
        let w = self.width();
        let (ph, pa) = self.model.equations.modes_at_stall;
        let weights = [(Q2, 0.5 * pa), (Q1_RATE, -ph), (Q2_RATE, -0.25 * pa)];
        let grad = |c: usize| weights.map(|(s, wt)| (s * w + c, wt));
        let value = |c: usize| weights.iter().map(|(s, wt)| wt * y[s * w + c]).sum();
        ([value(1), value(2)], [grad(1), grad(2)])
    }

    /// The stall-station angle's mean and first-harmonic amplitude, radians.
    pub(crate) fn mean_and_amplitude(&self, y: &[f64]) -> (f64, f64) {
        let w = self.width();
        let (ph, pa) = self.model.equations.modes_at_stall;
        let mean = self.model.equations.root_angle_rad + 0.5 * pa * y[Q2 * w]
            - ph * y[Q1_RATE * w]
            - 0.25 * pa * y[Q2_RATE * w];
        let ([c, s], _) = self.first_harmonic_angle(y);
        (mean, c.hypot(s))
    }

    /// The equations at `z`: the balance, the phase condition, and the member's condition.
    fn equations(&mut self, z: &[f64], unknowns: Unknowns) -> Result<Vec<f64>> {
        let m = self.coefficient_count();
        self.set_k_alpha(z[m + 1])?;
        let (y, k) = (&z[..m], z[m]);
        let mut e = self.balance_residual(y, k);
        e.push(y[Q2 * self.width() + 1]);
        e.push(match unknowns {
            Unknowns::AtAmplitude(a) => self.mean_and_amplitude(y).1 - a,
            _ => 0.0,
        });
        Ok(e)
    }

    /// The Jacobian of [`Balance::equations`] at `z` (full: every row and column) into the
    /// work buffer `jacobian` (row-major, `m + 2` columns).
    fn equations_jacobian(&mut self, z: &[f64], unknowns: Unknowns) -> Result<()> {
        let (m, w) = (self.coefficient_count(), self.width());
        let stride = m + 2;
        let (y, k) = (&z[..m], z[m]);
        let mut j = std::mem::take(&mut self.jacobian);
        j.clear();
        j.resize(stride * stride, 0.0);
        self.fill_balance_jacobian(y, k, false, &mut j, stride);
        // ∂/∂k: dY/dθ.
        let mut dy = vec![0.0; m];
        for (c, out) in y.chunks_exact(w).zip(dy.chunks_exact_mut(w)) {
            add_phase_derivative(c, 1.0, out);
        }
        for (i, v) in dy.iter().enumerate() {
            j[i * stride + m] = *v;
        }
        j[m * stride + Q2 * w + 1] = 1.0;
        if let Unknowns::AtAmplitude(_) = unknowns {
            let ka = z[m + 1];
            let step = K_ALPHA_STEP * ka;
            let base = self.balance_residual(y, k);
            // The model at the moved speed, then the model at the iterate's back (kept, not
            // built again).
            let at_iterate = self.model.clone();
            self.set_k_alpha(ka + step)?;
            let moved = self.balance_residual(y, k);
            self.model = at_iterate;
            for i in 0..m {
                j[i * stride + m + 1] = (moved[i] - base[i]) / step;
            }
            let ([c, s], [gc, gs]) = self.first_harmonic_angle(y);
            let amp = c.hypot(s).max(f64::MIN_POSITIVE);
            for ((ic, wc), (is, ws)) in gc.iter().zip(&gs) {
                j[(m + 1) * stride + *ic] += wc * c / amp;
                j[(m + 1) * stride + *is] += ws * s / amp;
            }
        }
        self.jacobian = j;
        Ok(())
    }

    /// The indices of the unknowns moved (and equations solved) by `unknowns`.
    fn selection(&self, unknowns: Unknowns) -> Vec<usize> {
        let m = self.coefficient_count();
        match unknowns {
            Unknowns::Driven => (MODAL_STATES * self.width()..m).collect(),
            Unknowns::AtSpeed => (0..=m).collect(),
            Unknowns::AtAmplitude(_) => (0..m + 2).collect(),
        }
    }

    /// Newton's method with backtracking on `z` for `unknowns`: the iterations used. The
    /// factored Jacobian is kept for the next iteration while a full step cut the residual
    /// at least [`CHORD_CONTRACTION`]-fold (the chord method: a residual and a solve, not a
    /// Jacobian and a factorisation), and taken anew at the iterate otherwise.
    pub(crate) fn solve(
        &mut self,
        z: &mut [f64],
        unknowns: Unknowns,
        settings: &BalanceSettings,
    ) -> Result<usize> {
        let sel = self.selection(unknowns);
        let m = self.coefficient_count();
        let norm = |e: &[f64]| sel.iter().map(|&i| e[i] * e[i]).sum::<f64>().sqrt();
        let mut e = self.equations(z, unknowns)?;
        let mut residual = f64::INFINITY;
        let mut factored: Option<faer::linalg::solvers::PartialPivLu<f64>> = None;
        for iteration in 0..=settings.max_iterations {
            let scale = z[..m].iter().fold(1.0_f64, |a, v| a.max(v.abs()));
            residual = sel.iter().fold(0.0_f64, |a, &i| a.max(e[i].abs()));
            if residual <= settings.tolerance * scale {
                return Ok(iteration);
            }
            if iteration == settings.max_iterations || !residual.is_finite() {
                break;
            }
            let lu = match factored.take() {
                Some(lu) => lu,
                None => {
                    self.equations_jacobian(z, unknowns)?;
                    let (full, stride) = (&self.jacobian, m + 2);
                    Mat::from_fn(sel.len(), sel.len(), |r, c| full[sel[r] * stride + sel[c]])
                        .partial_piv_lu()
                }
            };
            let rhs = Mat::from_fn(sel.len(), 1, |r, _| -e[sel[r]]);
            let step = lu.solve(&rhs);
            if (0..sel.len()).any(|r| !step[(r, 0)].is_finite()) {
                break;
            }
            let before = norm(&e);
            let (mut t, mut halvings) = (1.0, 0);
            loop {
                let mut trial = z.to_vec();
                for (r, &i) in sel.iter().enumerate() {
                    trial[i] += t * step[(r, 0)];
                }
                let tried = self.equations(&trial, unknowns);
                let accept = match &tried {
                    Ok(et) => norm(et) < before || t < 1.0 / 64.0,
                    Err(_) => false,
                };
                if accept {
                    z.copy_from_slice(&trial);
                    e = tried?;
                    if halvings == 0 && norm(&e) * CHORD_CONTRACTION <= before {
                        factored = Some(lu);
                    }
                    break;
                }
                t *= 0.5;
                halvings += 1;
                if t < 1.0 / 128.0 {
                    return Err(not_converged(self.model.speed_mps, iteration + 1, residual));
                }
            }
        }
        Err(not_converged(
            self.model.speed_mps,
            settings.max_iterations,
            residual,
        ))
    }

    /// The cycle at the converged unknowns `z`.
    pub(crate) fn cycle(&mut self, z: &[f64], iterations: usize) -> Result<BalanceCycle> {
        let m = self.coefficient_count();
        let (k, ka) = (z[m], z[m + 1]);
        self.set_k_alpha(ka)?;
        let r = self.balance_residual(&z[..m], k);
        let (mean, amplitude) = self.mean_and_amplitude(&z[..m]);
        let speed = self.model.speed_mps;
        Ok(BalanceCycle {
            harmonics: self.grid.harmonics(),
            states: self.states,
            coefficients: z[..m].to_vec(),
            reduced_frequency: k,
            k_alpha: ka,
            speed_mps: speed,
            frequency_hz: k / self.model.seconds_per_tau() / std::f64::consts::TAU,
            mean_angle_deg: mean.to_degrees(),
            amplitude_deg: amplitude.to_degrees(),
            residual: r.iter().fold(0.0, |a: f64, v| a.max(v.abs())),
            iterations,
        })
    }

    /// Hill's matrix at the converged cycle `cycle` (at this balance's speed).
    pub(crate) fn hill_matrix(&mut self, cycle: &BalanceCycle) -> Result<Mat<f64>> {
        self.set_k_alpha(cycle.k_alpha)?;
        let size = self.coefficient_count();
        let mut flat = vec![0.0; size * size];
        self.fill_balance_jacobian(
            &cycle.coefficients,
            cycle.reduced_frequency,
            true,
            &mut flat,
            size,
        );
        Ok(Mat::from_fn(size, size, |r, c| -flat[r * size + c]))
    }
}
