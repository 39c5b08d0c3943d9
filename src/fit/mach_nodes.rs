//! Mach-dependent fits: the cases grouped by the Mach node nearest each, every node's
//! sections fitted to its group with the fit of all the cases as the prior.
//!
//! The rule: a case belongs to the node of the nearest Mach number
//! ([`DynamicFitSettings::mach_nodes`]); a node without cases is left out, and with fewer
//! than two nodes holding cases the fit stays single-Mach. Each node is a refit of the
//! pooled fit (its parameters the prior's centres, at the settings' prior widths) to its
//! group alone, with the pooled fit's lift hinge count and r mode, the moment breaking at the
//! node's lift stall angle, and no polar: a node with few cases stays near the pooled fit
//! where its cases say little. The node's Mach number is the mean of its cases'.

use super::cases::FitCase;
use super::refit::{refit, Refit};
use super::settings::{DynamicFitSettings, HingeCount};
use crate::aero::MachNode;
use crate::error::{invalid, Result};

/// The cases of each node (nearest Mach number), in the order of `nodes`; every case needs
/// a Mach number.
pub fn mach_groups(cases: &[FitCase], nodes: &[f64]) -> Result<Vec<Vec<FitCase>>> {
    let mut groups = vec![Vec::new(); nodes.len()];
    for c in cases {
        let Some(m) = c.flow.mach else {
            return Err(invalid(
                &format!("case `{}` (line {})", c.label, c.line),
                f64::NAN,
                "a Mach-dependent fit needs every case's Mach number (a `mach` column)",
            ));
        };
        if let Some(i) = nearest(nodes, m) {
            groups[i].push(c.clone());
        }
    }
    Ok(groups)
}

/// Index of the node nearest `mach` (the lower one on a tie).
pub fn nearest(nodes: &[f64], mach: f64) -> Option<usize> {
    nodes
        .iter()
        .enumerate()
        .min_by(|(_, a), (_, b)| (*a - mach).abs().total_cmp(&(*b - mach).abs()))
        .map(|(i, _)| i)
}

/// Checks a list of node Mach numbers: each in [0, 1), strictly increasing.
pub fn check_nodes(nodes: &[f64]) -> Result<()> {
    let mut previous = f64::NEG_INFINITY;
    for &m in nodes {
        if !(m.is_finite() && (0.0..1.0).contains(&m) && m > previous) {
            return Err(invalid(
                "mach_nodes",
                m,
                "Mach numbers in [0, 1), strictly increasing",
            ));
        }
        previous = m;
    }
    Ok(())
}

/// The pooled fit `pooled` (of all `cases`) with its Mach nodes (module doc). Records each
/// node's cases and residuals in `provenance.details.mach_nodes`.
pub fn with_mach_nodes(
    mut pooled: Refit,
    cases: &[FitCase],
    settings: &DynamicFitSettings,
) -> Result<Refit> {
    check_nodes(&settings.mach_nodes)?;
    let groups: Vec<Vec<FitCase>> = mach_groups(cases, &settings.mach_nodes)?
        .into_iter()
        .filter(|g| !g.is_empty())
        .collect();
    if groups.len() < 2 {
        return Ok(pooled);
    }
    let node_settings = DynamicFitSettings {
        mach_nodes: Vec::new(),
        hinges: HingeCount::Fixed(pooled.table.lift.static_curve().hinge_count()),
        r_mode: pooled.table.r_mode,
        moment_stall: super::moment_form::MomentStall::Lift,
        ..settings.clone()
    };
    let fits = fit_nodes(&groups, &pooled.table, &node_settings);
    let mut details = Vec::new();
    let mut nodes = Vec::new();
    for (g, f) in groups.iter().zip(fits) {
        let (mach, node) = f?;
        details.push(node_details(mach, g.len(), &node));
        nodes.push(MachNode {
            mach,
            cases: g.len(),
            lift: node.table.lift,
            moment: node.table.moment,
            normal: node.table.normal,
        });
    }
    pooled.table.mach_nodes = nodes;
    pooled.table.schema_version = pooled.table.minimum_schema_version();
    pooled
        .table
        .provenance
        .details
        .get_or_insert_with(toml::Table::new)
        .insert("mach_nodes".into(), toml::Value::Array(details));
    pooled.table.validate()?;
    Ok(pooled)
}

/// Each group's node: its mean Mach number and the refit of `pooled` to it, the pooled hinge
/// count first and the count of the lowest BIC where that gives the group no ordered curve.
fn fit_nodes(
    groups: &[Vec<FitCase>],
    pooled: &crate::aero::FitTable,
    node_settings: &DynamicFitSettings,
) -> Vec<Result<(f64, Refit)>> {
    use rayon::prelude::*;
    groups
        .par_iter()
        .map(|g| {
            let mach = g.iter().filter_map(|c| c.flow.mach).sum::<f64>() / g.len() as f64;
            let node = refit(pooled, g, None, node_settings).or_else(|_| {
                let selected = DynamicFitSettings {
                    hinges: HingeCount::Select {
                        max: crate::aero::MAX_HINGES,
                    },
                    ..node_settings.clone()
                };
                refit(pooled, g, None, &selected)
            });
            match node {
                Ok(node) => Ok((mach, node)),
                Err(e) => Err(invalid(
                    "mach_nodes",
                    mach,
                    &format!("the node's fit to its {} cases failed: {e}", g.len()),
                )),
            }
        })
        .collect()
}

/// A node's record: its Mach number, case count, and each section's parameters (value,
/// standard error, verdict), verdict and residual, as the node's own refit gives them.
fn node_details(mach: f64, cases: usize, node: &Refit) -> toml::Value {
    let mut t = toml::Table::new();
    t.insert("mach".into(), mach.into());
    t.insert("cases".into(), (cases as i64).into());
    if let Some(d) = &node.table.provenance.details {
        for section in ["lift", "moment", "normal"] {
            if let Some(toml::Value::Table(s)) = d.get(section) {
                let kept: toml::Table = s
                    .iter()
                    .filter(|(k, _)| NODE_KEYS.contains(&k.as_str()))
                    .map(|(k, v)| (k.clone(), v.clone()))
                    .collect();
                t.insert(section.into(), kept.into());
            }
        }
    }
    toml::Value::Table(t)
}

/// The keys of a section's fit details a node records.
const NODE_KEYS: [&str; 5] = [
    "parameters",
    "verdict",
    "verdict_reasons",
    "rms_residual_after",
    "stopping_reason",
];
