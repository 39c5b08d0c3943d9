//! Pseudo-arclength continuation of a solution branch `F(y) = 0`, `F: R^N -> R^(N-1)`: the
//! predictor along a direction, the bordered corrector, the step-length control and the
//! driver [`follow`] that both flutter continuations (in amplitude and in root angle) run, each
//! a [`Continuation`] that supplies its direction, corrector and ends.
//!
//! The method is Keller's (H. B. Keller, "Numerical solution of bifurcation and nonlinear
//! eigenvalue problems", in *Applications of Bifurcation Theory*, 1977): from the current point
//! `y_c` and a unit direction `t`, predict `y_p = y_c + h t`, then correct by Newton on the
//! bordered system `F(y) = 0`, `t · (y - y_p) = 0`, whose Jacobian `[F'(y); tᵀ]` stays regular
//! through a fold where `F'` alone loses rank in the parameter (E. L. Allgower and K. Georg,
//! *Introduction to Numerical Continuation Methods*, SIAM 2003, §§2.2-2.3). The step is halved
//! when the corrector fails and doubled back, up to its largest, after each success (the
//! simplest of their step-length rules, §6.1).

use super::newton::{chord_newton, NewtonEnd, NewtonFailure, NewtonSettings};
use super::small_lu::SmallLu;

/// Newton on the bordered system `F(y) = 0`, `direction · (y - predictor) = 0` from
/// `predictor`. `equations(y)` holds the `N - 1` equations of `F` in its first `N - 1` entries
/// and `jacobian(y)` their rows in its first `N - 1` rows (the last entry and row, which the
/// arclength condition takes, are overwritten); trial points must be `admissible`.
pub fn bordered_newton<const N: usize>(
    predictor: [f64; N],
    direction: &[f64; N],
    equations: impl Fn(&[f64; N]) -> [f64; N],
    jacobian: impl Fn(&[f64; N]) -> [[f64; N]; N],
    admissible: impl Fn(&[f64; N]) -> bool,
    newton: NewtonSettings,
) -> Result<NewtonEnd<N>, (NewtonFailure, NewtonEnd<N>)> {
    let residual = |y: &[f64; N]| {
        let mut r = equations(y);
        r[N - 1] = (0..N).map(|i| direction[i] * (y[i] - predictor[i])).sum();
        r
    };
    let bordered = |y: &[f64; N]| {
        let mut j = jacobian(y);
        j[N - 1] = *direction;
        j
    };
    chord_newton(predictor, residual, bordered, admissible, newton, &mut None)
}

/// The unit tangent of the branch at a point: the solution `τ` of `[F'(y); orientᵀ] τ = e_N`,
/// normalised, so that it lies in the null space of `F'` and points along `orient` (a secant
/// of the branch, say). `jacobian` holds the rows of `F'` in its first `N - 1` rows (the last
/// is overwritten). `None` when the bordered matrix is singular.
pub fn branch_tangent<const N: usize>(
    jacobian: [[f64; N]; N],
    orient: &[f64; N],
) -> Option<[f64; N]> {
    let mut j = jacobian;
    j[N - 1] = *orient;
    let mut e = [0.0; N];
    e[N - 1] = 1.0;
    let tau = SmallLu::new(j)?.solve(e);
    let n = norm(&tau);
    (n.is_finite() && n > 0.0).then(|| tau.map(|v| v / n))
}

/// What one attempted step did.
#[derive(Debug, Clone, PartialEq)]
pub enum ArclengthStep<const N: usize, E> {
    /// The corrector converged: the branch moved from `from` to the new current point.
    Accepted {
        /// The point the step started from (now the previous point).
        from: [f64; N],
    },
    /// The corrector failed and the step was halved: try again.
    Shortened,
    /// The corrector failed at the shortest step allowed: its error.
    GaveUp(E),
}

/// The state of a pseudo-arclength continuation: the last two points of the branch and the
/// step-length control (halve on failure, up to `max_halvings` times in a row; after a
/// success, double the step that worked, up to the largest).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arclength<const N: usize> {
    /// The point before the current one.
    pub previous: [f64; N],
    /// The current point of the branch.
    pub current: [f64; N],
    step: f64,
    max_step: f64,
    halvings: usize,
    max_halvings: usize,
}

impl<const N: usize> Arclength<N> {
    /// A continuation from two points of the branch, its first step `step` (in the norm of
    /// `y`) and its largest `max_step`, shortened at most `max_halvings` times in a row.
    pub fn new(
        previous: [f64; N],
        current: [f64; N],
        step: f64,
        max_step: f64,
        max_halvings: usize,
    ) -> Self {
        Self {
            previous,
            current,
            step,
            max_step,
            halvings: 0,
            max_halvings,
        }
    }

    /// The unit secant from the previous point to the current one; `None` when they coincide.
    pub fn secant(&self) -> Option<[f64; N]> {
        let d: [f64; N] = std::array::from_fn(|i| self.current[i] - self.previous[i]);
        let n = norm(&d);
        (n != 0.0).then(|| d.map(|v| v / n))
    }

    /// The step length the next attempt takes (before any limit the caller sets on it).
    pub fn step_length(&self) -> f64 {
        self.step
    }

    /// One attempted step along the unit `direction`, its length the current step or `limit`
    /// when shorter: `corrector` takes the predictor and the step length and returns the
    /// corrected point or its error. On success the branch advances (the current point
    /// becomes the previous one) and the next step is twice this one, up to the largest; on
    /// failure the step is halved, and after `max_halvings` halvings in a row the error is
    /// given back.
    pub fn step<E>(
        &mut self,
        direction: &[f64; N],
        limit: f64,
        corrector: impl FnOnce(&[f64; N], f64) -> Result<[f64; N], E>,
    ) -> ArclengthStep<N, E> {
        let h = self.step.min(limit);
        let predictor: [f64; N] = std::array::from_fn(|i| self.current[i] + h * direction[i]);
        match corrector(&predictor, h) {
            Ok(y) => {
                let from = self.current;
                self.previous = from;
                self.current = y;
                self.halvings = self.halvings.saturating_sub(1);
                self.step = (2.0 * h).min(self.max_step);
                ArclengthStep::Accepted { from }
            }
            Err(e) if self.halvings >= self.max_halvings => ArclengthStep::GaveUp(e),
            Err(_) => {
                self.halvings += 1;
                self.step = 0.5 * h;
                ArclengthStep::Shortened
            }
        }
    }
}

/// A branch that [`follow`] continues: how it chooses its direction, corrects a predictor and
/// takes a step, and when it ends. The driver owns the loop and the step-length control; the
/// branch owns its equations and its points.
pub trait Continuation<const N: usize> {
    /// Why the branch ended, in the branch's own terms.
    type Stop;
    /// A failed corrector or a failed step.
    type Error;

    /// Whether the branch ends at `current`: asked before every attempt and once more when
    /// the step budget is spent. Never, by default.
    fn ended(&mut self, _current: &[f64; N]) -> Option<Self::Stop> {
        None
    }

    /// The unit direction of the next step from the current point of `arc` (`secant` orients
    /// it) and the longest step allowed along it. The secant, unlimited, by default.
    fn direction(&self, _arc: &Arclength<N>, secant: &[f64; N]) -> ([f64; N], f64) {
        (*secant, f64::INFINITY)
    }

    /// The point of the branch from `predictor`, on the hyperplane through it normal to
    /// `direction`, for a step of length `step`; its error when the corrector fails.
    fn correct(
        &self,
        predictor: &[f64; N],
        direction: &[f64; N],
        step: f64,
    ) -> Result<[f64; N], Self::Error>;

    /// Takes the accepted step from `from` to `to` (records its points): `Ok(Some(stop))`
    /// ends the branch there, `Err` ends it with the error.
    fn accepted(
        &mut self,
        from: &[f64; N],
        to: &[f64; N],
    ) -> Result<Option<Self::Stop>, Self::Error>;
}

/// How [`follow`] ended.
#[derive(Debug, Clone, PartialEq)]
pub enum ContinuationEnd<S, E> {
    /// The branch said it ends ([`Continuation::ended`] or [`Continuation::accepted`]).
    Stopped(S),
    /// The budget of accepted steps ran out.
    StepBudget,
    /// The last two points coincide: there is no secant to go on along.
    PointsCoincide,
    /// The corrector failed at the shortest step allowed, or a step could not be taken.
    Failed(E),
}

/// Pseudo-arclength continuation of `branch` from the last two points of `arc`, for at most
/// `steps` accepted steps: before each attempt the branch may end; a failed corrector halves
/// the step (up to the halvings `arc` allows), an accepted step is handed to the branch.
pub fn follow<const N: usize, C: Continuation<N>>(
    arc: &mut Arclength<N>,
    steps: usize,
    branch: &mut C,
) -> ContinuationEnd<C::Stop, C::Error> {
    let mut taken = 0;
    loop {
        if let Some(stop) = branch.ended(&arc.current) {
            return ContinuationEnd::Stopped(stop);
        }
        if taken >= steps {
            return ContinuationEnd::StepBudget;
        }
        let Some(secant) = arc.secant() else {
            return ContinuationEnd::PointsCoincide;
        };
        let (direction, limit) = branch.direction(arc, &secant);
        let step = arc.step(&direction, limit, |predictor, h| {
            branch.correct(predictor, &direction, h)
        });
        let from = match step {
            ArclengthStep::Accepted { from } => from,
            ArclengthStep::Shortened => continue,
            ArclengthStep::GaveUp(e) => return ContinuationEnd::Failed(e),
        };
        taken += 1;
        match branch.accepted(&from, &arc.current) {
            Ok(None) => {}
            Ok(Some(stop)) => return ContinuationEnd::Stopped(stop),
            Err(e) => return ContinuationEnd::Failed(e),
        }
    }
}

/// Euclidean norm.
pub fn norm<const N: usize>(v: &[f64; N]) -> f64 {
    v.iter().map(|a| a * a).sum::<f64>().sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The unit circle `x² + y² = 1` followed from angle 0.1 rad: continuation in `x` fails
    /// at its fold `x = 1`, pseudo-arclength passes it. Every point lies on the circle to the
    /// Newton tolerance and the angle increases by about one step each time (the predictor
    /// of length 0.1 along the secant, projected back onto the circle normal to it, moves the
    /// angle by 0.1 to first order).
    #[test]
    fn follows_a_circle_through_its_fold() {
        let at = |a: f64| [a.cos(), a.sin()];
        let mut arc = Arclength::new(at(-0.2), at(-0.1), 0.1, 0.1, 6);
        let equations = |y: &[f64; 2]| [y[0] * y[0] + y[1] * y[1] - 1.0, 0.0];
        let jacobian = |y: &[f64; 2]| [[2.0 * y[0], 2.0 * y[1]], [0.0, 0.0]];
        let mut angle = -0.1;
        for _ in 0..20 {
            let t = arc.secant().unwrap();
            let step = arc.step(&t, f64::INFINITY, |pred, _| {
                bordered_newton(
                    *pred,
                    &t,
                    equations,
                    jacobian,
                    |_| true,
                    NewtonSettings::new(1e-12, 20),
                )
                .map(|end| end.y)
                .map_err(|(why, _)| why)
            });
            assert!(matches!(step, ArclengthStep::Accepted { .. }), "{step:?}");
            let [x, y] = arc.current;
            assert!((x * x + y * y - 1.0).abs() < 1e-12, "{x} {y}");
            let next = y.atan2(x);
            assert!((next - angle - 0.1).abs() < 0.01, "{next} {angle}");
            angle = next;
        }
        // Past the fold at angle 0 (x = 1), up to about 1.9 rad.
        assert!(angle > 1.8, "{angle}");
    }

    /// The unit circle as a [`Continuation`]: it ends once `x` turns negative; it counts the
    /// correctors it ran; `fail` makes every corrector fail.
    struct Circle {
        steps_taken: usize,
        correctors: std::cell::Cell<usize>,
        fail: bool,
    }

    impl Continuation<2> for Circle {
        type Stop = [f64; 2];
        type Error = &'static str;

        fn ended(&mut self, current: &[f64; 2]) -> Option<[f64; 2]> {
            (current[0] < 0.0).then_some(*current)
        }

        fn correct(
            &self,
            pred: &[f64; 2],
            t: &[f64; 2],
            _step: f64,
        ) -> Result<[f64; 2], &'static str> {
            self.correctors.set(self.correctors.get() + 1);
            if self.fail {
                return Err("no");
            }
            bordered_newton(
                *pred,
                t,
                |y| [y[0] * y[0] + y[1] * y[1] - 1.0, 0.0],
                |y| [[2.0 * y[0], 2.0 * y[1]], [0.0, 0.0]],
                |_| true,
                NewtonSettings::new(1e-12, 20),
            )
            .map(|end| end.y)
            .map_err(|_| "newton")
        }

        fn accepted(
            &mut self,
            _: &[f64; 2],
            _: &[f64; 2],
        ) -> Result<Option<[f64; 2]>, &'static str> {
            self.steps_taken += 1;
            Ok(None)
        }
    }

    /// The driver on the circle from angle -0.1 rad in steps of 0.1 rad of arc: `x` turns
    /// negative past angle π/2, after (π/2 + 0.1) / 0.1 ≈ 16.7, so 17, steps (each moves the
    /// angle by 0.1 to first order); with a budget of 5 it stops after 5; a corrector that
    /// always fails is tried once and then once per allowed halving (here 3) before the
    /// driver gives its error back.
    #[test]
    fn follow_ends_where_the_branch_says_or_at_the_budget() {
        let at = |a: f64| [a.cos(), a.sin()];
        let circle = |fail| Circle {
            steps_taken: 0,
            correctors: std::cell::Cell::new(0),
            fail,
        };
        let mut arc = Arclength::new(at(-0.2), at(-0.1), 0.1, 0.1, 3);
        let mut c = circle(false);
        let end = follow(&mut arc, 100, &mut c);
        let ContinuationEnd::Stopped([x, y]) = end else {
            panic!("{end:?}")
        };
        assert!(x < 0.0 && (x * x + y * y - 1.0).abs() < 1e-12);
        assert!((16..=18).contains(&c.steps_taken), "{}", c.steps_taken);

        let mut arc = Arclength::new(at(-0.2), at(-0.1), 0.1, 0.1, 3);
        let mut c = circle(false);
        assert_eq!(follow(&mut arc, 5, &mut c), ContinuationEnd::StepBudget);
        assert_eq!(c.steps_taken, 5);

        let mut arc = Arclength::new(at(-0.2), at(-0.1), 0.1, 0.1, 3);
        let mut c = circle(true);
        assert_eq!(follow(&mut arc, 5, &mut c), ContinuationEnd::Failed("no"));
        assert_eq!((c.steps_taken, c.correctors.get()), (0, 4));

        let mut arc = Arclength::new(at(0.1), at(0.1), 0.1, 0.1, 3);
        assert_eq!(
            follow(&mut arc, 5, &mut circle(false)),
            ContinuationEnd::PointsCoincide
        );
    }

    /// The tangent of the circle at angle `a` is `(-sin a, cos a)`, oriented by the secant.
    #[test]
    fn tangent_is_the_null_direction() {
        let a = 0.7f64;
        let j = [[2.0 * a.cos(), 2.0 * a.sin()], [0.0, 0.0]];
        let t = branch_tangent(j, &[-1.0, 1.0]).unwrap();
        assert!(
            (t[0] + a.sin()).abs() < 1e-14 && (t[1] - a.cos()).abs() < 1e-14,
            "{t:?}"
        );
        let back = branch_tangent(j, &[1.0, -1.0]).unwrap();
        assert!((back[0] - a.sin()).abs() < 1e-14, "{back:?}");
    }

    /// The step-length control: halved on each failure, the error given back after the
    /// allowed halvings, doubled back after a success up to the largest step.
    #[test]
    fn halves_on_failure_and_doubles_back() {
        let mut arc = Arclength::new([0.0], [1.0], 1.0, 1.0, 2);
        let fail = |_: &[f64; 1], _: f64| Err::<[f64; 1], &str>("no");
        assert_eq!(
            arc.step(&[1.0], f64::INFINITY, fail),
            ArclengthStep::Shortened
        );
        assert!((arc.step_length() - 0.5).abs() < 1e-15);
        assert_eq!(
            arc.step(&[1.0], f64::INFINITY, fail),
            ArclengthStep::Shortened
        );
        assert!((arc.step_length() - 0.25).abs() < 1e-15);
        assert_eq!(
            arc.step(&[1.0], f64::INFINITY, fail),
            ArclengthStep::GaveUp("no")
        );
        // The step after the failures is the shortest one, from the current point.
        let ok = |p: &[f64; 1], h: f64| {
            assert!((h - 0.25).abs() < 1e-15);
            Ok::<[f64; 1], &str>(*p)
        };
        assert_eq!(
            arc.step(&[1.0], f64::INFINITY, ok),
            ArclengthStep::Accepted { from: [1.0] }
        );
        assert!((arc.current[0] - 1.25).abs() < 1e-15);
        assert!((arc.step_length() - 0.5).abs() < 1e-15);
        // A limit shortens the step; the next is twice the one taken.
        let ok = |p: &[f64; 1], _: f64| Ok::<[f64; 1], &str>(*p);
        arc.step(&[1.0], 0.1, ok);
        assert!((arc.current[0] - 1.35).abs() < 1e-15 && (arc.previous[0] - 1.25).abs() < 1e-15);
        assert!((arc.step_length() - 0.2).abs() < 1e-15);
    }
}
