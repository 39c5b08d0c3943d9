//! The parameters of a Mach-dependent fit against Mach number (issue 41, item 4): one figure
//! per section, a panel per free parameter, each node's value with ±1 standard error and the
//! fit of all Mach numbers as a reference line.

use super::figures::{render_panels, Panel, Series, SeriesStyle};
use crate::aero::FitTable;
use crate::error::Result;
use plotters::prelude::SeriesLabelPosition;

/// One node's value of a parameter: Mach number, value, standard error (NaN when unknown).
type NodeValue = (f64, f64, f64);

/// `(file name, SVG)` for each section (`lift`, `moment`, `normal`) whose nodes record their
/// free parameters (`provenance.details.mach_nodes`, as `fit --mach-nodes` writes them); empty
/// for a fit without Mach nodes.
pub fn mach_parameter_figures(table: &FitTable) -> Result<Vec<(String, String)>> {
    let mut out = Vec::new();
    for section in ["lift", "moment", "normal"] {
        let panels: Vec<Panel> = section_parameters(table, section)
            .into_iter()
            .map(|(name, nodes, pooled)| panel(section, &name, &nodes, pooled))
            .collect();
        if !panels.is_empty() {
            out.push((
                format!("mach_parameters_{section}.svg"),
                render_panels(&panels, 720, 220)?,
            ));
        }
    }
    Ok(out)
}

/// The free parameters of `section` at every node, in the order of the first node's record,
/// with the pooled fit's value (NaN where it records none).
fn section_parameters(table: &FitTable, section: &str) -> Vec<(String, Vec<NodeValue>, f64)> {
    let details = table.provenance.details.as_ref();
    let nodes = details
        .and_then(|d| d.get("mach_nodes"))
        .and_then(|v| v.as_array())
        .cloned()
        .unwrap_or_default();
    let params = |t: &toml::Value| -> Option<toml::Table> {
        t.get(section)?.get("parameters")?.as_table().cloned()
    };
    let pooled = details
        .and_then(|d| d.get(section))
        .and_then(|s| s.get("parameters"))
        .and_then(|p| p.as_table())
        .cloned()
        .unwrap_or_default();
    let number = |p: &toml::Table, name: &str, key: &str| -> f64 {
        p.get(name)
            .and_then(|e| e.get(key))
            .and_then(|v| v.as_float())
            .unwrap_or(f64::NAN)
    };
    let Some(first) = nodes.first().and_then(params) else {
        return Vec::new();
    };
    first
        .iter()
        .filter(|(_, e)| e.get("free").and_then(|f| f.as_bool()) == Some(true))
        .map(|(name, _)| {
            let values = nodes
                .iter()
                .filter_map(|n| {
                    let mach = n.get("mach")?.as_float()?;
                    let p = params(n)?;
                    Some((
                        mach,
                        number(&p, name, "value"),
                        number(&p, name, "standard_error"),
                    ))
                })
                .collect();
            (name.clone(), values, number(&pooled, name, "value"))
        })
        .collect()
}

fn panel(section: &str, name: &str, nodes: &[NodeValue], pooled: f64) -> Panel {
    let mut series = vec![Series {
        name: "node (±1 standard error)".into(),
        points: nodes.iter().map(|&(m, v, _)| (m, v)).collect(),
        style: SeriesStyle::Markers,
    }];
    for &(m, v, se) in nodes.iter().filter(|n| n.2.is_finite()) {
        series.push(Series {
            name: String::new(),
            points: vec![(m, v - se), (m, v + se)],
            style: SeriesStyle::Line,
        });
    }
    if pooled.is_finite() {
        let (lo, hi) = nodes
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), n| {
                (a.min(n.0), b.max(n.0))
            });
        series.push(Series {
            name: "fit of all Mach numbers".into(),
            points: vec![(lo, pooled), (hi, pooled)],
            style: SeriesStyle::Reference,
        });
    }
    Panel {
        title: format!("{section}: {name} against Mach number"),
        x_label: "Mach number".into(),
        y_label: name.into(),
        series,
        legend: SeriesLabelPosition::UpperRight,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fit_without_nodes_has_no_mach_figures() {
        assert!(mach_parameter_figures(&FitTable::chen1993_table5())
            .unwrap()
            .is_empty());
    }

    #[test]
    fn each_free_parameter_gets_a_panel_with_its_nodes_and_error_bars() {
        let text = r#"
[[mach_nodes]]
mach = 0.1
[mach_nodes.lift.parameters.alpha1]
value = 12.0
free = true
standard_error = 0.5
[mach_nodes.lift.parameters.s1]
value = 3.1
free = false
[[mach_nodes]]
mach = 0.3
[mach_nodes.lift.parameters.alpha1]
value = 11.0
free = true
standard_error = 0.25
[lift.parameters.alpha1]
value = 11.5
free = true
"#;
        let mut table = FitTable::chen1993_table5();
        table.provenance.details = Some(toml::from_str(text).unwrap());
        let params = section_parameters(&table, "lift");
        assert_eq!(params.len(), 1, "only the free alpha1");
        assert_eq!(params[0].1, vec![(0.1, 12.0, 0.5), (0.3, 11.0, 0.25)]);
        assert!((params[0].2 - 11.5).abs() < 1e-12);
        let figures = mach_parameter_figures(&table).unwrap();
        assert_eq!(figures.len(), 1);
        assert_eq!(figures[0].0, "mach_parameters_lift.svg");
        assert!(figures[0].1.contains("alpha1 against Mach number"));
    }
}
