//! Mach-dependent fit files: the parameters of every section at several Mach nodes, and the
//! table a consumer evaluates at one Mach number.
//!
//! A fit file's top-level sections are its single-Mach fit (of all its cases together). A
//! Mach-dependent file (schema version 5) adds `[[mach_nodes]]`: at each node, the sections
//! fitted to the cases nearest it. [`FitTable::at_mach`] interpolates every parameter linearly
//! in Mach number between the two nodes that bracket it and holds the end node's parameters
//! outside them (where the fit's data range flags the Mach number as extrapolated).

use serde::{Deserialize, Serialize};

use super::fit_table::{BreakPoint, FitTable, ForceSection};
use super::onera::MomentR;
use super::{Hinge, RParabolas, StaticCurve, MAX_HINGES};
use crate::error::{invalid, Result};

/// One Mach node of a Mach-dependent fit file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MachNode {
    /// The node's Mach number: the mean of its cases'.
    pub mach: f64,
    /// How many cases (loops, counted once per coefficient) the node was fitted to.
    #[serde(default)]
    pub cases: usize,
    /// The lift section at this Mach number.
    pub lift: ForceSection<RParabolas>,
    /// The moment section at this Mach number.
    pub moment: ForceSection<MomentR>,
    /// The normal-force section, where the table has one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub normal: Option<ForceSection<RParabolas>>,
}

impl FitTable {
    /// The single-Mach table this file describes at `mach`: itself when it has no Mach
    /// nodes; otherwise its sections interpolated linearly in Mach number between the two
    /// nodes that bracket `mach` (held at the end node's beyond the nodes; the static curve as
    /// in the module doc), without nodes.
    ///
    /// ```
    /// use stallfit::prelude::*;
    /// use stallfit::aero::MachNode;
    ///
    /// let mut table = FitTable::chen1993_table5();
    /// let mut faster = table.lift.clone();
    /// faster.slope_per_rad += 0.4;
    /// table.schema_version = 5;
    /// table.mach_nodes = vec![
    ///     MachNode { mach: 0.1, cases: 4, lift: table.lift.clone(), moment: table.moment.clone(), normal: None },
    ///     MachNode { mach: 0.3, cases: 4, lift: faster, moment: table.moment.clone(), normal: None },
    /// ];
    /// table.validate()?;
    /// let mid = table.at_mach(0.2);
    /// assert!((mid.lift.slope_per_rad - (table.lift.slope_per_rad + 0.2)).abs() < 1e-12);
    /// assert!(mid.mach_nodes.is_empty());
    /// # Ok::<(), stallfit::Error>(())
    /// ```
    pub fn at_mach(&self, mach: f64) -> FitTable {
        // Every field but the nodes, which the result has none of.
        let mut out = FitTable {
            schema_version: self.schema_version,
            name: self.name.clone(),
            provenance: self.provenance.clone(),
            lift: self.lift.clone(),
            moment: self.moment.clone(),
            normal: self.normal.clone(),
            r_mode: self.r_mode,
            mach_nodes: Vec::new(),
        };
        let nodes = &self.mach_nodes;
        let Some(first) = nodes.first() else {
            return out;
        };
        let (a, b, t) = match nodes.iter().position(|n| n.mach >= mach) {
            None => (nodes.last().expect("not empty"), None, 0.0),
            Some(0) => (first, None, 0.0),
            Some(i) => {
                let (lo, hi) = (&nodes[i - 1], &nodes[i]);
                (lo, Some(hi), (mach - lo.mach) / (hi.mach - lo.mach))
            }
        };
        match b {
            None => {
                out.lift = a.lift.clone();
                out.moment = a.moment.clone();
                out.normal = a.normal.clone();
            }
            Some(b) => {
                out.lift = lerp_section(&a.lift, &b.lift, t, lerp_r);
                out.moment = lerp_section(&a.moment, &b.moment, t, |x, y, t| match (x, y) {
                    (MomentR::Own(p), MomentR::Own(q)) => MomentR::Own(lerp_r(p, q, t)),
                    // A moment that takes the lift's r values at one node and its own at the
                    // other switches form at the midpoint.
                    _ if t < 0.5 => *x,
                    _ => *y,
                });
                out.normal = match (&a.normal, &b.normal) {
                    (Some(p), Some(q)) => Some(lerp_section(p, q, t, lerp_r)),
                    _ => None,
                };
            }
        }
        out
    }

    /// The Mach span of the nodes, `[first, last]`; `None` for a single-Mach table.
    pub fn mach_node_span(&self) -> Option<[f64; 2]> {
        Some([self.mach_nodes.first()?.mach, self.mach_nodes.last()?.mach])
    }
}

/// Checks a table's Mach nodes: Mach numbers in [0, 1) strictly increasing, each section
/// valid, the normal section present at every node exactly when the table has one, and the
/// r-parabolas of one form.
pub(super) fn validate_nodes(table: &FitTable) -> Result<()> {
    let mut previous = f64::NEG_INFINITY;
    for (i, node) in table.mach_nodes.iter().enumerate() {
        let at = |field: &str| format!("mach_nodes[{i}].{field}");
        if !(node.mach.is_finite() && (0.0..1.0).contains(&node.mach)) {
            return Err(invalid(&at("mach"), node.mach, "a Mach number in [0, 1)"));
        }
        if node.mach <= previous {
            return Err(invalid(
                &at("mach"),
                node.mach,
                "Mach nodes must be in strictly increasing Mach number",
            ));
        }
        previous = node.mach;
        super::parameter_ranges::validate_section(&at("lift"), &node.lift)?;
        super::parameter_ranges::validate_r(&at("lift.r_parabolas"), &node.lift.r_parabolas)?;
        super::parameter_ranges::validate_section(&at("moment"), &node.moment)?;
        if let MomentR::Own(p) = &node.moment.r_parabolas {
            super::parameter_ranges::validate_r(&at("moment.r_parabolas"), p)?;
        }
        match (&node.normal, &table.normal) {
            (Some(n), Some(_)) => {
                super::parameter_ranges::validate_section(&at("normal"), n)?;
                super::parameter_ranges::validate_r(&at("normal.r_parabolas"), &n.r_parabolas)?;
            }
            (None, None) => {}
            (Some(_), None) | (None, Some(_)) => {
                return Err(invalid(
                    &at("normal"),
                    node.mach,
                    "every Mach node has a [normal] section exactly when the table has one",
                ))
            }
        }
        if node.lift.r_parabolas.r3_form != table.lift.r_parabolas.r3_form {
            return Err(invalid(
                &at("lift.r_parabolas.r3_form"),
                node.mach,
                "every Mach node takes the table's r3 form",
            ));
        }
    }
    Ok(())
}

fn lerp(x: f64, y: f64, t: f64) -> f64 {
    x + (y - x) * t
}

fn lerp_r(p: &RParabolas, q: &RParabolas, t: f64) -> RParabolas {
    RParabolas {
        r3_form: p.r3_form,
        r10: lerp(p.r10, q.r10, t),
        r12: lerp(p.r12, q.r12, t),
        r20: lerp(p.r20, q.r20, t),
        r22: lerp(p.r22, q.r22, t),
        r30: lerp(p.r30, q.r30, t),
        r32: lerp(p.r32, q.r32, t),
    }
}

/// Break points interpolated pairwise; a break one side lacks enters with a slope change of
/// zero at the other side's angle (the same curve), so the result is continuous in Mach.
fn lerp_breaks(p: &[BreakPoint], q: &[BreakPoint], t: f64) -> Vec<BreakPoint> {
    let n = p.len().max(q.len());
    (0..n)
        .map(|i| {
            let absent = |other: &BreakPoint| BreakPoint {
                angle_deg: other.angle_deg,
                slope_per_rad: 0.0,
            };
            let (x, y) = match (p.get(i), q.get(i)) {
                (Some(x), Some(y)) => (*x, *y),
                (Some(x), None) => (*x, absent(x)),
                (None, Some(y)) => (absent(y), *y),
                (None, None) => unreachable!("i < max of the lengths"),
            };
            BreakPoint {
                angle_deg: lerp(x.angle_deg, y.angle_deg, t),
                slope_per_rad: lerp(x.slope_per_rad, y.slope_per_rad, t),
            }
        })
        .collect()
}

fn lerp_section<R>(
    a: &ForceSection<R>,
    b: &ForceSection<R>,
    t: f64,
    r: impl Fn(&R, &R, f64) -> R,
) -> ForceSection<R> {
    let mut out = ForceSection {
        s1: lerp(a.s1, b.s1, t),
        s2: lerp(a.s2, b.s2, t),
        s3: lerp(a.s3, b.s3, t),
        lambda1: lerp(a.lambda1, b.lambda1, t),
        lambda2: lerp(a.lambda2, b.lambda2, t),
        slope_per_rad: lerp(a.slope_per_rad, b.slope_per_rad, t),
        stall_angle_deg: lerp(a.stall_angle_deg, b.stall_angle_deg, t),
        post_stall_slope_per_rad: lerp(a.post_stall_slope_per_rad, b.post_stall_slope_per_rad, t),
        r_parabolas: r(&a.r_parabolas, &b.r_parabolas, t),
        further_break_points: sorted(
            lerp_breaks(&a.further_break_points, &b.further_break_points, t),
            1.0,
        ),
        zero_angle_coefficient: lerp(a.zero_angle_coefficient, b.zero_angle_coefficient, t),
        negative_break_points: sorted(
            lerp_breaks(&a.negative_break_points, &b.negative_break_points, t),
            -1.0,
        ),
    };
    // The curve as a curve where its hinges fit; parameter by parameter otherwise.
    if let Some(curve) = blend_curves(&a.static_curve(), &b.static_curve(), t) {
        out.set_static_curve(&curve);
    }
    out
}

/// The curve whose value at every angle is `(1 - t)` times `a`'s plus `t` times `b`'s: the
/// linear parts interpolated, and every hinge of both with its slope change weighted. `None`
/// when one side would need more than [`MAX_HINGES`] hinges.
fn blend_curves(a: &StaticCurve, b: &StaticCurve, t: f64) -> Option<StaticCurve> {
    let union = |x: Vec<(f64, f64)>, y: Vec<(f64, f64)>, sign: f64| -> Option<Vec<Hinge>> {
        let mut all: Vec<(f64, f64)> = x
            .into_iter()
            .map(|(angle, slope)| (angle, slope * (1.0 - t)))
            .chain(y.into_iter().map(|(angle, slope)| (angle, slope * t)))
            .collect();
        all.sort_by(|p, q| (sign * p.0).total_cmp(&(sign * q.0)));
        let mut merged: Vec<Hinge> = Vec::new();
        for (angle_rad, slope_per_rad) in all {
            match merged.last_mut() {
                Some(last) if (last.angle_rad - angle_rad).abs() < 1e-12 => {
                    last.slope_per_rad += slope_per_rad;
                }
                _ => merged.push(Hinge {
                    angle_rad,
                    slope_per_rad,
                }),
            }
        }
        merged.retain(|h| h.slope_per_rad != 0.0);
        (!merged.is_empty() && merged.len() <= MAX_HINGES).then_some(merged)
    };
    let positive = union(a.hinges().collect(), b.hinges().collect(), 1.0)?;
    let mut curve = StaticCurve::single_break(
        lerp(a.slope_per_rad, b.slope_per_rad, t),
        positive[0].angle_rad,
        positive[0].slope_per_rad,
    );
    for (h, p) in curve.further_hinges.iter_mut().zip(&positive[1..]) {
        *h = *p;
    }
    curve.zero_angle_coefficient = lerp(a.zero_angle_coefficient, b.zero_angle_coefficient, t);
    if a.negative_stall.is_some() || b.negative_stall.is_some() {
        let negative = union(
            a.negative_hinges().collect(),
            b.negative_hinges().collect(),
            -1.0,
        )?;
        let mut side = [Hinge {
            angle_rad: 0.0,
            slope_per_rad: 0.0,
        }; MAX_HINGES];
        for (h, n) in side.iter_mut().zip(&negative) {
            *h = *n;
        }
        curve.negative_stall = Some(side);
    }
    Some(curve)
}

/// Break points in increasing (`sign` 1) or decreasing (`sign` -1) angle.
fn sorted(mut v: Vec<BreakPoint>, sign: f64) -> Vec<BreakPoint> {
    v.sort_by(|x, y| (sign * x.angle_deg).total_cmp(&(sign * y.angle_deg)));
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Table 5 set with two nodes: at M 0.1 the set itself, at M 0.3 a lift slope 0.6
    /// higher, a stall angle 2 deg lower and a further break the first node lacks.
    fn two_nodes() -> FitTable {
        let mut t = FitTable::chen1993_table5();
        let mut high = t.lift.clone();
        high.slope_per_rad += 0.6;
        high.stall_angle_deg -= 2.0;
        high.further_break_points = vec![BreakPoint {
            angle_deg: 20.0,
            slope_per_rad: -3.0,
        }];
        t.schema_version = 5;
        t.mach_nodes = vec![
            MachNode {
                mach: 0.1,
                cases: 3,
                lift: t.lift.clone(),
                moment: t.moment.clone(),
                normal: None,
            },
            MachNode {
                mach: 0.3,
                cases: 3,
                lift: high,
                moment: t.moment.clone(),
                normal: None,
            },
        ];
        t.validate().expect("valid");
        t
    }

    #[test]
    fn the_curve_between_nodes_is_the_interpolation_of_theirs_and_held_beyond() {
        let t = two_nodes();
        let (lo, hi) = (
            t.mach_nodes[0].lift.static_curve(),
            t.mach_nodes[1].lift.static_curve(),
        );
        // A quarter of the way: at every angle from -30 to 30 deg, the curve's value is the
        // quarter-way interpolation of the nodes' (hand-derived from the nodes' curves).
        let q = t.at_mach(0.15);
        let mid = q.lift.static_curve();
        for i in -60..=60 {
            let alpha = (0.5 * i as f64).to_radians();
            let want = 0.75 * lo.value(alpha) + 0.25 * hi.value(alpha);
            assert!((mid.value(alpha) - want).abs() < 1e-12, "{alpha}");
        }
        assert!((q.lift.slope_per_rad - (lo.slope_per_rad + 0.15)).abs() < 1e-12);
        // Its break points are both nodes' stall angles and the second node's further break.
        assert_eq!(mid.hinge_count(), 3);
        assert!((q.lift.stall_angle_deg - 8.0).abs() < 1e-12);
        // The linear coefficients, parameter by parameter; at and beyond the nodes, the nodes.
        assert_eq!(t.at_mach(0.1).lift, t.mach_nodes[0].lift);
        assert_eq!(t.at_mach(0.0).lift, t.mach_nodes[0].lift);
        assert_eq!(t.at_mach(0.3).lift, t.mach_nodes[1].lift);
        assert_eq!(t.at_mach(0.9).lift, t.mach_nodes[1].lift);
        assert!(t.at_mach(0.2).mach_nodes.is_empty());
    }

    #[test]
    fn a_break_one_node_lacks_leaves_the_curve_continuous_in_mach() {
        let t = two_nodes();
        let alpha = 25f64.to_radians();
        let just_above = t.at_mach(0.1 + 1e-9).lift.static_curve().value(alpha);
        let at = t.at_mach(0.1).lift.static_curve().value(alpha);
        assert!((just_above - at).abs() < 1e-7, "{just_above} {at}");
    }

    #[test]
    fn nodes_out_of_order_or_past_mach_one_are_refused_by_name() {
        let mut t = two_nodes();
        t.mach_nodes.swap(0, 1);
        let e = t.validate().unwrap_err().to_string();
        assert!(e.contains("mach_nodes[1].mach"), "{e}");
        let mut t = two_nodes();
        t.mach_nodes[1].mach = 1.2;
        assert!(t.validate().is_err());
        let mut t = two_nodes();
        t.schema_version = 4;
        let e = t.validate().unwrap_err().to_string();
        assert!(e.contains("schema version 5"), "{e}");
    }

    #[test]
    fn a_table_without_nodes_is_itself_at_every_mach() {
        let t = FitTable::chen1993_table5();
        assert_eq!(t.at_mach(0.25), t);
        assert!(t.mach_node_span().is_none());
    }
}
